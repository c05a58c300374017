#pragma once

#include <string>
#include <vector>

namespace dlc {

/// `dlc split SCENARIO [--set key=value]... --out DIR`: writes each process's own file of the
/// study (dlc/scenario/process_config.h): DIR/plant.yaml, DIR/axis<i>.yaml, DIR/coordinator.yaml, and
/// prints them with the command that runs each. Copy each file to its machine.
void RunSplit(const std::string& scenario_path, const std::vector<std::string>& overrides,
              const std::string& out_dir);

}  // namespace dlc
