#pragma once

#include <array>
#include <charconv>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "dlc/storage/durable_file.h"

namespace dlc {

/// The one layout of dlc's record files: an agent's files (its memory, what it learned, its
/// outputs), the coordinator's journal blocks and its record of a completed run, and a key set's
/// files. One item a line, so that a human can read the items (and a diff shows which changed);
/// a vector's values, p of them in every record of a repetition, are bytes as they are in memory,
/// so that writing and reading them costs a copy, not a text each:
///   # TEXT                 a comment (where the reader allows them: AllowComments())
///   FORMAT VERSION         the header, e.g. "dlc-axis-memory 2"
///   NAME FIELD ...         an item: its name, then its fields, each after one space
///   NAME N binary64        a vector (Vector()): the line, then its N values as IEEE 754 binary64,
///                          little-endian (8 N bytes), then a newline
///   checksum <16 hex>      when checksummed (WithChecksum(): FNV-1a 64 of every byte above)
///   end
/// A field is an integer (decimal), a real (FormatHexFloat: every double reads back bit for bit,
/// a NaN's sign and payload included, as the two words "nan" and its 16 hex digits) or a word.
/// A vector's values read back bit for bit too; they count as one line in the line numbers the
/// reader's refusals give.

/// Builds a record line by line (RecordReader reads it back). Appends in place: no stream and no
/// allocation per number.
class RecordWriter {
 public:
  /// A record without a header (e.g. a journal's repetition block).
  RecordWriter() = default;
  /// A record beginning with its header line "<format> <version>".
  RecordWriter(std::string_view format, int version) { Header(format, version); }

  /// The line "<format> <version>".
  void Header(std::string_view format, int version);
  /// The line "# <text>", for a human (RecordReader::AllowComments() reads over it).
  /// Precondition: `text` holds no newline.
  void Comment(std::string_view text);

  /// The line "<name> <field> ...": each field an integer, a double (FormatHexFloat) or text
  /// (std::string, std::string_view or const char*, written as given). Preconditions: `name` and
  /// every text field are words (non-empty, no space, tab or newline).
  template <typename... Fields>
  void Field(std::string_view name, const Fields&... fields) {
    text_.append(name);
    (AppendField(fields), ...);
    text_.push_back('\n');
  }

  /// The line "<name> <n> binary64", then the n values' bytes (IEEE 754 binary64,
  /// little-endian), then a newline. Precondition: `name` is a word.
  void Vector(std::string_view name, const Eigen::VectorXd& values);
  /// Flags (each 0 or 1) as a Vector() of their values (RecordReader::Flags() reads them).
  void Flags(std::string_view name, const std::vector<std::int8_t>& flags);

  /// Room for `bytes` characters in all, e.g. before a block of known size.
  void Reserve(std::size_t bytes) { text_.reserve(bytes); }
  /// The record so far (no checksum): e.g. for SlottedFile::Write(), whose slot has its own.
  const std::string& text() const { return text_; }
  /// The record followed by its checksum and end lines (AppendChecksum()). Precondition: it
  /// holds a line at least.
  std::string Checksummed() const;
  /// Moves the record out; the writer is left empty.
  std::string Release() { return std::exchange(text_, {}); }

 private:
  template <typename T>
  void AppendField(const T& value) {
    text_.push_back(' ');
    if constexpr (std::is_floating_point_v<T>) {
      char buffer[kHexFloatCapacity];
      // (pointer, length): append(first, last) would go through std::string's replace.
      const char* end = WriteHexFloat(static_cast<double>(value), buffer);
      text_.append(buffer, static_cast<std::size_t>(end - buffer));
    } else if constexpr (std::is_integral_v<T>) {
      static_assert(!std::is_same_v<T, bool>, "write a flag as 0 or 1");
      std::array<char, 24> buffer;
      const std::to_chars_result end =
          std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
      text_.append(buffer.data(), static_cast<std::size_t>(end.ptr - buffer.data()));
    } else {
      text_.append(std::string_view(value));
    }
  }

  std::string text_;
};

class RecordReader;

/// One line of a record as RecordReader gives it: its name (the first word) and a cursor over
/// its fields (the words after it, separated by spaces or tabs), read in order. Every refusal
/// names the line. Valid while its reader lives (and is not moved).
class RecordLine {
 public:
  /// The largest Count(): a size read from a file is refused before it is allocated.
  static constexpr long kMaxCount = 100000000;

  /// The line's first word: the item's name (a vector's value line has none: its number).
  std::string_view name() const { return name_; }
  /// The line's number in the file (RecordReader's first_line for its first line).
  int number() const { return number_; }
  /// True when every field has been read.
  bool AtEnd() const;

  /// The next field; `what` names it in the refusal when there is none.
  std::string_view Word(std::string_view what = "a field");
  /// The next field, which must be `word`.
  void ExpectWord(std::string_view word);
  /// The next field: a decimal integer.
  long Integer();
  /// The next field: an integer from 0 to kMaxCount (a size, a count, an index).
  long Count();
  /// The next field: a real (FormatHexFloat's text; a NaN is its two words).
  double Real();
  /// Refuses the line when a field is left unread.
  void ExpectEnd();

  /// Throws the reader's refusal of `problem` at this line: "line <n>: <problem>".
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  friend class RecordReader;
  RecordLine(const RecordReader& reader, std::string_view text, int number);
  // The next field's text ("" when none is left), and moves past it.
  std::string_view TakeWord();

  const RecordReader* reader_;
  std::string_view text_;
  std::size_t at_ = 0;
  std::string_view name_;
  int number_;
};

/// Reads a record written by RecordWriter, line by line. Every problem is thrown by the caller's
/// Refusal with a text naming the line ("line 4: bad number '0x1.g'"): the caller adds which file
/// it is and the fix (delete the --memory folder, make a new key set, run afresh), and throws its
/// own exception type.
class RecordReader {
 public:
  /// Throws the caller's exception for `problem`; must not return.
  using Refusal = std::function<void(const std::string& problem)>;

  /// Reads `text`: a record whose checksum (if any) is checked and cut off. Its first line is
  /// line `first_line` of the file (a record need not begin the file: a journal's block, a
  /// slot's body).
  RecordReader(std::string text, Refusal refuse, int first_line = 1);

  /// Opens the checksummed record file `path` (written as RecordWriter::Checksummed()): nullopt
  /// when it does not exist. Before anything else is read, refuses a header that is not
  /// "<format> <version>" (HeaderProblem(), so that an older format, checksummed or not, is named
  /// as such), then a checksum that does not match; the header is read. Refuses a file that
  /// cannot be read (not a regular file) with DurableFileError's problem.
  static std::optional<RecordReader> OpenChecksummed(const std::string& path,
                                                     std::string_view format, int version,
                                                     std::string_view what, Refusal refuse);

  /// The problem of a header line `first_line` that is not "<format> <version>", or "" when it
  /// is: "unsupported format '<line>' (this build reads '<format> <version>')" for another
  /// version, else "not <what> (expected the header '<format> <version>')"; `what` names the
  /// file with its article, e.g. "an axis memory file".
  static std::string HeaderProblem(std::string_view first_line, std::string_view format,
                                   int version, std::string_view what);

  /// Lets empty lines and comments ("# ...") stand anywhere; Next() reads over them.
  RecordReader& AllowComments() {
    comments_ = true;
    return *this;
  }

  /// Reads the header line, refusing it unless it is "<format> <version>" (HeaderProblem()).
  void Header(std::string_view format, int version, std::string_view what);

  /// The next line, or nullopt when the record has no more.
  std::optional<RecordLine> Next();
  /// True when the next line is an item `name` (nothing is read): for an item a record holds
  /// only sometimes.
  bool NextIs(std::string_view name);
  /// The next line, which must be an item `name`; `fields` words the refusal otherwise, e.g.
  /// "expected 'steps <n>', got 'input 12'".
  RecordLine Item(std::string_view name, std::string_view fields = "");
  /// The line "<name> <integer>".
  long Integer(std::string_view name);
  /// The line "<name> <count>" (RecordLine::Count()).
  long Count(std::string_view name);
  /// The line "<name> <real>".
  double Real(std::string_view name);
  /// A vector (RecordWriter::Vector()): the line "<name> <n> binary64", then its values' 8 n
  /// bytes and a newline. Refuses a vector cut off, or whose bytes are not followed by the
  /// newline. A vector must be read with Vector(): Next() would take its bytes for lines.
  Eigen::VectorXd Vector(std::string_view name);
  /// Flags written by RecordWriter::Flags(): refuses a value other than 0 or 1.
  std::vector<std::int8_t> Flags(std::string_view name);
  /// Refuses the record when a line is left.
  void ExpectEnd();

  /// Throws the refusal of `problem` at the line last read: "line <n>: <problem>".
  [[noreturn]] void Fail(const std::string& problem) const;
  /// The number of the line last read (first_line - 1 before the first).
  int line() const { return line_; }

 private:
  friend class RecordLine;
  // The next line, comments skipped when allowed; `expecting` words the refusal at the end.
  RecordLine NextOrFail(std::string_view expecting);
  std::optional<std::string_view> NextText();
  [[noreturn]] void Refuse(const std::string& problem) const;

  std::string text_;
  Refusal refuse_;
  std::size_t at_ = 0;
  int line_;
  bool comments_ = false;
};

/// Where a record ends in text holding records one after the other (the journal's blocks).
struct RecordExtent {
  std::size_t bytes = 0;  ///< the record's length, through its line "end"
  int lines = 0;          ///< its lines, a vector's values counted as one
};
/// The extent of the record at the start of `text` (RecordWriter::Checksummed()'s, or any that
/// ends with the line "end"), a vector's values skipped whole by their count; nullopt when
/// `text` ends before the record's line "end" (a record cut off). Checks nothing else: the
/// record's checksum and its reader do.
std::optional<RecordExtent> FindRecordEnd(std::string_view text);

}  // namespace dlc
