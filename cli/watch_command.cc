#include "cli/watch_command.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

namespace dlc {

namespace fs = std::filesystem;

void RunWatch(const std::vector<std::string>& args) {
  const fs::path watcher = fs::read_symlink("/proc/self/exe").parent_path() / "dlc_watch";
  if (!fs::exists(watcher)) {
    throw std::runtime_error(watcher.string() + " not found; build it: cmake --build <build dir> "
                             "--target dlc_watch");
  }
  std::vector<std::string> command = {watcher.string()};
  command.insert(command.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (const std::string& arg : command) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  ::execv(argv[0], argv.data());
  throw std::runtime_error("cannot run " + watcher.string() + ": " + std::strerror(errno));
}

}  // namespace dlc
