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

char* WriteHexFloat(double value, char* out) {
  static constexpr char kHexDigits[] = "0123456789abcdef";
  const uint64_t bits = DoubleBits(value);
  const int biased_exponent = static_cast<int>((bits >> 52) & 0x7ff);
  uint64_t mantissa = bits & ((uint64_t{1} << 52) - 1);
  const auto hex = [&](uint64_t digits, int count) {
    for (int shift = 4 * (count - 1); shift >= 0; shift -= 4) {
      *out++ = kHexDigits[(digits >> shift) & 0xf];
    }
  };
  if (biased_exponent == 0x7ff) {
    if (mantissa != 0) {
      // %a prints every NaN as "nan" or "-nan": the payload needs the raw bits.
      std::memcpy(out, "nan ", 4);
      out += 4;
      hex(bits, 16);
      return out;
    }
    if (bits >> 63) *out++ = '-';
    std::memcpy(out, "inf", 3);
    return out + 3;
  }
  // What std::to_chars(chars_format::hex) writes for |value|, after the sign and "0x": the
  // leading digit (0 only for zero and subnormals), the 13 hex digits of the fraction without
  // their trailing zeros (and no point when none is left), "p", the exponent's sign and its
  // decimal digits; -1022 for a subnormal, 0 for zero. Written by hand, since this is most of
  // the cost of an agent's record (p numbers a repetition); hex_float_test compares it with
  // std::to_chars over millions of bit patterns and every edge.
  if (bits >> 63) *out++ = '-';
  *out++ = '0';
  *out++ = 'x';
  *out++ = biased_exponent == 0 ? '0' : '1';
  int exponent = 0;
  if (biased_exponent != 0) {
    exponent = biased_exponent - 1023;
  } else if (mantissa != 0) {
    exponent = -1022;
  }
  if (mantissa != 0) {
    *out++ = '.';
    const int trailing_zero_digits = __builtin_ctzll(mantissa) / 4;
    hex(mantissa >> (4 * trailing_zero_digits), 13 - trailing_zero_digits);
  }
  *out++ = 'p';
  *out++ = exponent < 0 ? '-' : '+';
  unsigned magnitude = static_cast<unsigned>(exponent < 0 ? -exponent : exponent);
  char digits[4];
  int count = 0;
  do {
    digits[count++] = static_cast<char>('0' + magnitude % 10);
    magnitude /= 10;
  } while (magnitude != 0);
  while (count > 0) *out++ = digits[--count];
  return out;
}

std::string_view FormatHexFloat(double value, std::array<char, 48>& buffer) {
  const char* end = WriteHexFloat(value, buffer.data());
  return std::string_view(buffer.data(), static_cast<std::size_t>(end - buffer.data()));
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
