#pragma once

#include <string>

#include "dlc/study/chain_scenario.h"

namespace dlc {

/// `dlc scenario chain --axes N [--coupling C] [--order first|second|mixed] [--repetitions R]
/// [--eigenvalue L] [--out FILE]`: writes the generated chain scenario (dlc/study/chain_scenario.h) to
/// FILE, reads it back with the scenario loader and says what it holds; without --out, prints it
/// on stdout. Throws ScenarioError when an option is out of range (one line naming it and the
/// fix).
void RunScenarioChain(const ChainScenarioOptions& options, const std::string& out_path);

}  // namespace dlc
