#pragma once

#include <string>
#include <vector>

#include "dlc/scenario/scenario.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {

/// What core knows of one learning rule: its name in learning.rule, the axes.N keys it reads,
/// and the checks a scenario must pass for it. The only place that decides these; the law it
/// builds (its L_i) lives with the agents (dlc/learning/learning_law.h), whose table holds one
/// for every rule listed by LearningRules().
struct LearningRuleDescriptor {
  LearningRule rule;  ///< the rule it describes
  std::string name;  ///< the value of learning.rule
  /// The axes.N keys from which the rule builds an axis's L_i (with learning.eigenvalue).
  std::vector<std::string> axis_keys;
  /// Checks the rule's needs of axis `axis` (which learns by it) against the scenario (e.g.
  /// matrix sizes against p), or nullptr when it has none beyond the schema. Failures go
  /// through `reporter`.
  void (*check)(const Scenario& scenario, int axis, const Reporter& reporter);
};

/// Every learning rule, in the order error messages list them.
const std::vector<LearningRuleDescriptor>& LearningRules();

/// The names of LearningRules().
std::vector<std::string> LearningRuleNames();

/// The descriptor of `rule`. Throws std::logic_error when it has none (a LearningRule added
/// without registering it in learning_rules.cc).
const LearningRuleDescriptor& LearningRuleOf(LearningRule rule);

/// The largest p rule norm_optimal builds: L_i and the normal matrix are p×p doubles each
/// (2 × 32 MB at this p) and their Cholesky O(p³) (seconds here, minutes at 10^4).
inline constexpr int kNormOptimalStepsMax = 2000;

/// Why rule norm_optimal refuses p = `steps` (> kNormOptimalStepsMax): one line naming the
/// memory it would need and the fix.
std::string NormOptimalSizeProblem(int steps);

/// Refuses, through `reporter`, a key of `axis` that only other rules read (axes.N.lead for an
/// axis that learns by pd, ...) among the keys of the rules pd, lead and norm_optimal: one
/// line naming the key, the axis's rule and the fix. `prefix` is the axis's key ("axes.0").
void CheckKeysOfAxisRule(const AxisSpec& axis, LearningRule rule, const std::string& prefix,
                         const Reporter& reporter);

/// Checks every axis of `scenario` against its rule (AxisRule()): its descriptor's check and
/// CheckKeysOfAxisRule().
void CheckAxisRules(const Scenario& scenario, const Reporter& reporter);

/// True when `rule` computes its gain from the axis's C_iB_i (axes.N.input_influence, resolved
/// from the plant when absent) unless the axis gives its gain directly.
bool NeedsInputInfluence(LearningRule rule);

}  // namespace dlc
