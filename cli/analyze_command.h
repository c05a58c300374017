#pragma once

#include <string>
#include <vector>

#include "dlc/study/scenario_analysis.h"

namespace dlc {

/// `dlc analyze SCENARIO [--set ...] --out DIR [--method M]`: prints the scenario's analysis
/// (AnalyzeScenarioFile(): the lifted analysis, the predicted transient; for sampled continuous
/// plants also the coupling and the sample-time sweep) and writes DIR/analysis.json atomically,
/// and for sampled continuous plants the plots of B(k) and of the eigenvalues of A(k). Throws
/// ScenarioError for a bad scenario.
void RunAnalyze(const std::string& scenario_path, const std::vector<std::string>& overrides,
                const std::string& out_dir, AnalyzeMethod method = AnalyzeMethod::kAuto);

}  // namespace dlc
