#include "cli/simulate_command.h"

#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "dlc/study/study.h"
#include "dlc/records/run_folder.h"
#include "dlc/records/run_journal.h"
#include "dlc/storage/folder_lock.h"
#include "dlc/analysis/learning_forecast.h"
#include "dlc/scenario/process_config.h"
#include "dlc/common/run_limits.h"
#include "dlc/scenario/scenario_readers.h"
#include "dlc/scenario/trajectory_note.h"
#include "dlc/scenario/yaml_view.h"
#include "dlc/plot/figure_file.h"

namespace dlc {

namespace {

namespace fs = std::filesystem;

// A reused --out is cleared of the earlier run's files in full, saying so, so that no stale
// plot (of more axes, of other repetitions) stays beside this run's. A coordinator's folder (its
// journal or completed record) holds results no rerun here reproduces: deleted only on --force.
void ClearEarlierRun(const std::string& out_dir, bool force) {
  if (!HoldsRunResults(out_dir)) return;
  for (const char* record : {kRunJournalFileName, kRunCompletedFileName}) {
    if (!force && fs::exists(fs::path(out_dir) / record)) {
      throw std::runtime_error("--out " + out_dir + " holds a distributed run's results (" +
                               record + "): give another --out, or add --force to delete them "
                               "(nothing was deleted)");
    }
  }
  const std::vector<std::string> deleted = DeleteRunResults(out_dir);
  std::cout << "dlc simulate: " << (force ? "--force: " : "") << "cleared " << out_dir
            << " of an earlier run (deleted " << Join(deleted) << ")" << std::endl;
}

}  // namespace

void RunSimulate(const std::string& scenario_path, const std::vector<std::string>& overrides,
                 const std::string& out_dir, bool plots, bool force) {
  const Scenario scenario = LoadScenario(scenario_path, overrides);
  for (const std::string& note : SparseTableNotes(scenario)) {
    std::cerr << "dlc simulate: note: " << note << '\n';
  }
  if (plots) RequirePlotRenderer(scenario.plot_format);  // now, not after the whole study
  // The guard: what the lifted analysis predicts (learning.refuse_unstable refuses here, before
  // the folder is touched), printed before the first repetition.
  PreparedStudy study =
      PrepareStudy(scenario, RefuseUnstable::kAsScenarioSays, StudyForecast::kCompute);
  const LearningForecast forecast = *study.forecast;
  // One writer per folder, and a folder that cannot be written found before the study runs.
  const FolderLock out_lock(out_dir, "--out");
  ClearEarlierRun(out_dir, force);
  // The axes' names and units, for `dlc plot` to label the plots as this run does.
  WriteAxesCsv(scenario.axis_labels(), scenario.num_axes(),
               (std::filesystem::path(out_dir) / kAxesCsvName).string());
  if (scenario.protocol.mode != ProtocolMode::kLockstep) {
    // One process has no network and no clock: every mode gives the lock-step result here.
    std::cerr << "dlc simulate: protocol.mode " << ToString(scenario.protocol.mode)
              << " is for dlc launch and the separate processes; in one process nothing is "
                 "late, so this is the run without a single miss\n";
  }

  std::cout << ForecastLine(forecast) << std::endl;
  if (forecast.diverges()) std::cerr << "dlc simulate: " << ForecastWarning(forecast) << std::endl;

  const RunRecord record =
      RunPreparedStudy(
          std::move(study),
          [&](const std::vector<AxisRepetitionReport>& reports) {
            std::cout << ProgressLine(reports, scenario.repetitions, scenario.axis_labels())
                      << std::endl;
          },
          [](const std::string& note) { std::cout << "dlc simulate: " << note << std::endl; });
  if (!record.repetitions.empty()) {
    const std::string early =
        StoppedAtTolerance(record.repetitions.back(), scenario.repetitions, scenario.tolerance);
    if (!early.empty()) std::cout << "dlc simulate: " << early << std::endl;
  }

  const std::filesystem::path dir(out_dir);
  const std::string errors = (dir / "errors.csv").string();
  const std::string history = (dir / "history.csv").string();
  WriteErrorsCsv(record, errors);
  WriteHistoryCsv(record, history);
  std::cout << "wrote " << errors << "\nwrote " << history << std::endl;
  if (!record.stopped_by.empty()) {
    throw std::runtime_error(
        "stopped at " + record.stopped_by +
        (forecast.diverges() ? " (the forecast named " + forecast.divergence.key + ")" : "") +
        " (the " + std::to_string(record.repetitions.size()) +
        " repetitions done are in errors.csv and history.csv)");
  }
  if (!plots) return;
  const std::vector<int> plotted = PlotRepetitionsOfRun(
      scenario.plot_repetitions, scenario.repetitions, static_cast<int>(record.repetitions.size()));
  for (const std::string& plot : WritePlots(record, plotted, out_dir,
                                            StudyTitle(scenario.name, overrides),
                                            scenario.plot_format)) {
    std::cout << "wrote " << plot << "\n";
  }
  std::cout << std::flush;
}

}  // namespace dlc
