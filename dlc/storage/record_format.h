#pragma once

#include <array>
#include <charconv>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "dlc/common/formatted_vector_cache.h"
#include "dlc/storage/durable_file.h"

namespace dlc {

/// The one text layout of dlc's record files: an agent's files (its memory, what it learned, its
/// outputs), the coordinator's journal blocks and its record of a completed run, and a key set's
/// files. One item a line, so that a human can read a file and a diff shows what changed:
///   # TEXT                 a comment (where the reader allows them: AllowComments())
///   FORMAT VERSION         the header, e.g. "dlc-axis-memory 1"
///   NAME FIELD ...         an item: its name, then its fields, each after one space
///   NAME N                 a vector over lines (Vector()): followed by N lines of one real each
///   NAME N V ...           a vector on its line (Row())
///   checksum <16 hex>      when checksummed (WithChecksum(): FNV-1a 64 of every byte above)
///   end
/// A field is an integer (decimal), a real (FormatHexFloat: every double reads back bit for bit,
/// a NaN's sign and payload included, as the two words "nan" and its 16 hex digits) or a word.

/// Builds a record's text line by line (RecordReader reads it back). Appends in place: no stream
/// and no allocation per number, for records of many numbers (an agent writes p of them a
/// repetition). A vector written again unchanged in every record (the desired trajectory) can
/// take its text from a FormattedVectorCache the writer's owner keeps (ReuseTexts()).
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

  /// The line "<name> <n>", then each of the n values on a line of its own.
  void Vector(std::string_view name, const Eigen::VectorXd& values);
  /// The line "<name> <n> <v0> ... <vn-1>": `size` values, each written as a double (so that a
  /// vector of flags reads back as RecordLine::Reals()).
  template <typename Values>
  void Row(std::string_view name, const Values& values, long size) {
    text_.append(name);
    AppendField(size);
    scratch_.resize(static_cast<std::size_t>(size));
    for (long k = 0; k < size; ++k) scratch_[k] = static_cast<double>(values[k]);
    AppendRowValues(name);
  }

  /// From now on, the values of every Vector() (or Row()) named `name` are written by `cache`:
  /// the same text, formatted only when they differ from the values it kept (for a vector
  /// written unchanged record after record, by an owner that outlives the records). A later
  /// call for the same name replaces the cache. Preconditions: `cache` writes WriteHexFloat()
  /// with the separator '\n' for a Vector(), ' ' for a Row() (checked when used:
  /// std::invalid_argument); `name` (e.g. a literal) and `cache` outlive the writer.
  void ReuseTexts(std::string_view name, FormattedVectorCache& cache);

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

  // Row()'s values (in scratch_), each after a space, and the newline.
  void AppendRowValues(std::string_view name);
  // The cache ReuseTexts() gave for `name`, or null; refuses one of another format or of a
  // separator other than `separator`.
  FormattedVectorCache* CacheFor(std::string_view name, char separator) const;

  std::string text_;
  std::vector<std::pair<std::string_view, FormattedVectorCache*>> caches_;  // ReuseTexts()
  std::vector<double> scratch_;  // a Row()'s values as doubles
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
  /// The next `size` fields: reals. Precondition: 0 <= size <= kMaxCount.
  Eigen::VectorXd Reals(long size);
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
  /// A vector over lines (RecordWriter::Vector()): "<name> <n>", then n lines of one real each.
  Eigen::VectorXd Vector(std::string_view name);
  /// The n lines of one real of a vector whose line "<name> <n>" was read with Count().
  Eigen::VectorXd Values(std::string_view name, long size);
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

}  // namespace dlc
