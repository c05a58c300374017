#include "dlc/scenario/plant_imperfections.h"

#include <cmath>
#include <functional>
#include <optional>

#include "dlc/common/text_format.h"

namespace dlc {

const std::vector<std::string> kPlantNoiseKeys = {"seed", "output_std", "disturbance_std"};
const std::vector<std::string> kPlantLoadKeys = {"offset", "amplitude", "frequency", "phase"};
const std::vector<std::string> kPlantImperfectionKeys = {"noise", "load"};

double LoadProfile::At(double t) const {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return offset + amplitude * std::sin(kTwoPi * frequency * t + phase);
}

bool PlantImperfections::saturates() const {
  for (double limit : saturate_input) {
    if (limit > 0.0) return true;
  }
  return false;
}

bool PlantImperfections::any() const {
  auto positive = [](const std::vector<double>& values) {
    for (double v : values) {
      if (v > 0.0) return true;
    }
    return false;
  };
  for (const LoadProfile& profile : load) {
    if (!profile.none()) return true;
  }
  return positive(output_std) || positive(disturbance_std) || saturates();
}

namespace {

// `name` of `map` as one number per axis: a number for every axis, or a list of num_axes
// numbers; each must pass `allowed` (`range` words it, e.g. ">= 0"). Empty when absent.
std::vector<double> PerAxis(const MapView& map, const std::string& name, int num_axes,
                            const std::function<bool(double)>& allowed,
                            const std::string& range) {
  const std::optional<YAML::Node> node = map.Get(name);
  if (!node) return {};
  const std::string key = map.key(name);
  std::vector<double> values;
  if (node->IsSequence()) {
    if (static_cast<int>(node->size()) != num_axes) {
      map.reporter().Fail(key, "has " + std::to_string(node->size()) + " values but the plant has " +
                                   std::to_string(num_axes) +
                                   " axes; give one per axis, or one number for all");
    }
    for (std::size_t i = 0; i < node->size(); ++i) {
      values.push_back(map.AsDouble((*node)[i], key + "." + std::to_string(i)));
    }
  } else {
    values.assign(num_axes, map.AsDouble(*node, key));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!allowed(values[i])) {
      map.reporter().Fail(node->IsSequence() ? key + "." + std::to_string(i) : key,
                          "must be a finite number" + (range.empty() ? "" : " " + range) + " (got " +
                              FormatNumber(values[i], 12) + ")");
    }
  }
  return values;
}

bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }
bool Finite(double v) { return std::isfinite(v); }

}  // namespace

PlantImperfections ReadPlantImperfections(const MapView& top, const MapView& plant, int num_axes,
                                          OutputKind output) {
  PlantImperfections spec;
  spec.noisy_output = output;
  if (const std::optional<YAML::Node> node = plant.Get("noise")) {
    const MapView noise(*node, plant.key("noise"), plant.reporter());
    noise.RequireKnownKeys(kPlantNoiseKeys);
    if (noise.Has("seed")) {
      const YAML::Node seed = *noise.Get("seed");
      const double value = noise.AsDouble(seed, noise.key("seed"));
      // Integers only, and exactly representable: 0 .. 2^53.
      if (!(value >= 0.0 && value <= 9007199254740992.0 && value == std::floor(value))) {
        plant.reporter().Fail(noise.key("seed"), "must be a whole number from 0 to 2^53 = "
                                                 "9007199254740992 (got " +
                                                     FormatNumber(value, 17) + ")");
      }
      spec.seed = static_cast<std::uint64_t>(value);
    }
    spec.output_std = PerAxis(noise, "output_std", num_axes, NonNegative, ">= 0 (0: no noise)");
    spec.disturbance_std =
        PerAxis(noise, "disturbance_std", num_axes, NonNegative, ">= 0 (0: no disturbance)");
  }
  if (const std::optional<YAML::Node> node = plant.Get("load")) {
    const MapView load(*node, plant.key("load"), plant.reporter());
    load.RequireKnownKeys(kPlantLoadKeys);
    const std::vector<double> offset = PerAxis(load, "offset", num_axes, Finite, "");
    const std::vector<double> amplitude = PerAxis(load, "amplitude", num_axes, Finite, "");
    const std::vector<double> frequency =
        PerAxis(load, "frequency", num_axes, NonNegative, ">= 0 [Hz]");
    const std::vector<double> phase = PerAxis(load, "phase", num_axes, Finite, "[rad]");
    spec.load.assign(num_axes, LoadProfile{});
    for (int i = 0; i < num_axes; ++i) {
      if (!offset.empty()) spec.load[i].offset = offset[i];
      if (!amplitude.empty()) spec.load[i].amplitude = amplitude[i];
      if (!frequency.empty()) spec.load[i].frequency = frequency[i];
      if (!phase.empty()) spec.load[i].phase = phase[i];
    }
  }
  if (const std::optional<YAML::Node> node = top.Get("limits")) {
    const MapView limits(*node, "limits", top.reporter());
    spec.saturate_input = PerAxis(limits, "saturate_input", num_axes, NonNegative,
                                  ">= 0 (the largest |u| the actuator applies; 0: no limit)");
  }
  return spec;
}

}  // namespace dlc
