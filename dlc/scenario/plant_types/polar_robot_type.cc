#include "dlc/scenario/plant_types/polar_robot_type.h"

#include <string>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

const std::vector<std::string> kRobotModels = {"nonlinear", "linearized"};

void ReadPolarRobot(const MapView& plant, PolarRobotSpec& robot) {
  robot.model = plant.Choice("model", kRobotModels, "nonlinear") == "nonlinear"
                    ? PolarRobotSpec::Model::kNonlinear
                    : PolarRobotSpec::Model::kLinearized;
  auto positive = [&](const std::string& name, double fallback) {
    const double value = plant.Double(name, fallback);
    if (!(value > 0.0)) {
      plant.reporter().Fail(plant.key(name), "must be > 0 (got " + FormatNumber(value, 12) + "); set e.g. " +
                                                 name + "=" + FormatNumber(fallback, 12));
    }
    return value;
  };
  robot.mass_base = positive("mass_base", robot.mass_base);
  robot.mass_load = plant.Double("mass_load", robot.mass_load);
  if (robot.mass_load < 0.0) {
    plant.reporter().Fail(plant.key("mass_load"),
                          "must be >= 0 (got " + FormatNumber(robot.mass_load, 12) + ")");
  }
  robot.load_offset = plant.Double("load_offset", robot.load_offset);
  robot.inertia = positive("inertia", robot.inertia);
  robot.kp_r = plant.Double("kp_r", robot.kp_r);
  robot.kd_r = plant.Double("kd_r", robot.kd_r);
  robot.kp_theta = plant.Double("kp_theta", robot.kp_theta);
  robot.kd_theta = plant.Double("kd_theta", robot.kd_theta);
  robot.integration_tolerance = positive("integration_tolerance", robot.integration_tolerance);
  if (robot.integration_tolerance >= 1e-3) {
    plant.reporter().Fail(plant.key("integration_tolerance"),
                          "must be < 1e-3 for meaningful results (got " +
                              FormatNumber(robot.integration_tolerance, 12) + "); use e.g. 1e-11");
  }
}

}  // namespace

const PlantTypeDescriptor& PolarRobotType() {
  static const PlantTypeDescriptor descriptor{
      "polar_robot",
      PlantSpec::Type::kPolarRobot,
      {"type", "model", "mass_base", "mass_load", "load_offset", "inertia", "kp_r", "kd_r",
       "kp_theta", "kd_theta", "integration_tolerance"},
      {},
      [](const MapView& plant, PlantSpec& spec) { ReadPolarRobot(plant, spec.robot); },
      [](const PlantSpec&) { return 2; },  // the joints r and theta
      [](const PlantSpec&) { return std::string("polar_robot has 2 joints (r, theta)"); },
      /*has_velocity=*/true,
      /*sampled_continuous=*/true,
      // The paper's joints: the radial position r [m] and the angle θ [rad].
      [](const PlantSpec&, int axis, OutputKind output) {
        const bool radial = axis == 0;
        return output == OutputKind::kVelocity
                   ? AxisLabel{radial ? "dr/dt" : "dθ/dt", radial ? "m/s" : "rad/s"}
                   : AxisLabel{radial ? "r" : "θ", radial ? "m" : "rad"};
      },
      /*files=*/nullptr,
      /*dependencies=*/nullptr,
  };
  return descriptor;
}

}  // namespace dlc
