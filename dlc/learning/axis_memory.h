#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "dlc/learning/input_influence_identification.h"

namespace dlc {

class RecordReader;
class RecordWriter;

/// What an axis has learned: enough to resume after a restart.
struct AxisMemory {
  int axis = 0;  ///< which axis learned it, 0-based
  int completed_repetitions = 0;  ///< j: repetitions learned from so far
  Eigen::VectorXd input;          ///< u^{j+1}(k), k = 0 .. p-1: the input for the next repetition
  Eigen::VectorXd last_error;     ///< e^j(k+1), k = 0 .. p-1 (empty before repetition 1 ends)
  /// The identification of C_iB_i (axes.N.input_influence: identify), under way or done;
  /// absent for an axis given its C_iB_i or gain (its files are then those of a dlc without it).
  std::optional<InputInfluenceIdentification> identification;

  /// Writes the memory to `path` atomically (WriteFileAtomically), losslessly (every double
  /// round-trips bit for bit) and checksummed. Throws std::runtime_error naming the path on
  /// failure.
  void Save(const std::string& path) const;
  /// Reads a memory written by Save(). Returns nullopt when `path` does not exist; throws
  /// std::runtime_error naming the path and the problem when it is corrupt or truncated.
  static std::optional<AxisMemory> Load(const std::string& path);

  /// The memory's lines (axis, completed_repetitions, steps, input, last_error, then the
  /// identification's when there is one), for a file that holds more than the memory
  /// (AgentStore's). Throws std::invalid_argument when last_error is
  /// neither empty nor p long.
  void AppendTo(RecordWriter& file) const;
  /// Reads those lines; throws `file`'s refusal when they are not a memory.
  static AxisMemory ReadFrom(RecordReader& file);
};

/// Same axis and repetitions, and the same input, last error and identification bit for bit.
bool operator==(const AxisMemory& a, const AxisMemory& b);

}  // namespace dlc
