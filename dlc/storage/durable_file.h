#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dlc {

/// Durable text files: written atomically, numbers stored losslessly, contents checksummed.
/// Every file a process must find intact after a crash or a restart (an agent's memory, its
/// outputs, its report) is written with these, so that a reader sees the old file or the new
/// one, never a mix, and a damaged file is refused instead of being learned from.

/// A durable file that could not be written or read: what() is "<path>: <problem>", and both
/// parts are kept, so that a caller can say more (e.g. which file it was and how to fix it).
class DurableFileError : public std::runtime_error {
 public:
  /// The error of `path`: `problem` says what is wrong, e.g. "cannot rename: No space left".
  DurableFileError(const std::string& path, const std::string& problem)
      : std::runtime_error(path + ": " + problem), path_(path), problem_(problem) {}
  const std::string& path() const { return path_; }        ///< the file
  const std::string& problem() const { return problem_; }  ///< what is wrong with it

 private:
  std::string path_;
  std::string problem_;
};

/// The calls that make written bytes last, each as its system call: given a file descriptor,
/// 0 on success or -1 with errno. SystemSyncCalls() are the system's; a test passes counting
/// ones to see how many a write costs.
struct SyncCalls {
  std::function<int(int fd)> file;    ///< a whole file, data and metadata: fsync(2)
  std::function<int(int fd)> data;    ///< a file's bytes and size (not its times): fdatasync(2)
  std::function<int(int fd)> folder;  ///< a folder's entries (a rename, a new file): fsync(2)
};
/// The system's calls: fsync, fdatasync and fsync.
const SyncCalls& SystemSyncCalls();

/// Writes `content` to `path` atomically: a unique temporary file beside the target, every byte
/// written and fsynced (syncs.file), renamed over the target, then the folder fsynced
/// (syncs.folder) so that the rename lasts. The file gets mode 0644. On failure the old file (if
/// any) is left as it was, no temporary remains, and DurableFileError is thrown.
void WriteFileAtomically(const std::string& path, const std::string& content,
                         const SyncCalls& syncs = SystemSyncCalls());

/// Writes all of `bytes` to the open file `fd` from offset `offset` (pwrite), retrying short and
/// interrupted writes. False with errno set when it cannot.
bool WriteAllAt(int fd, std::string_view bytes, long offset);
/// The same at the file's offset (write): for an O_APPEND file, at its end.
bool WriteAll(int fd, std::string_view bytes);

/// The contents of the regular file `path`, or nullopt when it does not exist. Throws
/// DurableFileError when it exists but is not a regular file or cannot be read.
std::optional<std::string> ReadFileIfExists(const std::string& path);

/// `value` as text that ParseHexFloat() turns back into the very same bits: a C99 hexadecimal
/// float like printf's %a, e.g. "0x1.8p+1" (exact for every finite double, -0.0 and denormals
/// included), "inf" and "-inf", and
/// "nan <16 hex digits of the raw bits>" for a NaN, which keeps its sign and payload.
std::string FormatHexFloat(double value);
/// The same text, written into `buffer` (no allocation): a view of it.
std::string_view FormatHexFloat(double value, std::array<char, 48>& buffer);
/// The same text, written from `out` on (room for kHexFloatCapacity characters, the longest
/// being "-0x1.fffffffffffffp+1023" and "nan " with 16 digits): returns its end. A NumberFormat
/// (dlc/common/formatted_vector_cache.h), for the texts an agent writes again unchanged.
char* WriteHexFloat(double value, char* out);
/// Room enough for any WriteHexFloat() text.
inline constexpr int kHexFloatCapacity = 32;

/// Parses FormatHexFloat()'s text (or any number strtod reads). Returns nullopt unless `text`
/// is exactly one number, without surrounding spaces.
std::optional<double> ParseHexFloat(const std::string& text);

/// The 64-bit FNV-1a hash of `bytes`: cheap, and any changed byte changes it.
uint64_t Fnv1a64(std::string_view bytes);

/// A checksummed file: `body` followed by the lines "checksum <16 hex digits>" (FNV-1a 64 of
/// every byte of the body) and "end". The checksum catches corruption, the end line truncation.
/// Precondition: `body` is not empty and ends with '\n' (a header line at least).
std::string WithChecksum(const std::string& body);
/// Appends the same two lines to `text` (the body) in place: no copy of a large file's text.
void AppendChecksum(std::string& text);

/// What VerifyChecksum() found in a file made by WithChecksum().
struct ChecksumVerdict {
  std::string body;     ///< the bytes above the checksum line; meaningful when problem is empty
  std::string problem;  ///< empty when intact; else what is wrong, e.g. "corrupt: checksum ..."
};

/// Checks that `text` is a body followed by its correct checksum line and the end line.
ChecksumVerdict VerifyChecksum(const std::string& text);

}  // namespace dlc
