// Implemented with the distributed processes (issue 3).
#include "cli/launch_command.h"

#include <iostream>

namespace dlc {

int RunLaunch(const std::string&, const std::vector<std::string>&, const std::string&,
              const std::string&) {
  std::cerr << "dlc launch: not built yet\n";
  return 2;
}

}  // namespace dlc
