#include "dlc/storage/durable_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <charconv>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace dlc {
namespace {

DurableFileError Error(const std::string& path, const std::string& problem) {
  return DurableFileError(path, problem);
}

std::string ErrnoText() { return std::strerror(errno); }

uint64_t DoubleBits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

constexpr const char* kChecksumKey = "checksum ";
constexpr const char* kEndLine = "end\n";

std::string ChecksumHex(std::string_view body) {
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, Fnv1a64(body));
  return hex;
}

// Calls write(data, size, written) (a write(2) or pwrite(2) of the bytes from `written` on)
// until every byte is out: a short write goes on with the rest, an interrupted one is retried.
template <typename Write>
bool WriteEvery(std::string_view bytes, const Write& write) {
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = write(bytes.data() + written, bytes.size() - written, written);
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) errno = EIO;  // no progress on a non-empty write: give up, not spin
    if (n <= 0) return false;
    written += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

const SyncCalls& SystemSyncCalls() {
  static const SyncCalls system{[](int fd) { return ::fsync(fd); },
                                [](int fd) { return ::fdatasync(fd); },
                                [](int fd) { return ::fsync(fd); }};
  return system;
}

bool WriteAllAt(int fd, std::string_view bytes, long offset) {
  return WriteEvery(bytes, [&](const char* data, size_t size, size_t written) {
    return ::pwrite(fd, data, size, static_cast<off_t>(offset + static_cast<long>(written)));
  });
}

bool WriteAll(int fd, std::string_view bytes) {
  return WriteEvery(bytes, [&](const char* data, size_t size, size_t) {
    return ::write(fd, data, size);
  });
}

void WriteFileAtomically(const std::string& path, const std::string& content,
                         const SyncCalls& syncs) {
  // mkstemp, not a fixed name: two writers of one file never share (and clobber) a temporary.
  std::vector<char> temp_path(path.begin(), path.end());
  const std::string suffix = ".tmp.XXXXXX";
  temp_path.insert(temp_path.end(), suffix.begin(), suffix.end());
  temp_path.push_back('\0');
  const int fd = ::mkstemp(temp_path.data());
  if (fd < 0) throw Error(path, "cannot create a temporary file beside it: " + ErrnoText());
  const std::string temp(temp_path.data());
  const auto fail = [&](const std::string& step) {
    const std::string reason = ErrnoText();
    ::close(fd);
    ::unlink(temp.c_str());
    return Error(path, step + ": " + reason);
  };
  if (::fchmod(fd, 0644) != 0) throw fail("cannot set permissions");
  if (!WriteAllAt(fd, content, 0)) throw fail("cannot write");
  if (syncs.file(fd) != 0) throw fail("cannot fsync");
  if (::close(fd) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(temp.c_str());
    throw Error(path, "cannot close the temporary file: " + reason);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(temp.c_str());
    throw Error(path, "cannot rename the temporary file into place: " + reason);
  }
  // Without this, a crash right after the rename may bring back the old file.
  const int dir = ::open(DirectoryOf(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    syncs.folder(dir);
    ::close(dir);
  }
}

std::optional<std::string> ReadFileIfExists(const std::string& path) {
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
  return contents.str();
}

std::string_view FormatHexFloat(double value, std::array<char, 48>& buffer) {
  if (std::isnan(value)) {
    // %a prints every NaN as "nan" or "-nan": the payload needs the raw bits.
    const int n = std::snprintf(buffer.data(), buffer.size(), "nan %016" PRIx64, DoubleBits(value));
    return std::string_view(buffer.data(), static_cast<std::size_t>(n));
  }
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // std::to_chars's hex form is %a's without the "0x" (and with the shortest mantissa, which
  // is as exact): several times faster than snprintf, and an agent writes p numbers a file.
  char* at = buffer.data();
  if (std::signbit(value)) *at++ = '-';
  *at++ = '0';
  *at++ = 'x';
  const std::to_chars_result end = std::to_chars(at, buffer.data() + buffer.size(),
                                                 std::fabs(value), std::chars_format::hex);
  return std::string_view(buffer.data(), static_cast<std::size_t>(end.ptr - buffer.data()));
}

std::string FormatHexFloat(double value) {
  std::array<char, 48> buffer;
  return std::string(FormatHexFloat(value, buffer));
}

std::optional<double> ParseHexFloat(const std::string& text) {
  double value = 0.0;
  if (text.rfind("nan ", 0) == 0) {
    const std::string digits = text.substr(4);
    if (digits.size() != 16) return std::nullopt;
    for (const char c : digits) {
      if (!std::isxdigit(static_cast<unsigned char>(c))) return std::nullopt;
    }
    const uint64_t bits = std::strtoull(digits.c_str(), nullptr, 16);
    std::memcpy(&value, &bits, sizeof value);
    if (!std::isnan(value)) return std::nullopt;
    return value;
  }
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return std::nullopt;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return std::nullopt;
  return value;
}

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::string WithChecksum(const std::string& body) {
  std::string text = body;
  AppendChecksum(text);
  return text;
}

void AppendChecksum(std::string& text) {
  const std::string checksum = ChecksumHex(text);
  text.append(kChecksumKey).append(checksum).append("\n").append(kEndLine);
}

ChecksumVerdict VerifyChecksum(const std::string& text) {
  ChecksumVerdict verdict;
  // The checksum line must be the second to last line, "end" the last.
  const std::string trailer = std::string("\n") + kEndLine;
  if (text.size() < trailer.size() ||
      text.compare(text.size() - trailer.size(), trailer.size(), trailer) != 0) {
    verdict.problem = "truncated: missing the final 'end' line";
    return verdict;
  }
  const std::string checksum_start = std::string("\n") + kChecksumKey;
  const size_t checksum_line = text.rfind(checksum_start, text.size() - trailer.size());
  if (checksum_line == std::string::npos) {
    verdict.problem = "truncated: missing checksum line";
    return verdict;
  }
  const size_t digits = checksum_line + checksum_start.size();
  const std::string stored = text.substr(digits, text.size() - trailer.size() - digits);
  const std::string_view body(text.data(), checksum_line + 1);
  const std::string expected = ChecksumHex(body);
  if (stored != expected) {
    verdict.problem =
        "corrupt: checksum " + stored + " does not match contents (" + expected + ")";
    return verdict;
  }
  verdict.body = std::string(body);
  return verdict;
}

}  // namespace dlc
