#pragma once

#include <string>
#include <vector>

namespace dlc {

/// What one axis measures, for the people reading its plots and progress lines: a short name
/// (r, θ, y0) and the unit of the output it learns (m, rad; empty when the plant's outputs have
/// none). Scenario keys `axes.<i>.name` and `axes.<i>.unit`; the defaults are the plant type's
/// (PlantTypeDescriptor::axis_label).
struct AxisLabel {
  std::string name;  ///< non-empty, e.g. "r", "θ", "y0"
  std::string unit;  ///< may be empty: no unit

  /// Same name and same unit.
  bool operator==(const AxisLabel& other) const {
    return name == other.name && unit == other.unit;
  }
};

/// The label of an axis nothing is known of: y<axis>, no unit.
AxisLabel GenericAxisLabel(int axis);

/// `labels[axis]`, or GenericAxisLabel(axis) when `labels` has no entry for it (a record or a
/// configuration written before axes had labels).
AxisLabel LabelOf(const std::vector<AxisLabel>& labels, int axis);

/// `text` followed by the unit in brackets, "max_k |e(k)| [m]", or `text` alone without a unit.
std::string WithUnit(const std::string& text, const std::string& unit);

/// Longest name or unit, in bytes: a label has to fit beside a number in a progress line.
inline constexpr size_t kAxisLabelMaxBytes = 24;

/// Why `text` cannot be an axis's name (`is_unit` false) or unit, or "" when it can: a name has
/// 1 to kAxisLabelMaxBytes bytes, a unit 0 to that; neither holds control characters, a comma or
/// a quote (they are written into axes.csv) or a bracket (the unit is shown in brackets), nor
/// begins or ends with a space.
std::string AxisLabelProblem(const std::string& text, bool is_unit);

}  // namespace dlc
