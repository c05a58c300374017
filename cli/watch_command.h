#pragma once

#include <string>
#include <vector>

namespace dlc {

/// `dlc watch [OPTIONS]`: runs the program dlc_watch (cli/watch_main.cc) with `arguments`, in
/// place of this process: beside `dlc` in a build tree, in ../libexec/dlc when installed. A
/// program of its own because it needs LCM, which `dlc` never links. Returns only on failure:
/// throws std::runtime_error naming the program it looked for and where.
[[noreturn]] void RunWatch(const std::vector<std::string>& arguments);

}  // namespace dlc
