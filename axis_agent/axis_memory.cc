#include "axis_agent/axis_memory.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace dlc {
namespace {

// File format (text, one item per line, so a human can read it and a diff shows what changed):
//   dlc-axis-memory 1
//   axis <i>
//   completed_repetitions <j>
//   steps <p>
//   input <p>            followed by p hexfloat lines (printf %a: exact for every finite double)
//   last_error <0 or p>  followed by that many hexfloat lines
//   checksum <16 hex digits: FNV-1a 64 of every byte above this line>
//   end
// The checksum catches corruption, the end line truncation.
constexpr const char* kMagic = "dlc-axis-memory";
constexpr int kVersion = 1;

uint64_t Fnv1a(const std::string& bytes) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

uint64_t DoubleBits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// %a is exact for every finite double and for ±inf; a NaN keeps its payload as raw bits.
std::string HexFloat(double value) {
  char buffer[64];
  if (std::isnan(value)) {
    std::snprintf(buffer, sizeof buffer, "nan %016" PRIx64, DoubleBits(value));
  } else {
    std::snprintf(buffer, sizeof buffer, "%a", value);
  }
  return buffer;
}

bool ParseHexFloat(const std::string& text, double& value) {
  if (text.rfind("nan ", 0) == 0) {
    const std::string digits = text.substr(4);
    char* end = nullptr;
    errno = 0;
    const unsigned long long bits = std::strtoull(digits.c_str(), &end, 16);
    if (digits.size() != 16 || *end != '\0' || errno != 0) return false;
    const uint64_t raw = bits;
    std::memcpy(&value, &raw, sizeof value);
    return std::isnan(value);
  }
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && !std::isspace(static_cast<unsigned char>(text[0])) && *end == '\0';
}

std::runtime_error Error(const std::string& path, const std::string& problem) {
  return std::runtime_error("axis memory " + path + ": " + problem);
}

std::string ErrnoText() { return std::strerror(errno); }

void AppendVector(std::ostringstream& out, const char* name, const Eigen::VectorXd& values) {
  out << name << ' ' << values.size() << '\n';
  for (const double value : values) out << HexFloat(value) << '\n';
}

// Writes all of `bytes` to `fd`, retrying short writes.
bool WriteAll(int fd, const std::string& bytes) {
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    written += static_cast<size_t>(n);
  }
  return true;
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Reads the lines of a memory file, tracking line numbers for error messages.
class LineReader {
 public:
  LineReader(const std::string& path, const std::string& text) : path_(path), in_(text) {}

  std::string Next(const char* expecting) {
    std::string line;
    if (!std::getline(in_, line)) {
      throw Error(path_, "truncated: ends before " + std::string(expecting) + " (line " +
                             std::to_string(line_ + 1) + ")");
    }
    ++line_;
    return line;
  }

  // A line "<key> <non-negative integer>".
  long Field(const std::string& key) {
    const std::string line = Next(key.c_str());
    const std::string expected_start = key + " ";
    if (line.rfind(expected_start, 0) != 0) {
      throw Fail("expected '" + key + " <n>', got '" + Shorten(line) + "'");
    }
    const std::string number = line.substr(expected_start.size());
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(number.c_str(), &end, 10);
    if (number.empty() || *end != '\0' || errno != 0 || value < 0 || value > 100000000) {
      throw Fail("bad " + key + " '" + Shorten(number) + "'");
    }
    return value;
  }

  double Value(const char* what) {
    const std::string line = Next(what);
    double value = 0.0;
    if (!ParseHexFloat(line, value)) throw Fail("bad number '" + Shorten(line) + "'");
    return value;
  }

  Eigen::VectorXd Vector(const std::string& name, long size) {
    Eigen::VectorXd values(size);
    for (long k = 0; k < size; ++k) values(k) = Value(name.c_str());
    return values;
  }

  std::runtime_error Fail(const std::string& problem) const {
    return Error(path_, "line " + std::to_string(line_) + ": " + problem);
  }

 private:
  static std::string Shorten(const std::string& text) {
    return text.size() <= 40 ? text : text.substr(0, 40) + "...";
  }

  std::string path_;
  std::istringstream in_;
  int line_ = 0;
};

bool BitIdentical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    if (DoubleBits(a(k)) != DoubleBits(b(k))) return false;
  }
  return true;
}

}  // namespace

void AxisMemory::Save(const std::string& path) const {
  if (last_error.size() != 0 && last_error.size() != input.size()) {
    throw Error(path, "cannot save: last_error has " + std::to_string(last_error.size()) +
                          " entries, expected 0 or p = " + std::to_string(input.size()));
  }
  std::ostringstream body;
  body << kMagic << ' ' << kVersion << '\n'
       << "axis " << axis << '\n'
       << "completed_repetitions " << completed_repetitions << '\n'
       << "steps " << input.size() << '\n';
  AppendVector(body, "input", input);
  AppendVector(body, "last_error", last_error);
  std::string bytes = body.str();
  char checksum[64];
  std::snprintf(checksum, sizeof checksum, "checksum %016" PRIx64 "\nend\n", Fnv1a(bytes));
  bytes += checksum;

  // Write a temporary file beside the target, make it durable, then rename over the target:
  // a reader sees either the old memory or the new one, never a half-written file.
  std::vector<char> temp_path(path.begin(), path.end());
  const std::string suffix = ".tmp.XXXXXX";
  temp_path.insert(temp_path.end(), suffix.begin(), suffix.end());
  temp_path.push_back('\0');
  const int fd = ::mkstemp(temp_path.data());
  if (fd < 0) throw Error(path, "cannot create temporary file: " + ErrnoText());
  const std::string temp(temp_path.data());
  const auto fail = [&](const std::string& step) {
    const std::string reason = ErrnoText();
    ::close(fd);
    ::unlink(temp.c_str());
    return Error(path, step + ": " + reason);
  };
  if (::fchmod(fd, 0644) != 0) throw fail("cannot set permissions");
  if (!WriteAll(fd, bytes)) throw fail("cannot write");
  if (::fsync(fd) != 0) throw fail("cannot fsync");
  if (::close(fd) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(temp.c_str());
    throw Error(path, "cannot close temporary file: " + reason);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(temp.c_str());
    throw Error(path, "cannot rename temporary file into place: " + reason);
  }
  // Make the rename itself durable.
  const int dir = ::open(DirectoryOf(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

std::optional<AxisMemory> AxisMemory::Load(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT) return std::nullopt;
    throw Error(path, "cannot stat: " + ErrnoText());
  }
  if (!S_ISREG(info.st_mode)) throw Error(path, "not a regular file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path, "cannot open: " + ErrnoText());
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw Error(path, "cannot read: " + ErrnoText());
  const std::string text = contents.str();
  if (text.empty()) throw Error(path, "empty file (truncated?)");

  LineReader lines(path, text);
  const std::string magic = lines.Next("the header");
  const std::string expected_magic = std::string(kMagic) + " " + std::to_string(kVersion);
  if (magic != expected_magic) {
    if (magic.rfind(std::string(kMagic) + " ", 0) == 0) {
      throw Error(path, "unsupported format '" + magic + "' (this build reads '" +
                            expected_magic + "')");
    }
    throw Error(path, "not an axis memory file (first line is not '" + expected_magic + "')");
  }

  // The checksum line must be the second to last line, "end" the last.
  const std::string trailer = "\nend\n";
  if (text.size() < trailer.size() ||
      text.compare(text.size() - trailer.size(), trailer.size(), trailer) != 0) {
    throw Error(path, "truncated: missing the final 'end' line");
  }
  const size_t checksum_line = text.rfind("\nchecksum ", text.size() - trailer.size());
  if (checksum_line == std::string::npos) throw Error(path, "truncated: missing checksum line");
  const std::string body = text.substr(0, checksum_line + 1);
  const std::string stored =
      text.substr(checksum_line + 10, text.size() - trailer.size() - (checksum_line + 10));
  char expected[32];
  std::snprintf(expected, sizeof expected, "%016" PRIx64, Fnv1a(body));
  if (stored != expected) {
    throw Error(path, "corrupt: checksum " + stored + " does not match contents (" + expected +
                          ")");
  }

  AxisMemory memory;
  memory.axis = static_cast<int>(lines.Field("axis"));
  memory.completed_repetitions = static_cast<int>(lines.Field("completed_repetitions"));
  const long steps = lines.Field("steps");
  if (lines.Field("input") != steps) throw lines.Fail("input size differs from steps");
  memory.input = lines.Vector("input", steps);
  const long error_size = lines.Field("last_error");
  if (error_size != 0 && error_size != steps) {
    throw lines.Fail("last_error has " + std::to_string(error_size) + " entries, expected 0 or " +
                     std::to_string(steps));
  }
  memory.last_error = lines.Vector("last_error", error_size);
  if (lines.Next("checksum").rfind("checksum ", 0) != 0) {
    throw lines.Fail("unexpected data before the checksum line");
  }
  return memory;
}

// Bit-for-bit equality, so a memory equals what Load() returns for it (also for -0.0 and NaN).
bool operator==(const AxisMemory& a, const AxisMemory& b) {
  return a.axis == b.axis && a.completed_repetitions == b.completed_repetitions &&
         BitIdentical(a.input, b.input) && BitIdentical(a.last_error, b.last_error);
}

}  // namespace dlc
