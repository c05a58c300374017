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
/// The method (docs/cli.md, "Identifying C_iB_i", with its bound): the first repetition is run
/// with the learner's initial input u¹ and is the reference; the next plays the reference's
/// applied input with a probe δ added to u(0) alone. Both start from the same state, so for a
/// plant linear in u over one sample
///     y²_i(1) − y¹_i(1) = Σ_l C_iB_l(0) (u²_l(0) − u¹_l(0)),
/// and the estimate is ĉ_i = (y²_i(1) − y¹_i(1)) / (u²_i(0) − u¹_i(0)): exact but for the other
/// axes' probes through C_iB_l(0), l ≠ i (the cross-talk of the bound), and, on a nonlinear
/// plant, a term of order δ. Two repetitions in all; the learner then learns from the
/// reference repetition (its applied input and error), so that the probe leaves no trace in
/// what it learns. A probe the plant held (protocol.mode realtime: u(0) late) measures
/// nothing and is played again, one repetition more each time.
class InputInfluenceIdentification {
 public:
  /// Before the reference repetition.
  InputInfluenceIdentification() = default;

  /// What Observe() tells the learner to do next.
  struct Next {
    /// Identification goes on: the input of the next repetition (the reference's, with the
    /// probe added to u(0)). Empty once identified.
    Eigen::VectorXd probe_input;
    /// Identified: the input of the repetition to learn from first, the reference's as applied
    /// (its memory is let go). Empty while identifying.
    Eigen::VectorXd learn_input;
    /// Identified: that repetition's error e(k+1), k = 0..p-1. Empty while identifying.
    Eigen::VectorXd learn_error;
  };

  /// Takes a finished repetition: its applied input u~(k), k = 0..p-1, its error e(k+1), and
  /// y(1). `probe`: δ (finite, non-zero). The reference first, then the probe repetition(s).
  /// Throws std::runtime_error naming `key` (axes.N.input_influence) when the probe moved y(1)
  /// by no more than the resolution of the difference (the input does not reach the output in
  /// one sample), or the estimate is not a finite number. Precondition: !identified(), and
  /// `applied` and `error` of p > 0 samples, p the same every call.
  Next Observe(const Eigen::VectorXd& applied, const Eigen::VectorXd& error, double first_output,
               double probe, const std::string& key);

  /// True once the estimate is known.
  bool identified() const { return estimate_.has_value(); }
  /// ĉ_i. Precondition: identified().
  double estimate() const { return *estimate_; }
  /// The bound on |ĉ_i − C_iB_i| that the agent's own data give: the resolution of the
  /// difference, ε/2 (|y¹(1)| + |y²(1)|) / |Δu(0)| + 2ε |ĉ_i| (each sample known to half an
  /// ulp, three roundings), ε = 2⁻⁵². The cross-talk and a nonlinear plant's term are the
  /// model's to bound (docs/cli.md, "Identifying C_iB_i"). Precondition: identified().
  double uncertainty() const { return uncertainty_; }
  /// The repetitions it has taken so far: 1 after the reference, 2 once identified (more when a
  /// probe was held).
  int repetitions() const { return repetitions_; }

  /// The line an agent and dlc simulate print once identified, e.g. "axis 0: identified
  /// C_0B_0 = 0.099 ± 2.8e-17 in repetitions 1-2 (probe 1 on u(0)); gain 3.43434 (rule
  /// alternating)". `gain`: the derived law's L(0,0), `odd_gain` its L(1,1) when it differs.
  std::string Line(int axis, double probe, double gain, std::optional<double> odd_gain,
                   const std::string& rule) const;

  /// Its lines in a record (an agent's memory): identification_repetitions, identified (0 or
  /// 1, the estimate and the uncertainty), reference_output, reference_input and
  /// reference_error (empty once identified).
  void AppendTo(RecordWriter& file) const;
  /// Reads those lines; throws `file`'s refusal when they are not one. `steps`: p.
  static InputInfluenceIdentification ReadFrom(RecordReader& file, long steps);
  /// The first line AppendTo() writes, by which a record tells that one follows.
  static constexpr const char* kFirstItem = "identification_repetitions";

  /// Same state, every double bit for bit.
  friend bool operator==(const InputInfluenceIdentification& a,
                         const InputInfluenceIdentification& b);

 private:
  int repetitions_ = 0;
  std::optional<double> estimate_;
  double uncertainty_ = 0.0;
  // The reference repetition, kept until identified.
  double reference_output_ = 0.0;
  Eigen::VectorXd reference_input_;
  Eigen::VectorXd reference_error_;
};

}  // namespace dlc
