#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "dlc/scenario/scenario.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {

/// What core knows of one plant type: how a scenario names it, which keys its `plant` map may
/// hold, how they are read into its PlantSpec, and what the plant offers the axes. It is the only
/// place that decides these; nothing else tests a plant's type. The plant model itself (its
/// dynamics) lives in dlc_plant, whose registry (dlc/plants/plant_registry.h) holds a factory
/// for every type listed by PlantTypes().
struct PlantTypeDescriptor {
  std::string name;  ///< the value of plant.type
  PlantSpec::Type type;  ///< the PlantSpec::type it reads into
  std::vector<std::string> keys;  ///< keys of the plant map, "type" included
  /// Maps nested in the plant map, by key pattern relative to it; list items are written "#",
  /// e.g. "subsystems.#" for every item of the list `subsystems`.
  std::map<std::string, std::vector<std::string>> nested_keys;
  /// Reads the plant map into `spec` (spec.type is already set). Precondition: the map's keys
  /// have been checked against `keys`. Failures name the key through the view's Reporter.
  void (*read)(const MapView& plant, PlantSpec& spec);
  /// Number of axes (inputs and outputs) of the plant `spec` describes.
  int (*num_axes)(const PlantSpec& spec);
  /// The plant's axes for the axis-count error, which reads "the plant <this>", e.g.
  /// "has 2 subsystems".
  std::string (*describe_axes)(const PlantSpec& spec);
  /// True when its joints measure velocity as well as position (learning.output=velocity).
  bool has_velocity;
  /// True for a continuous-time plant sampled with a zero-order hold, whose B(k) and A(k) vary
  /// with k: `dlc analyze` draws them (paper Figs. 6-9).
  bool sampled_continuous;
  /// The default name and unit of axis `axis` (0 <= axis < num_axes(spec)) when it learns
  /// `output` (`axes.N.name` and `axes.N.unit` override them).
  AxisLabel (*axis_label)(const PlantSpec& spec, int axis, OutputKind output);
  /// The files the plant map names (a model file), as the key of the plant map and the file as
  /// written there (relative to the scenario's folder unless absolute); `dlc split` copies each
  /// beside plant.yaml. nullptr: the type names none.
  std::vector<std::pair<std::string, std::string>> (*files)(const PlantSpec& spec);
  /// The files the first of files() loads in turn (what a model file includes, its meshes), each
  /// relative to that file's folder; `dlc split` copies each to the same place relative to the
  /// copy, so the folder keeps the layout the model expects. Throws ScenarioError naming the
  /// file for one it cannot read. nullptr: the type's files load none.
  std::vector<std::string> (*dependencies)(const PlantSpec& spec);
};

/// Every plant type a scenario may name, in the order error messages list them.
const std::vector<PlantTypeDescriptor>& PlantTypes();

/// The names of PlantTypes(), e.g. for "use one of coupled_lti, polar_robot".
std::vector<std::string> PlantTypeNames();

/// The type named `name`, or nullptr when no plant type has that name.
const PlantTypeDescriptor* FindPlantType(const std::string& name);

/// The descriptor of `spec.type`. Throws std::logic_error when that type has no descriptor
/// (a PlantSpec::Type added without registering it in plant_types.cc).
const PlantTypeDescriptor& PlantTypeOf(const PlantSpec& spec);

}  // namespace dlc
