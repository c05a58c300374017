#include "cli/analyze_command.h"

#include <filesystem>
#include <iostream>

#include "dlc/plot/figure_file.h"
#include "dlc/storage/durable_file.h"

namespace dlc {

void RunAnalyze(const std::string& scenario_path, const std::vector<std::string>& overrides,
                const std::string& out_dir, AnalyzeMethod method) {
  const Scenario loaded = LoadScenario(scenario_path, overrides);
  RequirePlotRenderer(loaded.plot_format);  // before the analysis, not after it
  const ScenarioAnalysis analysis = AnalyzeScenarioFile(loaded, scenario_path, overrides, method);
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path dir(out_dir);
  std::cout << analysis.Summary();
  std::vector<std::string> stems;
  for (const std::string& stem : analysis.FigureStems()) stems.push_back((dir / stem).string());
  const std::vector<std::string> written =
      WriteFigures(analysis.Figures(), stems, analysis.plot_format,
                   [](const std::string& path, const std::string& content) {
                     WriteFileAtomically(path, content);
                   });
  const std::string json_path = (dir / "analysis.json").string();
  WriteFileAtomically(json_path, analysis.ToJson());
  std::cout << "wrote " << json_path << "\n";
  for (const std::string& plot : written) std::cout << "wrote " << plot << "\n";
  std::cout << std::flush;
}

}  // namespace dlc
