#include "cli/scenario_command.h"

#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "dlc/storage/durable_file.h"
#include "dlc/scenario/scenario.h"
#include "dlc/common/scenario_error.h"

namespace dlc {

void RunScenarioChain(const ChainScenarioOptions& options, const std::string& out_path) {
  std::string text;
  try {
    text = ChainScenarioText(options);
  } catch (const std::invalid_argument& bad_option) {
    throw ScenarioError(bad_option.what());
  }
  if (out_path.empty()) {
    std::cout << text;
    return;
  }
  const std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  WriteFileAtomically(out_path, text);
  // Read back by the loader every command uses: what was written is a valid scenario.
  const Scenario scenario = LoadScenario(out_path);
  int states = 0;
  for (const LtiSubsystem& subsystem : scenario.plant.lti.subsystems) {
    states += static_cast<int>(subsystem.A.rows());
  }
  std::cout << "dlc scenario: wrote " << out_path << ": " << scenario.num_axes() << " axes, "
            << states << " states, p = " << scenario.steps() << ", " << scenario.repetitions
            << " repetitions; predicted convergence: dlc analyze " << out_path << " --out DIR"
            << std::endl;
}

}  // namespace dlc
