#include "dlc/scenario/trajectory_note.h"

#include "dlc/scenario/scenario.h"

namespace dlc {

std::string SparseTableNote(const Trajectory& trajectory, const std::string& key,
                            double sample_time, int steps) {
  const int between = trajectory.InterpolatedSamples(sample_time, steps);
  if (between == 0) return "";
  return key + ": " + std::to_string(between) + " of the " + std::to_string(steps + 1) +
         " samples y*(kT) fall between the table's " + std::to_string(trajectory.table_rows()) +
         " rows and are interpolated linearly (velocity and acceleration likewise); give a row "
         "at every t = kT to set each sample";
}

std::vector<std::string> SparseTableNotes(const Scenario& scenario) {
  std::vector<std::string> notes;
  for (std::size_t i = 0; i < scenario.axes.size(); ++i) {
    const std::string note =
        SparseTableNote(scenario.axes[i].trajectory, "axes." + std::to_string(i) +
                                                         ".trajectory_csv",
                        scenario.sample_time, scenario.steps());
    if (!note.empty()) notes.push_back(note);
  }
  return notes;
}

}  // namespace dlc
