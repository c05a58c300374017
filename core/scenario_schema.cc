#include "core/scenario_schema.h"

#include <algorithm>
#include <map>

namespace dlc {
namespace {

std::vector<std::string> Union(std::vector<std::string> a, const std::vector<std::string>& b) {
  for (const std::string& key : b) {
    if (std::find(a.begin(), a.end(), key) == a.end()) a.push_back(key);
  }
  return a;
}

}  // namespace

const std::vector<std::string> kTopKeys = {"name",     "repetitions", "sample_time",
                                           "duration", "tolerance",   "plant",
                                           "axes",     "learning",    "plots"};
const std::vector<std::string> kCoupledLtiKeys = {"type", "subsystems", "coupling",
                                                  "coupling_matrix"};
const std::vector<std::string> kPolarRobotKeys = {
    "type", "model", "mass_base", "mass_load", "load_offset",          "inertia",
    "kp_r", "kd_r",  "kp_theta",  "kd_theta",  "integration_tolerance"};
const std::vector<std::string> kSubsystemKeys = {"A", "B", "C"};
const std::vector<std::string> kAxisKeys = {"trajectory",      "offset",          "scale",
                                            "trajectory_csv",  "input_influence", "gain",
                                            "learning_matrix", "learning_column"};
const std::vector<std::string> kLearningKeys = {"rule", "eigenvalue", "initial_input", "output",
                                                "refuse_unstable"};
const std::vector<std::string> kPlotsKeys = {"repetitions"};

const std::vector<std::string>* MapKeys(const std::string& pattern,
                                        const std::string& plant_type) {
  if (pattern == "plant" && plant_type == "coupled_lti") return &kCoupledLtiKeys;
  if (pattern == "plant" && plant_type == "polar_robot") return &kPolarRobotKeys;
  static const std::map<std::string, std::vector<std::string>> maps = {
      {"", kTopKeys},
      {"plant", Union(kCoupledLtiKeys, kPolarRobotKeys)},
      {"plant.subsystems.#", kSubsystemKeys},
      {"axes.#", kAxisKeys},
      {"learning", kLearningKeys},
      {"plots", kPlotsKeys},
  };
  auto it = maps.find(pattern);
  return it == maps.end() ? nullptr : &it->second;
}

bool IsListOfMaps(const std::string& pattern) {
  return pattern == "plant.subsystems" || pattern == "axes";
}

}  // namespace dlc
