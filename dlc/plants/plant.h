#pragma once

#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "dlc/common/output_kind.h"
#include "dlc/analysis/sampled_linear_model.h"
#include "dlc/scenario/scenario.h"

namespace dlc {

/// The plant cannot go on with the maneuver (its simulation went unstable): what() is one line
/// naming what failed and where in the plant (the joint), without the step, which the caller
/// knows. A run stops at that repetition and keeps the repetitions done.
class PlantFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A plant that repeats one maneuver of `steps` samples. It owns its dynamics and any joint
/// servos; the learning inputs enter through Step(), one value per axis, held constant over the
/// sample interval (zero-order hold). Deterministic: the same inputs after Reset() of the same
/// repetition give the same measurements, bit for bit.
///
/// What a real plant adds to its dynamics (PlantImperfections: measurement noise, a random
/// disturbance, a repeating load, actuator saturation) is applied here, around the type's
/// DoStep() and DoMeasure(), so that no plant type writes it: Step() clips each input to its
/// axis's limit (applied_input()), adds the load and the disturbance of (repetition, sample,
/// axis) and steps the dynamics with the sum; Measure() adds the measurement noise of
/// (repetition, sample, axis) to what the dynamics measure. Every random number is a function
/// of the seed, the repetition, the sample and the axis (dlc/plants/plant_noise.h). Without
/// imperfections Step() and Measure() pass the values through untouched.
class Plant {
 public:
  virtual ~Plant() = default;

  /// The number of axes: inputs (one per axis) and joints measured.
  virtual int num_axes() const = 0;
  /// T [s], the hold interval of each input.
  double sample_time() const { return sample_time_; }
  /// p, the samples of one maneuver.
  int steps() const { return steps_; }
  /// Samples applied since the last Reset(); the measurement is at t = step() * sample_time().
  int step() const { return step_; }
  /// The repetition (from 1) the last Reset() started: with step() it picks the noise.
  int repetition() const { return repetition_; }

  /// What this plant adds to its dynamics (none by default); MakePlant() sets the scenario's.
  /// Precondition: each per-axis list empty or of num_axes() values.
  void SetImperfections(PlantImperfections imperfections);
  /// What SetImperfections() set: the noise, loads and saturation Step() and Measure() apply.
  const PlantImperfections& imperfections() const { return imperfections_; }

  /// Back to the initial state at step 0 of repetition `repetition` (>= 1), whose noise and
  /// disturbances the following steps draw.
  void Reset(int repetition = 1);
  /// Holds `input` (one value per axis), clipped to each axis's limits.saturate_input, over
  /// [kT, (k+1)T] and advances to step k+1.
  /// Preconditions: input.size() == num_axes(), step() < steps(). Throws PlantFailure when the
  /// plant cannot go on; it is then only good for Reset().
  void Step(const Eigen::VectorXd& input);
  /// The input the last Step() applied, each axis's clipped to its limit: what the agents learn
  /// from. Before any Step() since construction, empty.
  const Eigen::VectorXd& applied_input() const { return applied_; }
  /// `input` as the actuators apply it: each axis's clipped to its limits.saturate_input.
  Eigen::VectorXd Saturate(const Eigen::VectorXd& input) const;
  /// Each joint's measurement at the current step, with the measurement noise of this
  /// repetition and step added to the learned output.
  std::vector<JointMeasurement> Measure() const;
  /// True when Measure() reports joint velocities as well as positions.
  virtual bool has_velocity() const = 0;

  /// The sampled linear model over the maneuver (exact for LTI plants; for nonlinear ones the
  /// exact discretization of the linearization about the desired trajectory), with C selecting
  /// `output` of each axis. Throws std::invalid_argument when the plant lacks that output.
  virtual SampledLinearModel Linearize(OutputKind output) const = 0;

  /// C·B(0) of Linearize(output), num_axes() × num_axes(): what each output measures one
  /// sample after a unit pulse on each input at the start of the maneuver. This default builds
  /// the whole Linearize() (O(p)); plants that know B(0) directly override it so that resolving
  /// the input influences stays O(1) at any p. Throws like Linearize().
  virtual Eigen::MatrixXd FirstStepInfluence(OutputKind output) const;

 protected:
  /// A plant of `steps` samples of `sample_time` [s] each, at step 0.
  Plant(double sample_time, int steps) : sample_time_(sample_time), steps_(steps) {}
  /// Resets the dynamics to the initial state (Reset() then sets step() to 0).
  virtual void DoReset() = 0;
  /// Advances the dynamics by one sample holding `input`; Step() has checked its
  /// preconditions, applied the imperfections and then counts the step.
  virtual void DoStep(const Eigen::VectorXd& input) = 0;
  /// Each joint's exact measurement at the current step (Measure() adds the noise).
  virtual std::vector<JointMeasurement> DoMeasure() const = 0;

 private:
  double sample_time_;
  int steps_;
  int step_ = 0;
  // Clips each axis of `input` to its limit (Saturate() without a copy).
  void SaturateInPlace(Eigen::VectorXd& input) const;

  int repetition_ = 1;
  PlantImperfections imperfections_;
  Eigen::VectorXd applied_;
};

/// Builds the plant a scenario describes. Throws ScenarioError for inconsistent specs.
std::unique_ptr<Plant> MakePlant(const Scenario& scenario);

}  // namespace dlc
