#include "dlc/common/axis_label.h"

namespace dlc {

AxisLabel GenericAxisLabel(int axis) { return {"y" + std::to_string(axis), ""}; }

AxisLabel LabelOf(const std::vector<AxisLabel>& labels, int axis) {
  if (axis >= 0 && static_cast<size_t>(axis) < labels.size()) return labels[axis];
  return GenericAxisLabel(axis);
}

std::string WithUnit(const std::string& text, const std::string& unit) {
  return unit.empty() ? text : text + " [" + unit + "]";
}

std::string AxisLabelProblem(const std::string& text, bool is_unit) {
  if (text.empty()) return is_unit ? "" : "is empty";
  if (text.size() > kAxisLabelMaxBytes) {
    return "is " + std::to_string(text.size()) + " bytes long; at most " +
           std::to_string(kAxisLabelMaxBytes) + " fit a plot's label and a progress line";
  }
  if (text.front() == ' ' || text.back() == ' ') return "begins or ends with a space";
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "holds a control character";
    if (c == ',' || c == '"') return std::string("holds '") + c + "' (axes.csv's separator/quote)";
    if (c == '[' || c == ']') return "holds a bracket (the unit is shown in brackets)";
  }
  return "";
}

}  // namespace dlc
