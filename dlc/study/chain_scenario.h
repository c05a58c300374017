#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace dlc {

/// Which subsystems a generated chain is made of.
enum class ChainOrder {
  kFirst,   ///< every subsystem first order
  kSecond,  ///< every subsystem second order (a double pole)
  kMixed,   ///< odd-numbered axes second order, even ones first order (like three_axis_chain)
};
/// "first", "second" or "mixed"; throws std::invalid_argument naming the choices otherwise.
ChainOrder ParseChainOrder(const std::string& name);
/// "first", "second" or "mixed": what ParseChainOrder reads.
std::string ToString(ChainOrder order);

/// What `dlc scenario chain` generates: N single-input single-output LTI subsystems in a chain,
/// axis i+1's output driving axis i's first state. Every subsystem has unit steady-state gain
/// from its input (and from the coupling) to its output, so `coupling` is the steady-state gain
/// of each link: at rest, y_i gains coupling · y_{i+1}.
struct ChainScenarioOptions {
  int axes = 4;                        ///< N >= 1
  double coupling = 0.5;               ///< steady-state gain of each link, |coupling| < 1
  ChainOrder order = ChainOrder::kMixed;  ///< the subsystems' orders
  int repetitions = 60;                ///< >= 1
  double eigenvalue = 0.66;            ///< λ of the alternating rule, |λ| < 1
};

/// The scenario (type coupled_lti, rule alternating, initial input the desired trajectory) as a
/// YAML tree in the keys of dlc/scenario/scenario_schema.h, ready for LoadScenario. The block-diagonal
/// A has its poles inside the unit circle and the coupling is strictly upstream (block upper
/// triangular), so the plant is stable for any coupling; each C_iB_i is non-zero and the learning
/// law is lower triangular, so the lifted E has spectral radius |λ| < 1: learning converges
/// (paper Result 1) however many axes there are. It carries limits (max_error 1000, max_input
/// 1e6) where a run whose learning runs away (an edited gain) stops. Throws
/// std::invalid_argument naming the option and the fix for options outside their ranges.
YAML::Node ChainScenario(const ChainScenarioOptions& options);

/// ChainScenario() as the text of a scenario file, headed by a comment with the command line
/// that generates it.
std::string ChainScenarioText(const ChainScenarioOptions& options);

}  // namespace dlc
