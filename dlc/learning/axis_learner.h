#pragma once

#include <functional>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "dlc/learning/axis_memory.h"
#include "dlc/learning/learning_law.h"
#include "dlc/analysis/zero_phase_filter.h"
#include "dlc/common/axis_report.h"
#include "dlc/scenario/scenario.h"

namespace dlc {

/// One axis's learning controller, driven sample by sample. It knows its own desired trajectory
/// and learning law, nothing of the plant or of other axes. Invariant: input().size() == p.
/// An identifying learner (axes.N.input_influence: identify) has no law until it has found its
/// C_iB_i from its own first repetitions (InputInfluenceIdentification), then learns as any.
class AxisLearner {
 public:
  /// `desired` is y*(k), k = 0..p; `initial_input` u^1(k), k = 0..p-1. With `q_filter`, each
  /// update is u ← Q(u + L e), Q the filter applied zero-phase over the p inputs; throws
  /// std::invalid_argument when p is not longer than its padlen (ZeroPhaseFilter::min_length).
  /// `input_limit` is the axis's actuator limit (limits.saturate_input; 0: none).
  AxisLearner(int axis, Eigen::VectorXd desired, LearningLaw law, Eigen::VectorXd initial_input,
              std::optional<ZeroPhaseFilter> q_filter = std::nullopt, double input_limit = 0.0);

  /// How an identifying learner makes its law once it knows C_iB_i.
  struct Identifying {
    /// The rule's law for an estimated C_iB_i, with p steps. Throws like MakeLearningLaw.
    std::function<LearningLaw(double input_influence)> law;
    double probe = AxisSpec::kDefaultProbe;  ///< δ, added to u(0) in the probe repetition
    /// axes.N.input_influence and axes.N.probe, which a failed identification names
    InputInfluenceIdentification::Keys keys;
    std::string rule;  ///< learning.rule, named in IdentificationLine()
  };
  /// An identifying learner: as above, its law made by `identifying.law` once identified.
  /// Throws std::invalid_argument unless `identifying.probe` is finite and non-zero.
  AxisLearner(int axis, Eigen::VectorXd desired, Identifying identifying,
              Eigen::VectorXd initial_input,
              std::optional<ZeroPhaseFilter> q_filter = std::nullopt, double input_limit = 0.0);

  /// Which axis it learns, 0-based.
  int axis() const { return memory_.axis; }
  /// p, the samples of one repetition.
  int steps() const { return steps_; }
  /// The repetition this learner is ready to run: completed repetitions + 1.
  int next_repetition() const { return memory_.completed_repetitions + 1; }

  /// u(k) for the next repetition. Precondition: 0 <= k < p.
  double Input(int k) const { return memory_.input(k); }
  /// Records y(k), k = 0..p, of the running repetition. Recording a step again overwrites it.
  void RecordOutput(int k, double y);
  /// True when every y(k), k = 0..p, of the running repetition is recorded.
  bool has_all_outputs() const;
  /// The input the plant really applied in the running repetition, u~(k), k = 0..p-1, when it is
  /// not Input(k) (protocol.mode realtime: a late input was replaced by the held previous one).
  /// FinishRepetition then learns from it, u ← u~ + L e: e was caused by u~, and the update
  /// contracts e only from the input that caused it (the lifted e^{j+1} = (I - P L) e^j assumes
  /// u^{j+1} - u^j = L e^j, with u^j the input applied). Reports u~. Throws
  /// std::invalid_argument unless it has p samples.
  void RecordAppliedInput(const Eigen::VectorXd& applied);
  /// Learns from the running repetition: reports its errors, sets u ← u + L e (u the applied
  /// input), or u ← Q(u + L e) with a Q-filter, and clears the recorded outputs.
  /// Precondition: has_all_outputs(). When no applied input was recorded (lock-step, which
  /// sends no history) and the axis has an input limit, the applied input is its own clipped
  /// to the limit (SaturateInput), what the plant applied. While identifying, the repetition
  /// goes to the identification first (InputInfluenceIdentification::Observe): before the first
  /// estimate the next input is its probe or the reference again (unfiltered); the repetition
  /// that gives the first estimate makes the law and learns from the reference repetition; the
  /// refining probe replaces the learning step of u(0), and the refined estimate makes the law
  /// again before it learns. Throws std::runtime_error when the identification finds no C_iB_i
  /// or cannot tell it from the noise.
  AxisRepetitionReport FinishRepetition();

  /// True when the repetition finished last estimated C_iB_i (the first estimate or the refined).
  bool identified_last() const { return identified_last_; }
  /// Once estimated: the line an agent and dlc simulate print (the estimate, its uncertainty,
  /// its repetitions and the gain its law derives, InputInfluenceIdentification::Line()).
  /// Empty for a learner that does not identify or has no estimate yet.
  std::string IdentificationLine() const;

  /// What it has learned so far: what Restore() takes back after a restart.
  const AxisMemory& memory() const { return memory_; }
  /// Resumes from a saved memory (an identified one makes its law again from the estimate).
  /// Throws std::invalid_argument if axis or p differ, or one identifies and the other not.
  void Restore(const AxisMemory& memory);
  /// y*(k), k = 0..p.
  const Eigen::VectorXd& desired() const { return desired_; }

 private:
  void Initialize(int axis, Eigen::VectorXd initial_input);
  // u ← u + L e, or u ← Q(u + L e) with a Q-filter.
  void Learn(const Eigen::VectorXd& error);

  Eigen::VectorXd desired_;
  int steps_;
  std::optional<LearningLaw> law_;          // empty while identifying
  std::optional<Identifying> identifying_;  // set when the learner identifies
  bool identified_last_ = false;
  std::optional<ZeroPhaseFilter> q_filter_;
  AxisMemory memory_;
  Eigen::VectorXd outputs_;                 // y(k) of the running repetition
  Eigen::Matrix<bool, Eigen::Dynamic, 1> recorded_;
  std::optional<Eigen::VectorXd> applied_;  // u~ of the running repetition, when recorded
  double input_limit_;                      // |u~| <= it when > 0 (the actuator saturates)
};

/// The learner a scenario gives axis `axis`: its trajectory sampled at T (position or velocity
/// per learning.output), its law, its Q-filter (axes.N.q_filter) and u^1 per
/// learning.initial_input (zero or y*(k+1)).
/// Precondition: the axis's gain or input_influence is resolved, or it identifies. Throws
/// ScenarioError.
AxisLearner MakeAxisLearner(const Scenario& scenario, int axis);

/// The learner an agent's configuration gives it (what MakeAxisLearner(scenario, axis) builds
/// from AxisConfigOf(scenario, axis)). Throws ScenarioError.
AxisLearner MakeAxisLearner(const AxisConfig& config);

/// The desired samples y*(k), k = 0..p, of an axis's learned output.
Eigen::VectorXd DesiredSamples(const Scenario& scenario, int axis);
/// The desired samples y*(k), k = 0..p, of an agent's configuration.
Eigen::VectorXd DesiredSamples(const AxisConfig& config);

}  // namespace dlc
