#include "cli/plot_command.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>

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

void RunPlot(const PlotOptions& options) {
  const std::vector<int> asked = ParsePlotRepetitions(options.repetitions);  // first: no file read
  RequirePlotRenderer(options.format);
  const std::vector<int> chosen = ResolvePlotRepetitions(asked, CountRepetitions(options.run_dir));
  const RunRecord record = ReadRunRecord(options.run_dir, chosen);
  const std::string title =
      options.title.empty()
          ? std::filesystem::weakly_canonical(options.run_dir).filename().string()
          : options.title;
  const std::string out = options.out_dir.empty() ? options.run_dir : options.out_dir;
  for (const std::string& plot : WritePlots(record, chosen, out, title, options.format)) {
    std::cout << "wrote " << plot << "\n";
  }
  std::cout << std::flush;
}

}  // namespace dlc
