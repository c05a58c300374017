#pragma once

#include <chrono>
#include <string>

namespace dlc {

/// A number as people read it in an error message: shortest default form (1e-11, 0.5, 985.6),
/// with up to `precision` significant digits.
std::string FormatNumber(double value, int precision = 6);

/// A duration in seconds, e.g. "10 s", "0.05 s".
std::string FormatSeconds(std::chrono::steady_clock::duration duration);

}  // namespace dlc
