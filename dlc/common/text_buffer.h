#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

namespace dlc {

/// Writes the shortest text that reads back as exactly `value` (TextBuffer's form) from `out`
/// on, and returns its end; `out` has room for 32 characters (kNumberTextCapacity). A
/// NumberFormat (formatted_vector_cache.h), for the texts history.csv writes again unchanged.
char* WriteShortest(double value, char* out);

/// Text built by appending, every number written in place by std::to_chars: no std::string, no
/// stream and no locale per number. For files of many numbers (history.csv has a million at
/// p = 10,000), where formatting, not the study, would otherwise be most of a run's cost.
///
/// A double is written as the shortest text that reads back (strtod) as exactly that double,
/// bit for bit: 0.1, 0.30000000000000004, 1e-300, -0, 5e-324; the same text as FormatShortest().
class TextBuffer {
 public:
  /// Reserves room for `bytes` characters: a caller that knows the size avoids regrowing.
  explicit TextBuffer(std::size_t bytes = 0) { text_.reserve(bytes); }
  /// Room for `bytes` characters in all (at least), e.g. before appending many numbers.
  void Reserve(std::size_t bytes) { text_.reserve(bytes); }

  /// Appends one character.
  TextBuffer& operator<<(char c) {
    text_.push_back(c);
    return *this;
  }
  /// Appends `text` as it is.
  TextBuffer& operator<<(std::string_view text) {
    text_.append(text);
    return *this;
  }
  /// Appends the NUL-terminated `text`. Precondition: not null.
  TextBuffer& operator<<(const char* text) { return *this << std::string_view(text); }
  /// @{
  /// Appends the integer in decimal, e.g. "-42".
  TextBuffer& operator<<(int value) { return AppendInteger(value); }
  TextBuffer& operator<<(long value) { return AppendInteger(value); }
  TextBuffer& operator<<(unsigned long value) { return AppendInteger(value); }
  /// @}
  /// Shortest round-trip form.
  TextBuffer& operator<<(double value);

  /// The text so far.
  const std::string& str() const { return text_; }
  /// Its length in bytes.
  std::size_t size() const { return text_.size(); }
  /// The text, moved out (no copy of a file-sized string); the buffer is left empty.
  std::string Release() { return std::exchange(text_, {}); }

 private:
  template <typename Integer>
  TextBuffer& AppendInteger(Integer value);

  std::string text_;
};

}  // namespace dlc
