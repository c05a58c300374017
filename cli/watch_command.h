#pragma once

#include <string>
#include <vector>

namespace dlc {

/// `dlc watch [--lcm-url URL] [--keys FILE] [--repetitions N]`: replaces this process by the
/// dlc_watch program beside it (it links LCM; dlc does not) with `args`, its options. Throws
/// std::runtime_error when dlc_watch is missing or cannot be run.
[[noreturn]] void RunWatch(const std::vector<std::string>& args);

}  // namespace dlc
