#pragma once

#include <string>
#include <vector>

namespace dlc {

/// `dlc simulate SCENARIO [--set key=value]... --out DIR [--no-plots]`: runs the study in one
/// process, printing one progress line per repetition, and writes DIR/errors.csv,
/// DIR/history.csv and, unless `plots` is false, the error plots (WritePlots(), drawn in-process:
/// SVG, or PNG by rsvg-convert with plots.format: png). A DIR that holds an earlier run's files
/// is first cleared of them (said in one line); one holding a coordinator's journal or completed
/// record is refused unless `force`. Throws ScenarioError for a bad scenario,
/// std::runtime_error otherwise.
void RunSimulate(const std::string& scenario_path, const std::vector<std::string>& overrides,
                 const std::string& out_dir, bool plots = true, bool force = false);

}  // namespace dlc
