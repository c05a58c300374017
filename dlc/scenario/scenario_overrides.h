#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "dlc/scenario/yaml_view.h"

namespace dlc {

/// Applies one `--set key=value` to the YAML tree of a scenario, before validation. Dotted keys
/// walk maps, numeric segments index lists (one past the end appends an item to a list of
/// maps); the value is parsed as YAML. A key missing from the tree may be added only if the
/// schema (scenario_schema.h) knows it. Failures go through `reporter`, naming
/// "KEY (from --set)".
void ApplyOverride(YAML::Node& root, const std::string& assignment, const Reporter& reporter);

}  // namespace dlc
