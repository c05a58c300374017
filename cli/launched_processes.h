#pragma once

#include <csignal>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "cli/child_process.h"
#include "cli/launch_plan.h"
#include "dlc/storage/folder_lock.h"

namespace dlc {

/// How a launched run ended (LaunchedProcesses::Watch()).
struct LaunchOutcome {
  enum class How {
    kCoordinatorEnded,  ///< the coordinator exited (exit_code its own, 0 on success)
    kProgramFailed,     ///< another program exited non-zero first (exit_code its, at least 1)
    kInterrupted,       ///< dlc launch got SIGINT or SIGTERM (exit_code 130)
  };
  How how = How::kCoordinatorEnded;
  int exit_code = 0;
};

/// The programs of a LaunchPlan, started and watched: the lcm-logger recorder (with --lcm-log)
/// subscribed before any dlc program publishes and stopped after the last one; then the plant,
/// the agents and the coordinator, each with its log, the coordinator's stdout echoed and
/// logged. Stops every program it started when it goes.
class LaunchedProcesses {
 public:
  explicit LaunchedProcesses(LaunchPlan plan);
  ~LaunchedProcesses();
  LaunchedProcesses(const LaunchedProcesses&) = delete;
  LaunchedProcesses& operator=(const LaunchedProcesses&) = delete;

  /// Starts the recorder (when the plan has an lcm_log) and every program, in the plan's order;
  /// `out_lock` (the plan's out, claimed) is handed down to the coordinator only. Throws
  /// std::runtime_error when one cannot start (those started are stopped by the destructor).
  void Start(FolderLock& out_lock);

  /// Watches until the coordinator ends, another program fails, or `signal` becomes non-zero
  /// (a handler's flag), echoing the coordinator's stdout on `echo` and into its log. Says on
  /// `say` which program failed (with its log's tail) or that the run was interrupted. After
  /// a failure or an interruption every program is stopped; after the coordinator's end, the
  /// others are given 3 s to end on its STOP, then stopped. Precondition: Start() succeeded.
  LaunchOutcome Watch(const volatile std::sig_atomic_t& signal, std::ostream& echo,
                      std::ostream& say);

  /// Stops the recorder (SIGINT, as a user would) once every program has ended; true when it
  /// ended cleanly or there was none. Called by Watch()'s caller when it is done with the run.
  bool StopRecorder();

  const LaunchPlan& plan() const { return plan_; }

 private:
  bool Forward(std::ostream& echo);

  LaunchPlan plan_;
  std::vector<ChildProcess> recorder_;  // empty, or the one lcm-logger
  std::vector<ChildProcess> children_;  // the plan's programs, the coordinator last
  std::ofstream coordinator_log_;       // its log, for its echoed stdout, appended
  bool pipe_open_ = false;
};

}  // namespace dlc
