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
/// resumes exactly where it was. Three files, each written atomically (WriteFileAtomically) and
/// checksummed (AgentFileWriter's layout):
///   axis<i>.memory   the AxisMemory after the last repetition learned from (AxisMemory::Save);
///   axis<i>.outputs  y(0..p) of the repetition being finished, written before the agent
///                    acknowledges the last sample (so the plant's DONE means "every agent can
///                    learn from this repetition, even after a restart"); lock-step only (a
///                    realtime or batch agent learns when the history comes);
///   axis<i>.report   the report of the last repetition learned from, written before the memory,
///                    so a repeated END is answered with the same report after a restart.
/// Every double is stored losslessly (FormatHexFloat). A damaged file (corrupt, truncated, of
/// another format) is refused on load with std::runtime_error naming the file and the fix:
/// delete the --memory folder.
class AgentStore {
 public:
  struct Outputs {
    int rep = 0;
    Eigen::VectorXd y;  ///< y(k), k = 0..p
  };

  /// Creates `dir` if needed. Throws std::runtime_error naming the folder when it can't.
  AgentStore(std::string dir, int axis);

  std::optional<AxisMemory> LoadMemory() const;
  void SaveMemory(const AxisMemory& memory) const;
  std::optional<Outputs> LoadOutputs() const;
  void SaveOutputs(const Outputs& outputs) const;
  std::optional<AxisRepetitionReport> LoadReport() const;
  void SaveReport(const AxisRepetitionReport& report) const;

  const std::string& dir() const { return dir_; }
  std::string memory_path() const;

 private:
  std::string Path(const std::string& suffix) const;
  std::string dir_;
  int axis_;
};

}  // namespace dlc
