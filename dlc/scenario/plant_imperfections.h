#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dlc/common/output_kind.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {

/// The repeating load of one axis (plant.load): d(t) = offset + amplitude sin(2π frequency t +
/// phase), added to the axis's input at t = kT and held over the sample. The same every
/// repetition, as a load that comes with the maneuver (a payload, friction along the path).
struct LoadProfile {
  double offset = 0.0;     ///< in the input's unit
  double amplitude = 0.0;  ///< in the input's unit
  double frequency = 0.0;  ///< [Hz], >= 0
  double phase = 0.0;      ///< [rad]

  /// d(t) [input unit].
  double At(double t) const;
  /// True when d(t) is 0 at every t (nothing to add).
  bool none() const { return offset == 0.0 && amplitude == 0.0; }
};

/// What a real plant does beyond its dynamics, the same for every plant type (Plant::Step and
/// Plant::Measure apply it, dlc/plants/plant.h): measurement noise and a random disturbance,
/// seeded and new every repetition (plant.noise), a load that repeats (plant.load) and the
/// actuators' saturation (limits.saturate_input). Every per-axis list is empty (none) or has
/// one value per axis. The default is a perfect plant: nothing is applied.
struct PlantImperfections {
  /// plant.noise.seed: with the repetition, the sample and the axis it determines every random
  /// number (dlc/plants/plant_noise.h), so a restarted plant draws the same ones.
  std::uint64_t seed = 0;
  /// plant.noise.output_std: the standard deviation of the Gaussian noise added to each axis's
  /// measured `noisy_output` (the state is not touched), per axis.
  std::vector<double> output_std;
  /// plant.noise.disturbance_std: the standard deviation of the Gaussian disturbance added to
  /// each axis's input, a new one every sample and repetition, per axis.
  std::vector<double> disturbance_std;
  /// plant.load: the repeating load of each axis, per axis.
  std::vector<LoadProfile> load;
  /// limits.saturate_input: each axis's actuator limit, |u| <= limit (0: no limit), per axis.
  std::vector<double> saturate_input;
  /// The measured field the output noise is added to: the learned one (learning.output).
  OutputKind noisy_output = OutputKind::kPosition;

  /// True when some axis has a positive saturate_input.
  bool saturates() const;
  /// True when any noise, disturbance, load or saturation is set: a plant without is exact.
  bool any() const;
};

/// The keys of plant.noise and of plant.load, which every plant type's map may hold
/// (PlantTypes() adds them to each, dlc/scenario/plant_types.cc).
extern const std::vector<std::string> kPlantNoiseKeys;
extern const std::vector<std::string> kPlantLoadKeys;  ///< the keys of plant.load
/// The plant map's keys every plant type shares: noise, load.
extern const std::vector<std::string> kPlantImperfectionKeys;

/// Reads plant.noise and plant.load of `plant` and limits.saturate_input of `top` for a plant
/// of `num_axes` axes learning `output`. Each value is a number for every axis or a list of one
/// per axis; a bad value fails in one line naming the key and the allowed range.
PlantImperfections ReadPlantImperfections(const MapView& top, const MapView& plant, int num_axes,
                                          OutputKind output);

}  // namespace dlc
