#pragma once

// What the benchmarks that write an agent's learned record write.

#include <Eigen/Dense>

#include "dlc/learning/agent_store.h"

namespace dlc {
namespace bench {

/// What an agent has learned after repetition 1 at p. The record's content does not matter,
/// only its size: every double is written the same way.
inline AgentStore::Learned LearnedAt(int p) {
  AxisRepetitionReport report;
  report.rep = 1;
  report.desired = Eigen::VectorXd::Random(p + 1);
  report.output = Eigen::VectorXd::Random(p + 1);
  report.input = Eigen::VectorXd::Random(p);
  AxisMemory memory;
  memory.completed_repetitions = 1;  // = report.rep
  memory.input = Eigen::VectorXd::Random(p);
  memory.last_error = Eigen::VectorXd::Random(p);
  return {memory, report};
}

}  // namespace bench
}  // namespace dlc
