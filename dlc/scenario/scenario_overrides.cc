#include "dlc/scenario/scenario_overrides.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <sstream>
#include <vector>

#include "dlc/scenario/scenario_schema.h"

namespace dlc {

void ApplyOverride(YAML::Node& root, const std::string& assignment, const Reporter& reporter) {
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    reporter.Fail("--set " + assignment, "expected key=value, e.g. --set plant.coupling=5");
  }
  const std::string key = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  const std::string where = key + " (from --set)";

  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    reporter.Fail(where, "value '" + text + "' is not valid YAML (" + e.msg +
                             "); quote it or fix the brackets");
  }

  std::vector<std::string> segments;
  {
    std::stringstream in(key);
    std::string segment;
    while (std::getline(in, segment, '.')) segments.push_back(segment);
    if (key.back() == '.') segments.push_back("");
  }

  YAML::Node current = root;  // a handle; reset() moves it, operator= would overwrite content
  std::string path, pattern;
  for (size_t i = 0; i < segments.size(); ++i) {
    const std::string& segment = segments[i];
    const bool last = i + 1 == segments.size();
    if (segment.empty()) reporter.Fail(where, "empty key segment; write keys like plant.coupling");
    const std::string child_path = Child(path, segment);

    if (current.IsMap()) {
      if (std::optional<YAML::Node> child = Find(current, segment)) {
        if (last) {
          current[segment] = value;
          return;
        }
        current.reset(*child);
      } else {
        // The plant's keys depend on its type (as set so far, earlier --set included).
        std::string plant_type;
        if (pattern == "plant") {
          std::optional<YAML::Node> type = Find(current, "type");
          if (type && type->IsScalar()) plant_type = type->Scalar();
        }
        const std::vector<std::string>* known = MapKeys(pattern, plant_type);
        if (known == nullptr) {
          reporter.Fail(where, path + " has no sub-keys; set " + path + " itself");
        }
        if (std::find(known->begin(), known->end(), segment) == known->end()) {
          const std::string for_type =
              known != MapKeys(pattern) ? " for type " + plant_type : std::string();
          reporter.Fail(where, "unknown key" + for_type + "; known keys here: " + Join(*known));
        }
        if (last) {
          current[segment] = value;
          return;
        }
        if (MapKeys(Child(pattern, segment)) == nullptr) {
          reporter.Fail(where, child_path + " is not in the file; set it whole, e.g. --set " +
                                   child_path + "=[...]");
        }
        current[segment] = YAML::Node(YAML::NodeType::Map);
        current.reset(current[segment]);
      }
      pattern = Child(pattern, segment);
    } else if (current.IsSequence()) {
      const bool is_index =
          segment.size() <= 6 && std::all_of(segment.begin(), segment.end(),
                                             [](unsigned char c) { return std::isdigit(c); });
      const size_t size = current.size();
      if (!is_index) {
        reporter.Fail(where, "'" + segment + "' is not an index of the list " + path + "; use 0.." +
                                 std::to_string(size ? size - 1 : 0));
      }
      const size_t index = std::stoul(segment);
      if (index < size) {
        if (last) {
          current[index] = value;
          return;
        }
        current.reset(current[index]);
      } else if (index == size && IsListOfMaps(pattern)) {
        // Appending one item, e.g. a third axis: validation checks it is complete.
        current.push_back(last ? value : YAML::Node(YAML::NodeType::Map));
        if (last) return;
        current.reset(current[index]);
      } else {
        reporter.Fail(where, "index " + segment + " is out of range: " + path + " has " +
                                 std::to_string(size) + " items");
      }
      pattern = Child(pattern, "#");
    } else {
      reporter.Fail(where, (path.empty() ? std::string("the file") : path) +
                               " is a single value, not a map or list; set " +
                               (path.empty() ? key : path) + " itself");
    }
    path = child_path;
  }
}

}  // namespace dlc
