#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/common/axis_label.h"
#include "dlc/common/output_kind.h"
#include "dlc/common/plot_format.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/common/run_limits.h"
#include "dlc/common/scenario_error.h"
#include "dlc/scenario/plant_imperfections.h"
#include "dlc/scenario/q_filter_spec.h"
#include "dlc/scenario/trajectory.h"

namespace dlc {

/// An axis's learning law (learning.rule for every axis, axes.N.rule for one; docs/cli.md
/// "Learning laws"): integral, alternating, alternating_eigenvalue, matrix (an explicit L_i per
/// axis; docs/paper-spec.md §2), pd, lead (phase lead) or norm_optimal.
enum class LearningRule {
  kIntegral,
  kAlternating,
  kAlternatingEigenvalue,
  kMatrix,
  kPd,
  kLead,
  kNormOptimal,
};
LearningRule ParseLearningRule(const std::string& name);  ///< throws std::invalid_argument
/// The rule's scenario spelling (`integral`, `alternating`, ...), as ParseLearningRule reads it.
std::string ToString(LearningRule rule);

/// The input of repetition 1 (learning.initial_input): zero, or the desired output one sample
/// ahead, u¹(k) = y*(k+1).
enum class InitialInput { kZero, kDesired };

/// One subsystem x_i(k+1) = A_i x_i(k) + B_i u_i(k), y_i = C_i x_i of a coupled LTI plant.
/// Single input, single output: B_i is n_i×1, C_i is 1×n_i.
struct LtiSubsystem {
  /// @{
  /// The state matrix A_i (n_i×n_i), input matrix B_i (n_i×1) and output matrix C_i (1×n_i).
  Eigen::MatrixXd A, B, C;
  /// @}
};

/// Example 1 generalized: A = blockdiag(A_i) + coupling * coupling_matrix (state-dimension
/// square), B = blockdiag(B_i), C = blockdiag(C_i), x(0) = 0.
struct CoupledLtiSpec {
  std::vector<LtiSubsystem> subsystems;  ///< one per axis, in axis order
  double coupling = 0.0;  ///< the coupling `a` (plant.coupling; Example 1)
  /// N×N over the total state dimension N (plant.coupling_matrix); zeros when coupling is 0.
  Eigen::MatrixXd coupling_matrix;
};

/// Example 2, paper-spec §4.
struct PolarRobotSpec {
  /// plant.model: the nonlinear robot, or its time-varying linearization about the desired
  /// trajectory (eq. 33).
  enum class Model { kNonlinear, kLinearized };
  Model model = Model::kNonlinear;  ///< which of the two is simulated
  double mass_base = 39.28;    ///< mB [kg]
  double mass_load = 10.0;     ///< mL [kg]
  double load_offset = 0.6;    ///< ℓ [m]
  double inertia = 1.93;       ///< I3 [kg m²]
  /// @{
  /// Joint servo gains (eq. 32): F = -kp_r (r - r*) - kd_r (ṙ - ṙ*) + u0 [N], M likewise with
  /// θ, kp_theta, kd_theta and u1 [N m]; r in m, θ in rad.
  double kp_r = 985.6, kd_r = 443.5, kp_theta = 450.9, kd_theta = 182.2;
  /// @}
  double integration_tolerance = 1e-11;  ///< relative and absolute, adaptive integrator
};

/// A plant given by a model file stepped with MuJoCo (plant.type: mujoco): one hinge or slide
/// joint per axis, each with a PD servo tracking its axis's trajectory, the learning input added
/// to the servo's generalized force (as in Example 2). dlc/plants/mujoco/mujoco_plant.h steps it.
struct MujocoSpec {
  std::string model;       ///< plant.model as written (MJCF or URDF, relative to the scenario)
  std::string model_path;  ///< the file it names: relative to the scenario file's folder
  std::vector<std::string> joints;  ///< plant.joints: the joint of each axis, in axis order
  /// @{
  /// plant.kp, plant.kd: each joint's servo gains, force = -kp (q - q*) - kd (q̇ - q̇*) + u, in
  /// the joint's units (N/m and N s/m for a slide, N m/rad and N m s/rad for a hinge).
  std::vector<double> kp, kd;
  /// @}
  /// plant.units: each joint's position unit (m for a slide, rad for a hinge), its velocity's
  /// being that per second; empty when not given (the axes then have no unit unless
  /// axes.N.unit gives one).
  std::vector<std::string> units;
  /// The initial state of every repetition: the model keyframe of this name (plant.keyframe),
  /// or the whole qpos and qvel (plant.qpos, plant.qvel, the model's nq and nv values); when
  /// none is given, the model's qpos0 at rest with each axis's joint at its trajectory's
  /// position and velocity at t = 0 (as polar_robot starts).
  std::string keyframe;
  /// @{
  /// plant.qpos and plant.qvel (nq and nv values); empty when not given.
  std::vector<double> qpos, qvel;
  /// @}
};

/// The plant of a scenario (plant.*): its type and that type's parameters.
struct PlantSpec {
  /// plant.type: `coupled_lti`, `polar_robot` or `mujoco`.
  enum class Type { kCoupledLti, kPolarRobot, kMujoco };
  Type type = Type::kCoupledLti;  ///< which of `lti`, `robot` and `mujoco` holds the parameters
  CoupledLtiSpec lti;    ///< when type == kCoupledLti
  PolarRobotSpec robot;  ///< when type == kPolarRobot
  MujocoSpec mujoco;     ///< when type == kMujoco
  /// plant.noise, plant.load and limits.saturate_input, of every type alike: what Plant adds to
  /// the type's dynamics (none by default).
  PlantImperfections imperfections;
};

/// What one axis knows: its desired trajectory and its own learning parameters.
struct AxisSpec {
  Trajectory trajectory;  ///< y*(t), the axis's desired output
  /// `axes.N.name` and `axes.N.unit`, each defaulting to the plant type's label of the axis
  /// for the learned output (e.g. r in m, or dr/dt in m/s for learning.output=velocity).
  AxisLabel label;
  /// C_i B_i, the axis's own input-output influence at the first step. When absent, it is
  /// resolved from the plant's sampled model before the learners are built (see study.h).
  std::optional<double> input_influence;
  /// `axes.N.input_influence: identify`: the axis's learner finds C_i B_i itself, from its own
  /// input and output (InputInfluenceIdentification, dlc/learning), and is given no model-derived
  /// number (AxisConfigOf leaves input_influence out). The analysis still resolves
  /// input_influence from the plant: the value the identification is to find.
  bool identify_input_influence = false;
  /// `axes.N.probe`: δ, what the identification adds to u(0) in its probe repetition (with
  /// identify only; absent: kDefaultProbe).
  std::optional<double> probe;
  /// The probe when axes.N.probe is absent, in the axis's input unit.
  static constexpr double kDefaultProbe = 1.0;
  /// The value of axes.N.input_influence that asks for identification.
  static constexpr const char* kIdentify = "identify";
  std::optional<double> gain;  ///< φ directly; overrides eigenvalue and input_influence.
  /// For rule `matrix`: the p×p lower-triangular L_i, or (learning_column) its first column
  /// for a Toeplitz L_i. Exactly one is set for that rule.
  std::optional<Eigen::MatrixXd> learning_matrix;
  std::optional<Eigen::VectorXd> learning_column;  ///< p values: L_i's first column (Toeplitz)
  /// axes.N.rule: this axis's law instead of learning.rule's (AxisRule()).
  std::optional<LearningRule> rule;
  /// For rule `pd`: γd of δu(k) = γp e(k+1) + γd (e(k+1) − e(k)) (γp is the gain); 0 if absent.
  std::optional<double> derivative_gain;
  /// For rule `lead`: m of δu(k) = γ e(k+1+m), in samples, 0 <= m < p; 0 if absent.
  std::optional<int> lead;
  /// @{
  /// For rule `norm_optimal`: q and r of min q‖e^{j+1}‖² + r‖u^{j+1} − u^j‖², each > 0;
  /// kDefaultWeightQ and kDefaultWeightR if absent.
  std::optional<double> weight_q, weight_r;
  /// @}
  /// For rule `norm_optimal`: the axis's own lifted plant P_i (its decoupled p×p block of P),
  /// either whole (lifted_plant, any plant) or as its first column (impulse_response: the
  /// Markov parameters C_i A^k B_i of a time-invariant axis, P_i Toeplitz). Resolved from the
  /// plant's sampled model when absent (study.h), as input_influence is.
  std::optional<Eigen::MatrixXd> lifted_plant;
  std::optional<Eigen::VectorXd> impulse_response;  ///< p values: P_i's first column
  /// `axes.N.q_filter`: u^{j+1} = Q(u^j + L e^j) with Q this filter applied zero-phase; none:
  /// u^{j+1} = u^j + L e^j.
  std::optional<QFilterSpec> q_filter;
};

/// @{
/// The norm-optimal weights q and r when an axis gives none.
inline constexpr double kDefaultWeightQ = 1.0;
inline constexpr double kDefaultWeightR = 1.0;
/// @}

/// learning.require: what the lifted analysis must show before a run starts (dlc simulate, dlc
/// launch): nothing, convergence (ρ < 1) or a monotonic decay in the 2-norm (σ_max < 1).
enum class LearningRequirement { kNone, kAsymptotic, kMonotonic };

/// What every axis learns by (learning.*).
struct LearningSpec {
  LearningRule rule = LearningRule::kAlternating;  ///< the learning law
  double eigenvalue = 0.66;  ///< λ; φ = (1 - λ) / (C_i B_i)
  InitialInput initial_input = InitialInput::kZero;  ///< the input of repetition 1
  OutputKind output = OutputKind::kPosition;  ///< the measured output learned from
  /// Refuse to run when the lifted analysis says learning diverges (spectral radius >= 1).
  bool refuse_unstable = false;
  /// learning.require: refuse to run unless the analysis shows it.
  LearningRequirement require = LearningRequirement::kNone;
};

/// The law axis `axis` learns by: its own axes.N.rule, else learning.rule.
inline LearningRule AxisRule(const LearningSpec& learning, const AxisSpec& axis) {
  return axis.rule.value_or(learning.rule);
}

/// A study, as LoadScenario read and validated it from a scenario file: the plant, one AxisSpec
/// per axis, the learning and the run's repetitions, sample time, plots, protocol and limits.
struct Scenario {
  std::string name;  ///< label of the study (name; defaults to the file's name)
  std::string source;      ///< file it was loaded from
  int repetitions = 51;  ///< number of repetitions, ≥ 1
  double sample_time = 0.02;  ///< T [s]
  double duration = 1.0;      ///< maneuver length [s]; steps p = round(duration / T)
  double tolerance = 0.0;     ///< stop early when every axis's max_abs_error is below it (0: never)
  PlantSpec plant;  ///< the plant and its parameters
  std::vector<AxisSpec> axes;  ///< one per subsystem or joint, in axis order
  LearningSpec learning;  ///< the learning shared by every axis
  std::vector<int> plot_repetitions;  ///< repetitions drawn in the error-history plots
  PlotFormat plot_format = PlotFormat::kSvg;  ///< the plots' files (plots.format)
  ProtocolSpec protocol;  ///< how the processes of a distributed run exchange a repetition
  RunLimits limits;       ///< where a run stops because learning runs away

  /// p, the samples of one repetition: round(duration / sample_time).
  int steps() const;
  /// The number of axes, axes.size().
  int num_axes() const { return static_cast<int>(axes.size()); }
  /// Every axis's label, in axis order.
  std::vector<AxisLabel> axis_labels() const;
};

/// Loads a YAML scenario and applies `key=value` overrides (dotted keys; list items by index,
/// e.g. `axes.0.gain=3`; values parsed as YAML) before validation. Unknown keys, wrong types
/// and out-of-range values throw ScenarioError with one line naming the key and the fix.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace dlc
