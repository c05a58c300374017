#include "dlc/common/text_format.h"

#include <sstream>

#include "dlc/common/text_buffer.h"

namespace dlc {

std::string FormatNumber(double value, int precision) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

std::string FormatShortest(double value) { return (TextBuffer() << value).str(); }

std::string FormatSeconds(std::chrono::steady_clock::duration duration) {
  return FormatNumber(std::chrono::duration<double>(duration).count()) + " s";
}

}  // namespace dlc
