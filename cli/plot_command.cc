#include "cli/plot_command.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "dlc/records/run_comparison.h"
#include "dlc/records/run_record.h"
#include "dlc/records/run_record_reader.h"
#include "dlc/common/scenario_error.h"
#include "dlc/scenario/scenario_readers.h"
#include "dlc/plot/figure_file.h"

namespace dlc {

std::vector<int> ParsePlotRepetitions(const std::vector<std::string>& spec) {
  std::vector<int> chosen;
  for (const std::string& item : spec) {
    if (item == "last") {
      chosen.push_back(kLastRepetition);
      continue;
    }
    char* end = nullptr;
    const long rep = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || rep < 1 || rep > 1000000000) {
      throw ScenarioError("--repetitions: '" + item +
                          "' is not a repetition; give numbers from 1 or last, e.g. 1,2,last");
    }
    chosen.push_back(static_cast<int>(rep));
  }
  return chosen;
}

std::vector<int> ResolvePlotRepetitions(std::vector<int> chosen, int total) {
  if (chosen.empty()) return DefaultPlotRepetitions(total);
  for (int& rep : chosen) {
    if (rep == kLastRepetition) rep = total;
  }
  return PlotRepetitionsWithin(std::move(chosen), total);
}

namespace {

// What a run folder is called: its own name, also when given as "out/run/" or ".".
std::string FolderName(const std::string& dir) {
  return std::filesystem::weakly_canonical(dir).filename().string();
}

void PrintWritten(const std::vector<std::string>& plots) {
  for (const std::string& plot : plots) std::cout << "wrote " << plot << "\n";
  std::cout << std::flush;
}

// Several runs: their errors per repetition side by side.
void ComparePlots(const PlotOptions& options) {
  if (options.out_dir.empty()) {
    throw ScenarioError("comparing " + std::to_string(options.run_dirs.size()) +
                        " runs needs --out DIR for the plots (no run's folder is theirs)");
  }
  if (!options.repetitions.empty()) {
    throw ScenarioError("--repetitions chooses a run's error histories, which a comparison of "
                        "runs does not draw; leave it out or plot one run");
  }
  RequirePlotRenderer(options.format);
  std::vector<ComparedRun> runs;
  for (const std::string& dir : options.run_dirs) {
    runs.push_back({FolderName(dir), ReadRunErrors(dir)});
  }
  try {
    PrintWritten(WriteComparisonPlots(runs, options.out_dir,
                                      options.title.empty() ? "comparison" : options.title,
                                      options.format));
  } catch (const std::invalid_argument& cannot) {  // runs that cannot be compared
    throw std::runtime_error(cannot.what());
  }
}

}  // namespace

void RunPlot(const PlotOptions& options) {
  if (options.run_dirs.size() > 1) return ComparePlots(options);
  const std::string& run_dir = options.run_dirs.front();
  const std::vector<int> asked = ParsePlotRepetitions(options.repetitions);  // first: no file read
  RequirePlotRenderer(options.format);
  const std::vector<int> chosen = ResolvePlotRepetitions(asked, CountRepetitions(run_dir));
  const RunRecord record = ReadRunRecord(run_dir, chosen);
  const std::string title = options.title.empty() ? FolderName(run_dir) : options.title;
  const std::string out = options.out_dir.empty() ? run_dir : options.out_dir;
  PrintWritten(WritePlots(record, chosen, out, title, options.format));
}

}  // namespace dlc
