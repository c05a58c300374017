#include "dlc/storage/record_format.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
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
  Field(name, static_cast<long>(values.size()));
  if (FormattedVectorCache* cache = CacheFor(name, '\n')) {
    text_.append(cache->Of(values).text());
    return;
  }
  AppendFormatted(values.data(), static_cast<std::size_t>(values.size()), &WriteHexFloat, '\n',
                  text_);
}

void RecordWriter::AppendRowValues(std::string_view name) {
  if (scratch_.empty()) {
    text_.push_back('\n');
    return;
  }
  text_.push_back(' ');
  if (FormattedVectorCache* cache = CacheFor(name, ' ')) {
    text_.append(cache->Of(scratch_.data(), scratch_.size()).text());
  } else {
    AppendFormatted(scratch_.data(), scratch_.size(), &WriteHexFloat, ' ', text_);
  }
  text_.back() = '\n';  // for the space after the last value
}

void RecordWriter::ReuseTexts(std::string_view name, FormattedVectorCache& cache) {
  for (auto& [kept_name, kept_cache] : caches_) {
    if (kept_name == name) {
      kept_cache = &cache;
      return;
    }
  }
  caches_.emplace_back(name, &cache);
}

FormattedVectorCache* RecordWriter::CacheFor(std::string_view name, char separator) const {
  for (const auto& [kept_name, cache] : caches_) {
    if (kept_name != name) continue;
    if (cache->format() != &WriteHexFloat || cache->separator() != separator) {
      throw std::invalid_argument("RecordWriter: the cache for '" + std::string(name) +
                                  "' does not write WriteHexFloat() texts each followed by " +
                                  (separator == '\n' ? "a newline" : "a space"));
    }
    return cache;
  }
  return nullptr;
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

Eigen::VectorXd RecordLine::Reals(long size) {
  Eigen::VectorXd values(size);
  for (long k = 0; k < size; ++k) values(k) = Real();
  return values;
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

Eigen::VectorXd RecordReader::Vector(std::string_view name) { return Values(name, Count(name)); }

Eigen::VectorXd RecordReader::Values(std::string_view name, long size) {
  Eigen::VectorXd values(size);
  for (long k = 0; k < size; ++k) {
    RecordLine line = NextOrFail("value " + std::to_string(k + 1) + " of " + std::string(name));
    // A value line has no name: its one word (two for a NaN) is the number.
    line.at_ = 0;
    values(k) = line.Real();
    line.ExpectEnd();
  }
  return values;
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

}  // namespace dlc
