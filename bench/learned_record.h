#pragma once

// What the benchmarks that write an agent's learned record write.

#include <cstdint>
#include <limits>
#include <vector>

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
  // A session of as many digits as a run's (NewSessionId(): most have 19): the record's size.
  return {memory, report, std::numeric_limits<std::int64_t>::max()};
}

/// What an agent learns in `repetitions` repetitions of a run at p, as its store saves them: y*
/// the same in every one, each report's input the one learned the repetition before, the rest
/// new. A benchmark cycling through them writes what a run writes (the last record's input is
/// not the first's: one repetition in `repetitions` reuses no input).
inline std::vector<AgentStore::Learned> LearnedInARun(int p, int repetitions) {
  std::vector<AgentStore::Learned> run;
  AgentStore::Learned learned = LearnedAt(p);
  for (int j = 1; j <= repetitions; ++j) {
    learned.report.rep = learned.memory.completed_repetitions = j;
    learned.report.input = learned.memory.input;
    learned.report.output = Eigen::VectorXd::Random(p + 1);
    learned.memory.input = Eigen::VectorXd::Random(p);
    learned.memory.last_error = Eigen::VectorXd::Random(p);
    run.push_back(learned);
  }
  return run;
}

}  // namespace bench
}  // namespace dlc
