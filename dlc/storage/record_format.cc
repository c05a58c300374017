#include "dlc/storage/record_format.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace dlc {
namespace {

// A line's words are separated by spaces or tabs (the writer puts one space).
bool IsSpace(char c) { return c == ' ' || c == '\t'; }

std::string Shorten(std::string_view text) {
  return text.size() <= 40 ? std::string(text) : std::string(text.substr(0, 40)) + "...";
}

// Throws `refuse`'s exception for `problem` (and a logic_error when the refusal returned).
[[noreturn]] void RefuseWith(const RecordReader::Refusal& refuse, const std::string& problem) {
  refuse(problem);
  throw std::logic_error("RecordReader: the refusal returned for: " + problem);
}

// A vector's line ends with this word (RecordWriter::Vector()).
constexpr std::string_view kBinary64 = "binary64";

static_assert(std::numeric_limits<double>::is_iec559 && sizeof(double) == 8,
              "a vector's values are stored as IEEE 754 binary64");
#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "a vector's values are stored little-endian, as this machine's doubles must be"
#endif

// The bytes of a vector's `count` values (its line's newline after them not counted).
std::size_t ValuesBytes(long count) { return sizeof(double) * static_cast<std::size_t>(count); }

// The count of a vector's line "<name> <n> binary64" (the three words, one space apart), or
// nullopt when `line` is not one.
std::optional<long> BinaryVectorCount(std::string_view line) {
  if (line.size() <= kBinary64.size() + 1) return std::nullopt;
  const std::size_t words = line.size() - kBinary64.size();  // the name and the count, a space
  if (line.substr(words) != kBinary64 || line[words - 1] != ' ') return std::nullopt;
  const std::string_view head = line.substr(0, words - 1);
  const std::size_t space = head.rfind(' ');
  if (space == std::string_view::npos || space == 0) return std::nullopt;
  const std::string_view digits = head.substr(space + 1);
  long count = 0;
  const std::from_chars_result parsed =
      std::from_chars(digits.data(), digits.data() + digits.size(), count);
  if (parsed.ec != std::errc() || parsed.ptr != digits.data() + digits.size() || count < 0 ||
      count > RecordLine::kMaxCount) {
    return std::nullopt;
  }
  return count;
}

bool IsHexWord(std::string_view word) {
  if (word.size() != 16) return false;
  for (const char c : word) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

}  // namespace

// --- RecordWriter --------------------------------------------------------------------------

void RecordWriter::Header(std::string_view format, int version) { Field(format, version); }

void RecordWriter::Comment(std::string_view text) {
  text_.append("# ").append(text).push_back('\n');
}

void RecordWriter::Vector(std::string_view name, const Eigen::VectorXd& values) {
  Field(name, static_cast<long>(values.size()), kBinary64);
  text_.append(reinterpret_cast<const char*>(values.data()), ValuesBytes(values.size()));
  text_.push_back('\n');
}

void RecordWriter::Flags(std::string_view name, const std::vector<std::int8_t>& flags) {
  Eigen::VectorXd values(static_cast<Eigen::Index>(flags.size()));
  for (std::size_t k = 0; k < flags.size(); ++k) values(static_cast<Eigen::Index>(k)) = flags[k];
  Vector(name, values);
}

std::string RecordWriter::Checksummed() const {
  std::string text;
  text.reserve(text_.size() + 32);
  text = text_;
  AppendChecksum(text);
  return text;
}

// --- RecordLine ----------------------------------------------------------------------------

RecordLine::RecordLine(const RecordReader& reader, std::string_view text, int number)
    : reader_(&reader), text_(text), number_(number) {
  name_ = TakeWord();
}

std::string_view RecordLine::TakeWord() {
  while (at_ < text_.size() && IsSpace(text_[at_])) ++at_;
  const std::size_t start = at_;
  while (at_ < text_.size() && !IsSpace(text_[at_])) ++at_;
  return text_.substr(start, at_ - start);
}

bool RecordLine::AtEnd() const {
  for (std::size_t k = at_; k < text_.size(); ++k) {
    if (!IsSpace(text_[k])) return false;
  }
  return true;
}

std::string_view RecordLine::Word(std::string_view what) {
  const std::string_view word = TakeWord();
  if (word.empty()) Fail("'" + Shorten(text_) + "' ends before " + std::string(what));
  return word;
}

void RecordLine::ExpectWord(std::string_view word) {
  const std::string_view got = Word("'" + std::string(word) + "'");
  if (got != word) {
    Fail("expected '" + std::string(word) + "', got '" + Shorten(got) + "' in '" +
         Shorten(text_) + "'");
  }
}

long RecordLine::Integer() {
  const std::string word(Word("an integer"));
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(word.c_str(), &end, 10);
  if (*end != '\0' || errno != 0) {
    Fail("bad " + std::string(name_) + " '" + Shorten(word) + "' (not an integer)");
  }
  return value;
}

long RecordLine::Count() {
  const std::string word(Word("a count"));
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(word.c_str(), &end, 10);
  if (*end != '\0' || errno != 0 || value < 0 || value > kMaxCount) {
    Fail("bad " + std::string(name_) + " '" + Shorten(word) + "' (not a count from 0 to " +
         std::to_string(kMaxCount) + ")");
  }
  return value;
}

double RecordLine::Real() {
  std::string word(Word("a number"));
  // FormatHexFloat writes a NaN as "nan <its 16 hex digits>": two words, one number.
  if (word == "nan") {
    const std::size_t before = at_;
    const std::string_view payload = TakeWord();
    if (IsHexWord(payload)) {
      word.append(" ").append(payload);
    } else {
      at_ = before;
    }
  }
  const std::optional<double> value = ParseHexFloat(word);
  if (!value) Fail("bad number '" + Shorten(word) + "' in '" + Shorten(text_) + "'");
  return *value;
}

void RecordLine::ExpectEnd() {
  if (!AtEnd()) Fail("unexpected '" + Shorten(TakeWord()) + "' in '" + Shorten(text_) + "'");
}

void RecordLine::Fail(const std::string& problem) const {
  reader_->Refuse("line " + std::to_string(number_) + ": " + problem);
}

// --- RecordReader --------------------------------------------------------------------------

RecordReader::RecordReader(std::string text, Refusal refuse, int first_line)
    : text_(std::move(text)), refuse_(std::move(refuse)), line_(first_line - 1) {}

std::string RecordReader::HeaderProblem(std::string_view first_line, std::string_view format,
                                        int version, std::string_view what) {
  const std::string expected = std::string(format) + " " + std::to_string(version);
  if (first_line == expected) return "";
  if (first_line.substr(0, format.size() + 1) == std::string(format) + " ") {
    return "unsupported format '" + Shorten(first_line) + "' (this build reads '" + expected +
           "')";
  }
  return "not " + std::string(what) + " (expected the header '" + expected + "')";
}

std::optional<RecordReader> RecordReader::OpenChecksummed(const std::string& path,
                                                          std::string_view format, int version,
                                                          std::string_view what,
                                                          Refusal refuse) {
  std::optional<std::string> text;
  try {
    text = ReadFileIfExists(path);
  } catch (const DurableFileError& e) {
    RefuseWith(refuse, e.problem());
  }
  if (!text) return std::nullopt;
  if (text->empty()) RefuseWith(refuse, "empty file (truncated?)");
  // The header first: an older format (without a checksum) is named as such.
  const std::string problem =
      HeaderProblem(std::string_view(*text).substr(0, text->find('\n')), format, version, what);
  if (!problem.empty()) RefuseWith(refuse, "line 1: " + problem);
  ChecksumVerdict verdict = VerifyChecksum(*text);
  if (!verdict.problem.empty()) RefuseWith(refuse, verdict.problem);
  RecordReader reader(std::move(verdict.body), std::move(refuse));
  reader.Header(format, version, what);
  return reader;
}

void RecordReader::Header(std::string_view format, int version, std::string_view what) {
  const RecordLine line = NextOrFail("the header '" + std::string(format) + " " +
                                     std::to_string(version) + "'");
  const std::string problem = HeaderProblem(line.text_, format, version, what);
  if (!problem.empty()) Fail(problem);
}

std::optional<std::string_view> RecordReader::NextText() {
  while (at_ < text_.size()) {
    const std::size_t newline = text_.find('\n', at_);
    const std::size_t end = newline == std::string::npos ? text_.size() : newline;
    const std::string_view line = std::string_view(text_).substr(at_, end - at_);
    at_ = end + 1;
    ++line_;
    if (comments_ && (line.empty() || line[0] == '#')) continue;
    return line;
  }
  return std::nullopt;
}

std::optional<RecordLine> RecordReader::Next() {
  const std::optional<std::string_view> text = NextText();
  if (!text) return std::nullopt;
  return RecordLine(*this, *text, line_);
}

bool RecordReader::NextIs(std::string_view name) {
  const std::size_t at = at_;
  const int line = line_;
  const std::optional<std::string_view> text = NextText();
  const bool is = text && RecordLine(*this, *text, line_).name() == name;
  at_ = at;
  line_ = line;
  return is;
}

RecordLine RecordReader::NextOrFail(std::string_view expecting) {
  std::optional<RecordLine> line = Next();
  if (!line) {
    Refuse("line " + std::to_string(line_ + 1) + ": truncated: the record ends before " +
           std::string(expecting));
  }
  return *line;
}

RecordLine RecordReader::Item(std::string_view name, std::string_view fields) {
  const std::string expected =
      "'" + std::string(name) + (fields.empty() ? "" : " " + std::string(fields)) + "'";
  RecordLine line = NextOrFail(expected);
  if (line.name() != name) Fail("expected " + expected + ", got '" + Shorten(line.text_) + "'");
  return line;
}

long RecordReader::Integer(std::string_view name) {
  RecordLine line = Item(name, "<integer>");
  const long value = line.Integer();
  line.ExpectEnd();
  return value;
}

long RecordReader::Count(std::string_view name) {
  RecordLine line = Item(name, "<n>");
  const long value = line.Count();
  line.ExpectEnd();
  return value;
}

double RecordReader::Real(std::string_view name) {
  RecordLine line = Item(name, "<number>");
  const double value = line.Real();
  line.ExpectEnd();
  return value;
}

Eigen::VectorXd RecordReader::Vector(std::string_view name) {
  RecordLine line = Item(name, "<n> binary64");
  const long size = line.Count();
  line.ExpectWord(kBinary64);
  line.ExpectEnd();
  const std::size_t bytes = ValuesBytes(size);
  ++line_;  // the values: one line
  if (at_ > text_.size() || text_.size() - at_ < bytes + 1) {
    Fail("truncated: " + std::string(name) + "'s " + std::to_string(size) +
         " values are cut off");
  }
  if (text_[at_ + bytes] != '\n') {
    Fail(std::string(name) + "'s " + std::to_string(size) +
         " values are not followed by a newline (not as many as it says?)");
  }
  Eigen::VectorXd values(size);
  if (bytes > 0) std::memcpy(values.data(), text_.data() + at_, bytes);  // an empty one has no data()
  at_ += bytes + 1;
  return values;
}

std::vector<std::int8_t> RecordReader::Flags(std::string_view name) {
  const Eigen::VectorXd values = Vector(name);
  std::vector<std::int8_t> flags;
  flags.reserve(static_cast<std::size_t>(values.size()));
  for (const double value : values) {
    if (value != 0.0 && value != 1.0) Fail(std::string(name) + " flags are 0 or 1");
    flags.push_back(static_cast<std::int8_t>(value));
  }
  return flags;
}

void RecordReader::ExpectEnd() {
  if (const std::optional<std::string_view> extra = NextText()) {
    Fail("unexpected data after the last item: '" + Shorten(*extra) + "'");
  }
}

void RecordReader::Fail(const std::string& problem) const {
  Refuse("line " + std::to_string(line_) + ": " + problem);
}

void RecordReader::Refuse(const std::string& problem) const { RefuseWith(refuse_, problem); }

std::optional<RecordExtent> FindRecordEnd(std::string_view text) {
  RecordExtent extent;
  while (extent.bytes < text.size()) {
    const std::size_t newline = text.find('\n', extent.bytes);
    if (newline == std::string_view::npos) return std::nullopt;
    const std::string_view line = text.substr(extent.bytes, newline - extent.bytes);
    extent.bytes = newline + 1;
    ++extent.lines;
    if (line == "end") return extent;
    if (const std::optional<long> count = BinaryVectorCount(line)) {
      const std::size_t bytes = ValuesBytes(*count) + 1;  // and the newline
      if (text.size() - extent.bytes < bytes) return std::nullopt;
      extent.bytes += bytes;
      ++extent.lines;
    }
  }
  return std::nullopt;
}

}  // namespace dlc
