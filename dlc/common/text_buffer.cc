#include "dlc/common/text_buffer.h"

#include <charconv>

namespace dlc {

namespace {
// Enough for any double's shortest form (at most 24 characters, e.g. -2.2250738585072014e-308)
// and any 64-bit integer.
constexpr int kNumberCapacity = 32;
}  // namespace

char* WriteShortest(double value, char* out) {
  return std::to_chars(out, out + kNumberCapacity, value).ptr;
}

// Every number is appended as (pointer, length): append(first, last) is the iterator-range
// overload, which goes through std::string's general replace (_M_replace, a tenth of the rows'
// cost).
TextBuffer& TextBuffer::operator<<(double value) {
  char digits[kNumberCapacity];
  text_.append(digits, static_cast<std::size_t>(WriteShortest(value, digits) - digits));
  return *this;
}

template <typename Integer>
TextBuffer& TextBuffer::AppendInteger(Integer value) {
  char digits[kNumberCapacity];
  const std::to_chars_result result = std::to_chars(digits, digits + kNumberCapacity, value);
  text_.append(digits, static_cast<std::size_t>(result.ptr - digits));
  return *this;
}

template TextBuffer& TextBuffer::AppendInteger(int);
template TextBuffer& TextBuffer::AppendInteger(long);
template TextBuffer& TextBuffer::AppendInteger(unsigned long);

}  // namespace dlc
