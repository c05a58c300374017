#include "cli/watch_command.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace dlc {

namespace fs = std::filesystem;

void RunWatch(const std::vector<std::string>& arguments) {
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const fs::path candidates[] = {bin / "dlc_watch", bin / ".." / "libexec" / "dlc" / "dlc_watch"};
  for (const fs::path& program : candidates) {
    if (::access(program.c_str(), X_OK) != 0) continue;
    std::vector<std::string> argv = {program.string()};
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    std::vector<char*> pointers;
    for (std::string& a : argv) pointers.push_back(a.data());
    pointers.push_back(nullptr);
    ::execv(program.c_str(), pointers.data());
    throw std::runtime_error("cannot run " + program.string() + ": " + std::strerror(errno));
  }
  throw std::runtime_error("dlc watch needs the program dlc_watch, found neither at " +
                           candidates[0].string() + " nor at " +
                           candidates[1].lexically_normal().string() +
                           "; reinstall dlc (or build the target dlc_watch)");
}

}  // namespace dlc
