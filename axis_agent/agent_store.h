#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "axis_agent/axis_learner.h"
#include "axis_agent/axis_memory.h"

namespace dlc {

/// An agent's durable state in its --memory folder, so that a restarted agent (same folder)
/// resumes exactly where it was. Two files, each written atomically (WriteFileAtomically: one
/// fsync of the file, one of the folder) and checksummed (AgentFileWriter's layout):
///   axis<i>.learned  the AxisMemory after the last repetition learned from, and that
///                    repetition's report, in one file: one durable write per repetition holds
///                    both, so neither can be on disk without the other, and a repeated END is
///                    answered with the same report after a restart;
///   axis<i>.outputs  y(0..p) of the repetition being finished, written before the agent
///                    acknowledges the last sample (so the plant's DONE means "every agent can
///                    learn from this repetition, even after a restart"); lock-step only (a
///                    realtime or batch agent learns when the history comes).
/// Every double is stored losslessly (FormatHexFloat). A damaged file (corrupt, truncated, of
/// another format) is refused on load with std::runtime_error naming the file and the fix:
/// delete the --memory folder. So is a folder of an older dlc (axis<i>.memory and .report).
class AgentStore {
 public:
  struct Outputs {
    int rep = 0;
    Eigen::VectorXd y;  ///< y(k), k = 0..p
  };

  /// Creates `dir` if needed. Throws std::runtime_error naming the folder when it can't.
  AgentStore(std::string dir, int axis);

  /// What the agent has learned: its memory after repetition j and j's report.
  struct Learned {
    AxisMemory memory;
    AxisRepetitionReport report;
  };

  /// Nothing when the agent has learned nothing yet (no file).
  std::optional<Learned> LoadLearned() const;
  /// Precondition: learned.report.rep == learned.memory.completed_repetitions (checked:
  /// std::invalid_argument).
  void SaveLearned(const Learned& learned) const;
  std::optional<Outputs> LoadOutputs() const;
  void SaveOutputs(const Outputs& outputs) const;

  const std::string& dir() const { return dir_; }
  std::string learned_path() const;

 private:
  std::string Path(const std::string& suffix) const;
  std::string dir_;
  int axis_;
};

}  // namespace dlc
