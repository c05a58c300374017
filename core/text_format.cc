#include "core/text_format.h"

#include <charconv>
#include <sstream>

namespace dlc {

std::string FormatNumber(double value, int precision) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

std::string FormatShortest(double value) {
  char text[32];
  const std::to_chars_result result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

std::string FormatSeconds(std::chrono::steady_clock::duration duration) {
  return FormatNumber(std::chrono::duration<double>(duration).count()) + " s";
}

}  // namespace dlc
