#pragma once

#include <chrono>
#include <string>

namespace dlc {

/// A number as people read it in an error message: shortest default form (1e-11, 0.5, 985.6),
/// with up to `precision` significant digits.
std::string FormatNumber(double value, int precision = 6);

/// The shortest text that reads back as exactly `value` (0.02, 0.1, 1e-11, 0.30000000000000004):
/// for numbers that must round-trip, like a sample time written to a file or compared across
/// processes.
std::string FormatShortest(double value);

/// A duration in seconds, e.g. "10 s", "0.05 s".
std::string FormatSeconds(std::chrono::steady_clock::duration duration);

}  // namespace dlc
