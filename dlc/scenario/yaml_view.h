#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "dlc/common/scenario_error.h"

namespace dlc {

/// "a, b, c".
std::string Join(const std::vector<std::string>& items, const std::string& separator = ", ");

/// The dotted key of `key` inside the map at `path` ("" is the top level).
std::string Child(const std::string& path, const std::string& key);

/// Errors of one scenario file: one line, "FILE: KEY: problem; fix".
class Reporter {
 public:
  /// Errors of `file`, as its name is to be shown.
  explicit Reporter(std::string file) : file_(std::move(file)) {}
  /// Throws ScenarioError naming the file and `key` ("(top level)" when empty).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  /// The file the errors name.
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// What a node is, for an error message: "'5'", "a list", "a map", "nothing".
std::string Describe(const YAML::Node& node);

/// Finds `key` in a map node without yaml-cpp's insert-on-lookup.
std::optional<YAML::Node> Find(const YAML::Node& map, const std::string& key);

/// A map of the scenario under validation: typed access by key, and the strict key check.
/// Every failure names the full dotted key through the Reporter, which must outlive the view.
class MapView {
 public:
  /// Fails unless `node` is a map; `path` is its dotted key ("" for the top level).
  MapView(const YAML::Node& node, std::string path, const Reporter& reporter);

  /// Every key must be one of `known`, and appear once. `context` follows "unknown key" in the
  /// error, e.g. " for type coupled_lti".
  void RequireKnownKeys(const std::vector<std::string>& known,
                        const std::string& context = "") const;

  /// The value at `key`; absent when missing or null (`key:` with no value means "default").
  std::optional<YAML::Node> Get(const std::string& key) const;
  /// The value at `key`, or a failure suggesting `example`.
  YAML::Node Require(const std::string& key, const std::string& example) const;
  /// Whether `key` holds a value (Get is not empty).
  bool Has(const std::string& key) const { return Get(key).has_value(); }

  /// The full dotted key of `name` in this map, e.g. "axes.0.gain".
  std::string key(const std::string& name) const { return Child(path_, name); }
  /// This map's dotted key ("" for the top level).
  const std::string& path() const { return path_; }
  /// Where this map's errors go.
  const Reporter& reporter() const { return reporter_; }

  /// The finite number at `name`, or `fallback` when absent; fails on anything else.
  double Double(const std::string& name, double fallback) const;
  /// The finite number at `name`, or nothing when absent; fails on anything else.
  std::optional<double> OptionalDouble(const std::string& name) const;
  /// The integer at `name`, or `fallback` when absent; fails on anything else.
  int Int(const std::string& name, int fallback) const;
  /// true or false at `name`, or `fallback` when absent; fails on anything else.
  bool Bool(const std::string& name, bool fallback) const;
  /// The scalar at `name` as text, or `fallback` when absent; fails on a list or a map.
  std::string String(const std::string& name, const std::string& fallback) const;
  /// One of `choices`; the error lists them.
  std::string Choice(const std::string& name, const std::vector<std::string>& choices,
                     const std::string& fallback) const;

  /// `node` as a finite number; a failure names `key`.
  double AsDouble(const YAML::Node& node, const std::string& key) const;
  /// `node` as an integer; a failure names `key`.
  int AsInt(const YAML::Node& node, const std::string& key) const;

  /// How Matrix shapes a flat list of numbers: refused, a column, or a row.
  enum class Flat { kReject, kColumn, kRow };
  /// A matrix: a list of equal-length rows, or a scalar for 1×1. A flat list of numbers is a
  /// vector, shaped by `flat` (a column for B, a row for C; an error where neither makes sense).
  /// Ragged rows are refused at the first row of another count, naming its count and the
  /// expected one: `columns` when >= 0 (`columns_are` says why, e.g. "the total state
  /// dimension"), else row 0's. Rows of one length are a matrix, whose shape the caller checks.
  Eigen::MatrixXd Matrix(const YAML::Node& node, const std::string& key, Flat flat,
                         int columns = -1, const std::string& columns_are = "") const;
  /// A non-empty list of finite numbers; a failure names `key` (and the item's index).
  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& key) const;

 private:
  YAML::Node node_;
  std::string path_;
  const Reporter& reporter_;
};

/// The items of a non-empty list at `key`; the error suggests `example`.
std::vector<YAML::Node> ListItems(const YAML::Node& node, const std::string& key,
                                  const Reporter& reporter, const std::string& example);

}  // namespace dlc
