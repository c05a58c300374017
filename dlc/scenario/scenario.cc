#include "dlc/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "dlc/scenario/learning_rules.h"
#include "dlc/scenario/plant_types.h"
#include "dlc/scenario/scenario_overrides.h"
#include "dlc/scenario/scenario_readers.h"
#include "dlc/scenario/scenario_schema.h"
#include "dlc/common/text_format.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {
namespace {

// ---------------------------------------------------------------------------------------------
// Validation into the Scenario struct.

void ReadPlant(const MapView& plant, PlantSpec& spec) {
  const std::vector<std::string> names = PlantTypeNames();
  plant.Require("type", "type: " + names.front() + " (or " +
                            Join(std::vector<std::string>(names.begin() + 1, names.end())) + ")");
  // Choice() accepts only the registered names, so the type is found.
  const PlantTypeDescriptor& type = *FindPlantType(plant.Choice("type", names, ""));
  plant.RequireKnownKeys(type.keys, " for type " + type.name);
  spec.type = type.type;
  type.read(plant, spec);
}

Scenario ReadScenario(const YAML::Node& root, const std::string& path, const Reporter& reporter) {
  const MapView top(root, "", reporter);
  // A per-process file of dlc split (role: ...) is not a scenario: name whose it is.
  if (top.Has("role")) {
    const std::string role = top.String("role", "");
    reporter.Fail("role", "this is " + role + "'s file of a dlc split, not a scenario; give it "
                          "to " + role + " --config (--scenario takes a whole scenario)");
  }
  top.RequireKnownKeys(kTopKeys);
  Scenario scenario;
  scenario.source = path;
  scenario.name = top.String("name", Stem(path));

  ReadRunKeys(top, scenario.repetitions, scenario.sample_time, scenario.duration,
              scenario.tolerance);

  scenario.protocol = ReadProtocol(top);
  scenario.limits = ReadLimits(top);
  ReadPlant(MapView(top.Require("plant", "plant: {type: coupled_lti, ...}"), "plant", reporter),
            scenario.plant);

  // Before the axes: an axis's default unit is that of the output it learns.
  if (std::optional<YAML::Node> learning = top.Get("learning")) {
    scenario.learning = ReadLearning(MapView(*learning, "learning", reporter));
  }
  const PlantTypeDescriptor& plant_type = PlantTypeOf(scenario.plant);
  const int plant_axes = plant_type.num_axes(scenario.plant);
  const std::string axes_example = "[{trajectory: s1}, {trajectory: s2}]";
  int index = 0;
  for (const YAML::Node& item :
       ListItems(top.Require("axes", "axes: " + axes_example), "axes", reporter, axes_example)) {
    // An axis beyond the plant's is refused below; until then it has the generic label.
    const AxisLabel default_label =
        index < plant_axes ? plant_type.axis_label(scenario.plant, index, scenario.learning.output)
                           : GenericAxisLabel(index);
    const MapView axis(item, "axes." + std::to_string(index), reporter);
    scenario.axes.push_back(ReadAxis(axis, path, default_label));
    CheckIdentification(axis, scenario.axes.back(), scenario.learning);
    ++index;
  }
  if (scenario.num_axes() != plant_axes) {
    reporter.Fail("axes", "has " + std::to_string(scenario.num_axes()) + " items but the plant " +
                              plant_type.describe_axes(scenario.plant) +
                              "; give one axis per plant input");
  }
  scenario.plant.imperfections =
      ReadPlantImperfections(top, MapView(*top.Get("plant"), "plant", reporter), plant_axes,
                             scenario.learning.output);
  if (scenario.learning.output == OutputKind::kVelocity && !plant_type.has_velocity) {
    std::vector<std::string> with_velocity;
    for (const PlantTypeDescriptor& type : PlantTypes()) {
      if (type.has_velocity) with_velocity.push_back(type.name);
    }
    reporter.Fail("learning.output", "velocity needs a plant that measures velocities (" +
                                         Join(with_velocity) + "); the " + plant_type.name +
                                         " plant has position outputs only; use "
                                         "learning.output=position");
  }
  CheckAxisRules(scenario, reporter);
  for (int i = 0; i < scenario.num_axes(); ++i) {
    if (const std::optional<QFilterSpec>& q = scenario.axes[i].q_filter) {
      RequireQFilterFits(*q, scenario.steps(), reporter, "axes." + std::to_string(i) + ".q_filter");
    }
  }

  scenario.plot_repetitions = ReadPlots(top, scenario.repetitions);
  scenario.plot_format = ReadPlotFormat(top);
  return scenario;
}

}  // namespace

int Scenario::steps() const { return static_cast<int>(std::lround(duration / sample_time)); }

std::vector<AxisLabel> Scenario::axis_labels() const {
  std::vector<AxisLabel> labels;
  for (const AxisSpec& axis : axes) labels.push_back(axis.label);
  return labels;
}

YAML::Node LoadScenarioTree(const std::string& path, const std::vector<std::string>& overrides) {
  const Reporter reporter(path);
  YAML::Node root = LoadYamlMap(path, "scenario", "(name, plant, axes, ...)");
  for (const std::string& assignment : overrides) ApplyOverride(root, assignment, reporter);
  return root;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  const Reporter reporter(path);
  const YAML::Node root = LoadScenarioTree(path, overrides);
  try {
    return ReadScenario(root, path, reporter);
  } catch (const YAML::Exception& e) {
    // yaml-cpp should not throw past the checks above; if it does, keep the one-line contract.
    throw ScenarioError(path + ": " + e.msg);
  }
}

}  // namespace dlc
