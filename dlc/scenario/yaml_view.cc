#include "dlc/scenario/yaml_view.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace dlc {

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

std::string Child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

void Reporter::Fail(const std::string& key, const std::string& message) const {
  throw ScenarioError(file_ + ": " + (key.empty() ? std::string("(top level)") : key) + ": " +
                      message);
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

std::optional<YAML::Node> Find(const YAML::Node& map, const std::string& key) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return std::nullopt;
}

MapView::MapView(const YAML::Node& node, std::string path, const Reporter& reporter)
    : node_(node), path_(std::move(path)), reporter_(reporter) {
  if (!node_.IsMap()) reporter_.Fail(path_, "expected a map of keys, got " + Describe(node_));
}

void MapView::RequireKnownKeys(const std::vector<std::string>& known,
                               const std::string& context) const {
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) reporter_.Fail(path_, "map keys must be plain names");
    const std::string key = it->first.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      reporter_.Fail(Child(path_, key),
                     "unknown key" + context + "; known keys here: " + Join(known));
    }
    if (!seen.insert(key).second) {
      reporter_.Fail(Child(path_, key), "appears twice; keep one");
    }
  }
}

std::optional<YAML::Node> MapView::Get(const std::string& key) const {
  std::optional<YAML::Node> found = Find(node_, key);
  if (found && found->IsNull()) return std::nullopt;  // `key:` with no value means "default"
  return found;
}

YAML::Node MapView::Require(const std::string& key, const std::string& example) const {
  std::optional<YAML::Node> found = Get(key);
  if (!found) reporter_.Fail(Child(path_, key), "missing; add it, e.g. " + example);
  return *found;
}

double MapView::Double(const std::string& name, double fallback) const {
  std::optional<YAML::Node> node = Get(name);
  return node ? AsDouble(*node, key(name)) : fallback;
}

std::optional<double> MapView::OptionalDouble(const std::string& name) const {
  std::optional<YAML::Node> node = Get(name);
  if (!node) return std::nullopt;
  return AsDouble(*node, key(name));
}

int MapView::Int(const std::string& name, int fallback) const {
  std::optional<YAML::Node> node = Get(name);
  return node ? AsInt(*node, key(name)) : fallback;
}

bool MapView::Bool(const std::string& name, bool fallback) const {
  std::optional<YAML::Node> node = Get(name);
  if (!node) return fallback;
  bool value = false;
  if (!node->IsScalar() || !YAML::convert<bool>::decode(*node, value)) {
    reporter_.Fail(key(name), "expected true or false, got " + Describe(*node));
  }
  return value;
}

std::string MapView::String(const std::string& name, const std::string& fallback) const {
  std::optional<YAML::Node> node = Get(name);
  if (!node) return fallback;
  if (!node->IsScalar()) reporter_.Fail(key(name), "expected a name, got " + Describe(*node));
  return node->Scalar();
}

std::string MapView::Choice(const std::string& name, const std::vector<std::string>& choices,
                            const std::string& fallback) const {
  const std::string value = String(name, fallback);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    reporter_.Fail(key(name), "unknown value '" + value + "'; use one of " + Join(choices));
  }
  return value;
}

double MapView::AsDouble(const YAML::Node& node, const std::string& key) const {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    reporter_.Fail(key, "expected a number, got " + Describe(node));
  }
  if (!std::isfinite(value)) {
    reporter_.Fail(key, "must be a finite number (got " + Describe(node) + ")");
  }
  return value;
}

int MapView::AsInt(const YAML::Node& node, const std::string& key) const {
  int value = 0;
  if (!node.IsScalar() || !YAML::convert<int>::decode(node, value)) {
    reporter_.Fail(key, "expected an integer, got " + Describe(node));
  }
  return value;
}

Eigen::MatrixXd MapView::Matrix(const YAML::Node& node, const std::string& key, Flat flat,
                                int columns, const std::string& columns_are) const {
  if (node.IsScalar()) return Eigen::MatrixXd::Constant(1, 1, AsDouble(node, key));
  if (!node.IsSequence() || node.size() == 0) {
    reporter_.Fail(
        key, "expected a matrix (a list of rows, e.g. [[1, 0], [0, 1]]), got " + Describe(node));
  }
  if (!node[0].IsSequence()) {
    if (flat == Flat::kReject) {
      reporter_.Fail(key, "expected a matrix as a list of rows, e.g. [[1, 0], [0, 1]]");
    }
    const Eigen::VectorXd vector = Vector(node, key);
    if (flat == Flat::kColumn) return vector;
    return vector.transpose();
  }
  const int rows = static_cast<int>(node.size());
  // Rows of one length make a matrix whose shape the caller checks as a whole ("must be 3x3");
  // ragged ones are refused here, at the first row of another count than `columns` (or row 0's).
  bool ragged = false;
  for (int i = 0; i < rows; ++i) {
    ragged = ragged || !node[i].IsSequence() || node[i].size() != node[0].size();
  }
  const bool given = ragged && columns >= 0;
  const int cols = given ? columns : static_cast<int>(node[0].size());
  const std::string expected =
      std::to_string(cols) + (given ? (columns_are.empty() ? "" : " (" + columns_are + ")")
                                    : std::string(", like row 0"));
  Eigen::MatrixXd matrix(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const std::string row_key = key + "." + std::to_string(i);
    if (!node[i].IsSequence()) {
      reporter_.Fail(row_key, "expected a row of " + expected + " numbers, got " +
                                  Describe(node[i]));
    }
    const int count = static_cast<int>(node[i].size());
    if (count != cols) {
      reporter_.Fail(row_key, "row " + std::to_string(i) + " has " + std::to_string(count) +
                                  (count == 1 ? " number" : " numbers") + ", expected " +
                                  expected);
    }
    for (int j = 0; j < cols; ++j) {
      matrix(i, j) = AsDouble(node[i][j], row_key + "." + std::to_string(j));
    }
  }
  return matrix;
}

Eigen::VectorXd MapView::Vector(const YAML::Node& node, const std::string& key) const {
  if (!node.IsSequence() || node.size() == 0) {
    reporter_.Fail(key, "expected a list of numbers, got " + Describe(node));
  }
  Eigen::VectorXd vector(node.size());
  for (size_t i = 0; i < node.size(); ++i) {
    vector(i) = AsDouble(node[i], key + "." + std::to_string(i));
  }
  return vector;
}

std::vector<YAML::Node> ListItems(const YAML::Node& node, const std::string& key,
                                  const Reporter& reporter, const std::string& example) {
  if (!node.IsSequence() || node.size() == 0) {
    reporter.Fail(key, "expected a non-empty list, e.g. " + example + "; got " + Describe(node));
  }
  return std::vector<YAML::Node>(node.begin(), node.end());
}

}  // namespace dlc
