#include "cli/split_command.h"

#include <iostream>

#include "dlc/study/study.h"
#include "dlc/scenario/process_config.h"
#include "dlc/scenario/trajectory_note.h"

namespace dlc {

void RunSplit(const std::string& scenario_path, const std::vector<std::string>& overrides,
              const std::string& out_dir) {
  // The agents' C_i B_i come from the plant's sampled model: resolved here, once.
  const PreparedStudy study = PrepareStudy(LoadScenario(scenario_path, overrides),
                                           RefuseUnstable::kNever, StudyForecast::kCompute);
  for (const std::string& note : SparseTableNotes(study.scenario)) {
    std::cerr << "dlc split: note: " << note << '\n';
  }
  // The coordinator, which knows nothing of the plant, gets the guard's lines in its file.
  const SplitFiles files =
      WriteSplit(scenario_path, overrides, study.scenario, out_dir, *study.forecast);
  std::cout << "wrote " << files.plant << "  (plant_server --config " << files.plant << ")\n";
  for (std::size_t i = 0; i < files.axes.size(); ++i) {
    std::cout << "wrote " << files.axes[i] << "  (axis_agent --config " << files.axes[i]
              << " --memory DIR)\n";
  }
  std::cout << "wrote " << files.coordinator << "  (coordinator --config " << files.coordinator
            << " --out DIR)\n"
            << "give every process the same --lcm-url (and --session N to pin the run)"
            << std::endl;
}

}  // namespace dlc
