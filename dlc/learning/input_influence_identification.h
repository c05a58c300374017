#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

namespace dlc {

class RecordReader;
class RecordWriter;

/// An axis's C_iB_i found from its own input and output only (axes.N.input_influence:
/// identify), as its learner's memory holds it (AxisMemory::identification).
///
/// The method (docs/cli.md, "Identifying C_iB_i", with its bound). y(1) depends on u(0) alone
/// (every repetition starts from the same state), so a repetition whose u(0) differs from
/// another's by Δu(0) measures ĉ_i = (y_i(1) − y'_i(1)) / Δu_i(0) whatever else differs:
///  1. the first repetition (the learner's initial input u¹) is the reference;
///  2. the next plays it with the probe δ added to u(0) alone;
///  3. when y(0) of the two differs (the measurement is noisy: it depends on no input), the next
///     plays the reference again: the measurement noise σ̂ is estimated from the two references'
///     samples, and the reference y(1) is their mean;
///  4. the first estimate makes the rule's law, which learns from the reference (the probe and
///     the repetition leave no trace in what it learns), unless the estimate is not known well
///     enough for the rule (its uncertainty above half of it: the run stops naming the probe);
///  5. after kUpdatesBeforeRefining updates, when learning has brought the repetition near the
///     desired path (whose linearization is the C_iB_i to find), the two repetitions after the
///     next play its u(0) + δ₂, then u(0) − δ₂, in place of u(0)'s learning step (every other
///     sample learns): their central difference measures ĉ_i again there, free of a nonlinear
///     plant's second-order terms; the law is made again from it and learns from the second as
///     applied. δ₂ is kRefiningScale times δ, or under noise as large as needed for the noise to
///     leave at most kRefinedNoise of the estimate.
/// Every axis doing the same in the same repetitions, its C_iB_i is off by the others' probes
/// through C_iB_l(0) (the cross-talk of the bound) and, on a nonlinear plant, a term of order
/// δ. A probe the plant held (protocol.mode realtime: u(0) late) measures nothing and is played
/// again, one repetition more each time (as is a held repeated reference).
class InputInfluenceIdentification {
 public:
  /// Learning updates made with the first estimate before its refinement is measured.
  static constexpr int kUpdatesBeforeRefining = 3;
  /// The refining probe over the given one: small, since learning must then remove the
  /// transient it starts in a run already near its desired path, and far above the resolution
  /// of the difference and an ODE solver's tolerance.
  static constexpr double kRefiningScale = 1.0 / 1024.0;
  /// Under noise the refining probe is made large enough that 3σ̂ of it is at most this part of
  /// the first estimate (never smaller than kRefiningScale times the given probe).
  static constexpr double kRefinedNoise = 0.02;

  /// Before the reference repetition.
  InputInfluenceIdentification() = default;

  /// What Observe() tells the learner to do next.
  struct Next {
    /// Before the first estimate: the input of the next repetition as is (a probe or the
    /// reference again). Empty otherwise: the learner learns.
    Eigen::VectorXd replay_input;
    /// The first estimate made: the input of the repetition to learn from instead of the one
    /// just finished, the reference's as applied. Empty otherwise.
    Eigen::VectorXd learn_input;
    /// With learn_input: that repetition's error e(k+1), k = 0..p-1. Empty otherwise.
    Eigen::VectorXd learn_error;
    /// The refining probe: u(0) of the next input, replacing its learning step.
    std::optional<double> first_input;
    /// The estimate changed (first made, or refined): the law is to be made again from it.
    bool estimate_changed = false;
  };

  /// Where the run's refusal points (the text that names each key, with its source).
  struct Keys {
    std::string input_influence;  ///< axes.N.input_influence, when the input does not reach y(1)
    std::string probe;            ///< axes.N.probe, when the noise hides the probe's response
  };

  /// Takes a finished repetition: its applied input u~(k), k = 0..p-1, its error e(k+1), and its
  /// outputs y(k), k = 0..p. `probe`: δ (finite, non-zero). Every repetition until done().
  /// Throws std::runtime_error naming keys.input_influence when, without noise, the probe moved
  /// y(1) by no more than the resolution of the difference (the input does not reach the output
  /// in one sample) or the estimate is not finite; naming keys.probe when, with noise, the
  /// estimate's uncertainty is above half of it (with what to set). Precondition: !done(),
  /// `applied` and `error` of p > 0 samples and `outputs` of p + 1, p the same every call.
  Next Observe(const Eigen::VectorXd& applied, const Eigen::VectorXd& error,
               const Eigen::VectorXd& outputs, double probe, const Keys& keys);

  /// True once there is an estimate (a law), the first or the refined one.
  bool identified() const { return estimate_.has_value(); }
  /// True once the estimate is refined: Observe() is done.
  bool done() const { return phase_ == Phase::kDone; }
  /// ĉ_i. Precondition: identified().
  double estimate() const { return *estimate_; }
  /// The bound on |ĉ_i − C_iB_i| that the agent's own data give: the resolution of the
  /// difference, ε/2 (|y(1)| + |y'(1)|) / |Δu(0)| + 2ε |ĉ_i|, ε = 2⁻⁵², plus three standard
  /// deviations of the noise in it, 3 σ̂ √(1 + 1/n) / |Δu(0)| (n: the references averaged). The
  /// cross-talk and a nonlinear plant's term are the model's to bound (docs/cli.md,
  /// "Identifying C_iB_i"). Precondition: identified().
  double uncertainty() const { return uncertainty_; }
  /// σ̂, the measurement noise of y the repeated reference shows (0: y(0) repeated exactly).
  double noise() const { return noise_; }
  /// The repetitions it has observed so far (until done(); 2 for the first estimate without noise,
  /// 3 with, then kUpdatesBeforeRefining + 3 more for the refined one; more when a probe was held).
  int repetitions() const { return repetitions_; }
  /// The repetitions it spent: those the learner learned nothing from (the probe, the repeated
  /// reference, a held probe's).
  int spent() const { return spent_; }

  /// The line an agent and dlc simulate print when the estimate changes, e.g. "axis 0: estimated
  /// C_0B_0 = 0.099 ± 2.8e-17 in 2 repetitions, 1 spent (probe 1 on u(0)), to be refined after
  /// 3 learning updates; gain 3.43434 (rule alternating)", then "axis 0: identified C_0B_0 = ...
  /// in 7 repetitions, 1 spent (probe 1 on u(0)), refined in repetitions 6-7 by probes ±0.000977;
  /// gain ...".
  /// `gain`: the derived law's L(0,0), `odd_gain` its L(1,1) when it differs.
  /// Precondition: identified().
  std::string Line(int axis, double probe, double gain, std::optional<double> odd_gain,
                   const std::string& rule) const;

  /// Its lines in a record (an agent's memory): identification_repetitions, identification_spent,
  /// identification_phase, estimate (0 or 1, the estimate and the uncertainty), noise,
  /// learning_updates, the reference's and the probe's y(1) and u(0) (reference_output,
  /// reference_first_input, probe_output, probe_step, refining_probe), reference_outputs,
  /// reference_input and reference_error (empty after the first estimate).
  void AppendTo(RecordWriter& file) const;
  /// Reads those lines; throws `file`'s refusal when they are not one. `steps`: p.
  static InputInfluenceIdentification ReadFrom(RecordReader& file, long steps);
  /// The first line AppendTo() writes, by which a record tells that one follows.
  static constexpr const char* kFirstItem = "identification_repetitions";

  /// Same state, every double bit for bit.
  friend bool operator==(const InputInfluenceIdentification& a,
                         const InputInfluenceIdentification& b);

 private:
  enum class Phase {
    kReference = 0,     // the next repetition is the reference
    kProbe = 1,         // ... the probe
    kRepeat = 2,        // ... the reference again (noise seen)
    kLearning = 3,      // first estimate made; learning_updates_ counted
    kRefiningUp = 4,    // the next repetition is the refining probe + δ₂
    kRefiningDown = 5,  // ... − δ₂
    kDone = 6,
  };
  static constexpr int kLastPhase = 6;

  // The first estimate from the probe repetition and the reference(s); the learner's next step.
  Next FirstEstimate(const Keys& keys);
  // Sets estimate_ and uncertainty_ from a y(1) step over an input step, or throws.
  void Estimate(double output_step, double input_step, double output, double reference,
                int references, const Keys& keys);

  int repetitions_ = 0;
  int spent_ = 0;
  Phase phase_ = Phase::kReference;
  std::optional<double> estimate_;
  double uncertainty_ = 0.0;
  double noise_ = 0.0;
  int learning_updates_ = 0;
  // y(1) and u(0) of the reference (the first, then the refining one), the probe's y(1) and
  // its step (until the repeated reference comes), the refining probe δ₂.
  double reference_output_ = 0.0;
  double reference_first_input_ = 0.0;
  double probe_output_ = 0.0;
  double probe_step_ = 0.0;
  double refining_probe_ = 0.0;
  // The first reference repetition, kept until the first estimate.
  Eigen::VectorXd reference_outputs_;
  Eigen::VectorXd reference_input_;
  Eigen::VectorXd reference_error_;
};

}  // namespace dlc
