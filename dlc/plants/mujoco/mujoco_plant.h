#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/plants/plant.h"
#include "dlc/scenario/scenario.h"
#include "dlc/scenario/trajectory.h"

// MuJoCo's types, declared here so that users of this header need not see mujoco.h.
struct mjModel_;
struct mjData_;

namespace dlc {

/// A plant given by a MuJoCo model file (MJCF or URDF), MujocoSpec. Axis i drives the hinge or
/// slide joint spec.joints[i] with a PD servo that tracks the axis's trajectory q_i*(t), the
/// learning input u_i added to its generalized force (as Example 2's servos do, paper-spec §4):
///   τ_i = −kp_i (q_i − q_i*(t)) − kd_i (q̇_i − q̇_i*(t)) + u_i,
/// applied as qfrc_applied and evaluated at every stage of MuJoCo's integrator (through
/// mjcb_control), so the servo is continuous in time like the built-in robot's. One sample T is
/// T / timestep calls of mj_step with u held (zero-order hold), in the model's own integrator
/// and options. Every repetition starts from the same mjData (mj_copyData of a kept one), so
/// the same inputs give the same measurements, bit for bit.
///
/// Process-wide state: MuJoCo's error and warning handlers (InstallMujocoErrorHandlers) and
/// mjcb_control, which this class sets once to its servo and which then dispatches to the plant
/// stepping on the calling thread (one mjData per plant; plants on different threads are
/// independent). Other code of the process must not set mjcb_control.
class MujocoPlant final : public Plant {
 public:
  /// Loads spec.model_path and checks it against the spec, with `references` the axes'
  /// trajectories (one per joint). Throws ScenarioError naming the key: a model MuJoCo cannot
  /// load (the file and MuJoCo's message), an unknown joint (listing the model's), a joint
  /// that is not a hinge or slide, a sample time that is not a whole multiple of the model's
  /// timestep (both numbers), an unknown keyframe, or qpos/qvel of the wrong length.
  MujocoPlant(const MujocoSpec& spec, std::vector<Trajectory> references, double sample_time,
              int steps);
  ~MujocoPlant() override;  ///< frees the model and its data
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  /// One per joint of spec.joints.
  int num_axes() const override { return static_cast<int>(joints_.size()); }
  /// Every joint measures its velocity (qvel).
  bool has_velocity() const override { return true; }
  /// The sampled linearization along the trajectories x*(t), u*(t) (u*: what keeps the joints
  /// on them, by mj_inverse; the model's other degrees of freedom at their initial values):
  /// central finite differences of one sample (all its substeps), from x*(kT) with u*(t)
  /// applied over the sample and the perturbation held; 2·(2nv + na + axes) sample runs per
  /// sample. The state is [q_0, q̇_0, q_1, q̇_1, ...] of the axes' joints in axis order (as
  /// the built-in plants group them), then the other degrees of freedom's [q, q̇] (in MuJoCo's
  /// tangent space), then the actuator activations; state_axis says so (-1: no axis's).
  SampledLinearModel Linearize(OutputKind output) const override;
  /// C·B(0) from the first sample alone.
  Eigen::MatrixXd FirstStepInfluence(OutputKind output) const override;

  /// mj_step calls per sample: T / the model's timestep.
  int substeps() const { return substeps_; }
  /// The model's timestep [s].
  double timestep() const;

 private:
  /// Each axis's joint position (qpos) and velocity (qvel).
  std::vector<JointMeasurement> DoMeasure() const override;
  struct Joint {
    std::string name;
    int qpos_address, dof_address;
    double kp, kd;
  };
  class ActiveServo;  // makes a plant's servo the one mjcb_control applies on this thread
  friend class ActiveServo;
  // mjcb_control: the servo of the plant stepping on this thread, if any.
  static void ApplyServo(const mjModel_* model, mjData_* data);

  void DoReset() override;
  void DoStep(const Eigen::VectorXd& input) override;
  // Steps `data` over sample k, [kT, (k+1)T], holding `input`, plus the reference input
  // u*(t) when `feedforward` (scratch data for mj_inverse) is given. Throws PlantFailure
  // naming the time and joint when the state stops being finite or MuJoCo warns.
  void StepSample(mjData_* data, int k, const Eigen::VectorXd& input, mjData_* feedforward) const;
  // Sets the joints of `data` to the reference at time t (position, velocity, acceleration;
  // the other degrees of freedom keep theirs) and runs mj_inverse: qfrc_inverse at each
  // joint's dof is then u*(t), the input that holds it on the reference.
  void SetReferenceState(double t, mjData_* data) const;
  // A(k) (when `with_a`) and B(k) of one sample by central differences.
  void LinearizeSample(int k, bool with_a, Eigen::MatrixXd* A, Eigen::MatrixXd* B) const;
  Eigen::MatrixXd OutputMatrix(OutputKind output) const;
  // ", joint 'NAME'" of the joint MuJoCo's `warning` (QPOS, QVEL or QACC not finite) is about,
  // or "" when it names none.
  std::string UnstableJoint(const mjData_* data, const std::string& warning) const;
  int tangent_size() const;

  std::string model_file_;
  std::unique_ptr<mjModel_, void (*)(mjModel_*)> model_;
  std::unique_ptr<mjData_, void (*)(mjData_*)> initial_;  // every repetition's start
  std::unique_ptr<mjData_, void (*)(mjData_*)> data_;     // the running repetition
  std::vector<Joint> joints_;
  std::vector<int> state_order_;  // the tangent index ([dq, q̇, act]) of each linearized state
  std::vector<Trajectory> references_;
  int substeps_;
};

}  // namespace dlc
