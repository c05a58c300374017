#pragma once

#include "dlc/analysis/q_filtered_lifted.h"
#include "dlc/plants/plant.h"
#include "dlc/scenario/scenario.h"

namespace dlc {

/// Every axis's axes.N.q_filter as the lifted Q (LiftedQFilter); an axis without one passes
/// through.
LiftedQFilter LiftedQFilterOf(const Scenario& scenario);

/// Q(I − L P) of the scenario's sampled model, laws and Q-filters (QFilteredInputOperator).
/// Precondition: input influences resolved.
QFilteredInputOperator QFilteredOperatorOf(const Scenario& scenario, const Plant& plant);

/// Whether any axis has a Q-filter.
bool HasQFilter(const Scenario& scenario);

/// learning.require: throws ScenarioError, one line naming the key, the figure and the fix,
/// unless the lifted analysis shows what it asks. Without Q-filters: asymptotic ρ(I − P L) < 1
/// (O(p), exact, from E's diagonal blocks), monotonic σ_max(I − P L) < 1 (Lanczos, settled to
/// 1e-10, ‖e‖₂ falls monotonically). With them, of Q(I − L P) (AnalyzeQFiltered): ‖u − u_∞‖₂
/// falls monotonically. An unsettled or bounded figure that cannot show it is refused too,
/// saying so. Nothing for LearningRequirement::kNone. Precondition: input influences resolved.
void CheckLearningRequirement(const Scenario& scenario, const Plant& plant);

}  // namespace dlc
