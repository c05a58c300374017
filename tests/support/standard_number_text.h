#pragma once

// The texts of dlc's two number forms as the standard library writes them: the independent
// truth that the hand-written and cached formatting (WriteHexFloat, FormattedVectorCache,
// HistoryRowWriter) is compared with.

#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace dlc {
namespace test {

/// FormatHexFloat's text from std::to_chars(chars_format::hex) of |value| after the sign and
/// "0x", "inf"/"-inf", and printf's "nan %016" PRIx64 of a NaN's bits.
inline std::string StandardHexFloat(double value) {
  char buffer[64];
  if (std::isnan(value)) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    std::snprintf(buffer, sizeof buffer, "nan %016" PRIx64, bits);
    return buffer;
  }
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::string text = std::signbit(value) ? "-0x" : "0x";
  const std::to_chars_result end =
      std::to_chars(buffer, buffer + sizeof buffer, std::fabs(value), std::chars_format::hex);
  return text.append(buffer, end.ptr);
}

/// The shortest text that reads back as `value` (history.csv's form): std::to_chars.
inline std::string StandardShortest(double value) {
  char buffer[64];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

}  // namespace test
}  // namespace dlc
