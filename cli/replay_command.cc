#include "cli/replay_command.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "dlc/protocol/key_set.h"
#include "dlc/protocol/role.h"

namespace dlc {

namespace fs = std::filesystem;

std::vector<std::string> ReplayCommand(const ReplayOptions& options,
                                       const std::string& coordinator) {
  if (options.config_path.empty() == options.scenario_path.empty()) {
    throw std::runtime_error(
        "dlc replay needs the run's coordinator file or its scenario, exactly one: --config "
        "OUT/config/coordinator.yaml (dlc launch writes it) or --scenario S [--set ...] as the "
        "run was launched");
  }
  std::vector<std::string> argv = {coordinator, "--replay", options.log, "--out",
                                   options.out_dir};
  if (!options.config_path.empty()) {
    argv.insert(argv.end(), {"--config", options.config_path});
  } else {
    argv.insert(argv.end(), {"--scenario", options.scenario_path});
    for (const std::string& o : options.overrides) argv.insert(argv.end(), {"--set", o});
  }
  // The coordinator's key checks everything a run folder is made of: the reports and the
  // plant's status (its link keys) and DLC_REPETITION (its own signature).
  // A key set's folder (as dlc launch --keys takes it), or the coordinator's file itself.
  if (!options.keys_dir.empty()) {
    argv.insert(argv.end(), {"--keys", fs::is_directory(options.keys_dir)
                                           ? KeyPath(options.keys_dir, Role::Coordinator())
                                           : options.keys_dir});
  }
  if (!options.session.empty()) argv.insert(argv.end(), {"--session", options.session});
  if (!options.plots) argv.push_back("--no-plots");
  if (options.force) argv.push_back("--force");
  return argv;
}

void RunReplay(const ReplayOptions& options) {
  const fs::path coordinator = fs::read_symlink("/proc/self/exe").parent_path() / "coordinator";
  if (!fs::exists(coordinator)) {
    throw std::runtime_error(coordinator.string() +
                             " not found: dlc replay runs the run's coordinator on the log; "
                             "build it: cmake --build <build dir> --target coordinator");
  }
  const std::vector<std::string> command = ReplayCommand(options, coordinator.string());
  std::vector<char*> argv;
  for (const std::string& arg : command) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  ::execv(argv[0], argv.data());
  throw std::runtime_error("cannot run " + command.front() + ": " + std::strerror(errno));
}

}  // namespace dlc
