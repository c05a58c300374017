#include "dlc/scenario/scenario_schema.h"

#include <algorithm>
#include <map>

#include "dlc/scenario/learning_rules.h"
#include "dlc/scenario/plant_types.h"
#include "dlc/scenario/q_filter_spec.h"
#include "dlc/scenario/yaml_view.h"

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
                                           "axes",     "learning",    "plots",
                                           kProtocolKey, "limits"};
// An axis's trajectory keys, then the keys its learning law may read, which the rules own.
const std::vector<std::string> kAxisKeys = [] {
  std::vector<std::string> keys = {"trajectory", "offset", "scale", "trajectory_csv", "name",
                                   "unit", "rule", "q_filter"};
  for (const LearningRuleDescriptor& rule : LearningRules()) keys = Union(keys, rule.axis_keys);
  keys.push_back("probe");  // the identification's (input_influence: identify), whatever the rule
  return keys;
}();
const std::vector<std::string> kLearningKeys = {"rule", "eigenvalue", "initial_input", "output",
                                                "refuse_unstable", "require"};
const std::vector<std::string> kPlotsKeys = {"repetitions", "format"};
const std::vector<std::string> kProtocolKeys = {kProtocolModeKey, kTimeScaleKey};
// saturate_input is the plant's (PlantImperfections); the coordinator reads only the other two.
const std::vector<std::string> kLimitsKeys = {"max_error", "max_input", "saturate_input"};

const std::vector<std::string>* MapKeys(const std::string& pattern,
                                        const std::string& plant_type) {
  if (pattern == "plant") {
    if (const PlantTypeDescriptor* type = FindPlantType(plant_type)) return &type->keys;
  }
  static const std::map<std::string, std::vector<std::string>> maps = [] {
    std::map<std::string, std::vector<std::string>> maps = {
        {"", kTopKeys},
        {"axes.#", kAxisKeys},
        {"axes.#.q_filter", kQFilterKeys},
        {"learning", kLearningKeys},
        {"plots", kPlotsKeys},
        {kProtocolKey, kProtocolKeys},
        {"limits", kLimitsKeys},
    };
    for (const PlantTypeDescriptor& type : PlantTypes()) {
      maps["plant"] = Union(maps["plant"], type.keys);
      for (const auto& [nested, keys] : type.nested_keys) {
        maps[Child("plant", nested)] = Union(maps[Child("plant", nested)], keys);
      }
    }
    return maps;
  }();
  auto it = maps.find(pattern);
  return it == maps.end() ? nullptr : &it->second;
}

bool IsListOfMaps(const std::string& pattern) {
  return MapKeys(Child(pattern, "#")) != nullptr;
}

}  // namespace dlc
