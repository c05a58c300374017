#include "dlc/scenario/plant_types/mujoco_type.h"

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dlc/common/axis_label.h"
#include "dlc/common/text_format.h"
#include "dlc/scenario/plant_types/mjcf_dependencies.h"
#include "dlc/scenario/scenario_readers.h"

namespace dlc {
namespace {

// The list at `name` of `plant` as numbers, one per joint; `positive` refuses values <= 0.
std::vector<double> PerJoint(const MapView& plant, const std::string& name, size_t joints,
                             bool positive, const std::string& example) {
  const Eigen::VectorXd values =
      plant.Vector(plant.Require(name, name + ": " + example), plant.key(name));
  if (static_cast<size_t>(values.size()) != joints) {
    plant.reporter().Fail(plant.key(name), "has " + std::to_string(values.size()) +
                                               " values but plant.joints names " +
                                               std::to_string(joints) +
                                               " joints; give one per joint");
  }
  for (int i = 0; i < values.size(); ++i) {
    if (positive ? !(values(i) > 0.0) : !(values(i) >= 0.0)) {
      plant.reporter().Fail(plant.key(name) + "." + std::to_string(i),
                            std::string("must be ") + (positive ? "> 0" : ">= 0") + " (got " +
                                FormatNumber(values(i), 12) + ")");
    }
  }
  return std::vector<double>(values.data(), values.data() + values.size());
}

void ReadMujoco(const MapView& plant, MujocoSpec& spec) {
  const Reporter& reporter = plant.reporter();
  spec.model = plant.String("model", "");
  if (spec.model.empty()) {
    reporter.Fail(plant.key("model"),
                  "names no model file; give an MJCF or URDF file, e.g. model: models/arm.xml "
                  "(relative to the scenario)");
  }
  spec.model_path = BesideScenario(reporter.file(), spec.model);

  const std::string example = "[shoulder, elbow]";
  std::set<std::string> seen;
  int index = 0;
  for (const YAML::Node& item : ListItems(plant.Require("joints", "joints: " + example),
                                          plant.key("joints"), reporter, example)) {
    const std::string key = plant.key("joints") + "." + std::to_string(index++);
    if (!item.IsScalar() || item.Scalar().empty()) {
      reporter.Fail(key, "expected a joint name of the model, got " + Describe(item));
    }
    if (!seen.insert(item.Scalar()).second) {
      reporter.Fail(key, "joint '" + item.Scalar() +
                             "' is named twice; give each axis its own joint");
    }
    spec.joints.push_back(item.Scalar());
  }
  spec.kp = PerJoint(plant, "kp", spec.joints.size(), /*positive=*/false, "[985.6, 450.9]");
  spec.kd = PerJoint(plant, "kd", spec.joints.size(), /*positive=*/false, "[443.5, 182.2]");

  if (const std::optional<YAML::Node> units = plant.Get("units")) {
    int unit_index = 0;
    for (const YAML::Node& item : ListItems(*units, plant.key("units"), reporter, "[m, rad]")) {
      const std::string key = plant.key("units") + "." + std::to_string(unit_index++);
      const std::string unit = item.IsScalar() ? item.Scalar() : "";
      // The velocity's unit is the longer one: if it can label an axis, so can the position's.
      const std::string problem = item.IsScalar()
                                      ? AxisLabelProblem(unit + "/s", /*is_unit=*/true)
                                      : "expected a unit, e.g. m or rad";
      if (!problem.empty()) reporter.Fail(key, problem);
      spec.units.push_back(unit);
    }
    if (spec.units.size() != spec.joints.size()) {
      reporter.Fail(plant.key("units"), "has " + std::to_string(spec.units.size()) +
                                            " units but plant.joints names " +
                                            std::to_string(spec.joints.size()) +
                                            " joints; give one per joint");
    }
  }

  spec.keyframe = plant.String("keyframe", "");
  for (const char* name : {"qpos", "qvel"}) {
    if (!plant.Has(name)) continue;
    if (!spec.keyframe.empty()) {
      reporter.Fail(plant.key(name), "give plant.keyframe or plant.qpos/plant.qvel, not both");
    }
    const Eigen::VectorXd values = plant.Vector(*plant.Get(name), plant.key(name));
    (std::string(name) == "qpos" ? spec.qpos : spec.qvel)
        .assign(values.data(), values.data() + values.size());
  }
}

// A joint's name as an axis name, or the generic label when it cannot be one (axes.csv).
std::string AxisName(const MujocoSpec& spec, int axis, OutputKind output) {
  const std::string name = output == OutputKind::kVelocity
                               ? "d" + spec.joints[axis] + "/dt"
                               : spec.joints[axis];
  return AxisLabelProblem(name, /*is_unit=*/false).empty() ? name : GenericAxisLabel(axis).name;
}

}  // namespace

const PlantTypeDescriptor& MujocoType() {
  static const PlantTypeDescriptor descriptor{
      "mujoco",
      PlantSpec::Type::kMujoco,
      {"type", "model", "joints", "kp", "kd", "units", "keyframe", "qpos", "qvel"},
      {},
      [](const MapView& plant, PlantSpec& spec) { ReadMujoco(plant, spec.mujoco); },
      [](const PlantSpec& spec) { return static_cast<int>(spec.mujoco.joints.size()); },
      [](const PlantSpec& spec) {
        return "mujoco has " + std::to_string(spec.mujoco.joints.size()) + " joints (" +
               Join(spec.mujoco.joints) + " of plant.joints)";
      },
      /*has_velocity=*/true,
      /*sampled_continuous=*/true,
      // The joint's name, and its unit when plant.units gives it (only the model file says
      // whether a joint is a hinge or a slide, and this layer does not read it).
      [](const PlantSpec& spec, int axis, OutputKind output) {
        const std::vector<std::string>& units = spec.mujoco.units;
        const std::string unit = units.empty() ? std::string()
                                 : output == OutputKind::kVelocity ? units[axis] + "/s"
                                                                   : units[axis];
        return AxisLabel{AxisName(spec.mujoco, axis, output), unit};
      },
      [](const PlantSpec& spec) {
        return std::vector<std::pair<std::string, std::string>>{{"model", spec.mujoco.model}};
      },
      // What an MJCF model includes and loads; a URDF's meshes are not read.
      [](const PlantSpec& spec) { return MjcfDependencies(spec.mujoco.model_path); },
  };
  return descriptor;
}

}  // namespace dlc
