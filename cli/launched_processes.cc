#include "cli/launched_processes.h"

#include <poll.h>
#include <unistd.h>

#include <utility>

#include "cli/lcm_recorder.h"

namespace dlc {

LaunchedProcesses::LaunchedProcesses(LaunchPlan plan) : plan_(std::move(plan)) {}

LaunchedProcesses::~LaunchedProcesses() {
  StopAll(children_);
  StopAll(recorder_);
  for (const ChildProcess& child : children_) {
    if (child.stdout_pipe >= 0) ::close(child.stdout_pipe);
  }
}

void LaunchedProcesses::Start(FolderLock& out_lock) {
  // The recorder first, subscribed before any dlc process publishes; it is stopped last.
  if (!plan_.lcm_log.empty()) {
    recorder_.push_back({"lcm-logger", (plan_.logs / "lcm-logger.log").string()});
    StartRecorder(recorder_.front(), plan_.lcm_url, plan_.lcm_log);
  }
  children_.reserve(plan_.programs.size());
  for (std::size_t i = 0; i + 1 < plan_.programs.size(); ++i) {
    children_.push_back({plan_.programs[i].name, plan_.programs[i].log});
    Spawn(children_.back(), plan_.programs[i].argv, false);
  }
  const LaunchedProgram& coordinator = plan_.coordinator();
  children_.push_back({coordinator.name, coordinator.log});
  out_lock.HandDown(true);  // to the coordinator only, which writes the results
  try {
    Spawn(children_.back(), coordinator.argv, true);
  } catch (...) {
    out_lock.HandDown(false);
    throw;
  }
  out_lock.HandDown(false);
  pipe_open_ = true;
  coordinator_log_.open(coordinator.log, std::ios::app);
}

// Echoes and logs what the coordinator printed; false at end of file.
bool LaunchedProcesses::Forward(std::ostream& echo) {
  char buffer[4096];
  const ssize_t n = ::read(children_.back().stdout_pipe, buffer, sizeof buffer);
  if (n <= 0) return false;
  echo.write(buffer, n);
  echo.flush();
  coordinator_log_.write(buffer, n);
  coordinator_log_.flush();
  return true;
}

LaunchOutcome LaunchedProcesses::Watch(const volatile std::sig_atomic_t& signal,
                                       std::ostream& echo, std::ostream& say) {
  ChildProcess& coordinator = children_.back();
  while (true) {
    if (signal != 0) {
      say << "dlc launch: interrupted; stopping every process\n";
      StopAll(children_);
      return {LaunchOutcome::How::kInterrupted, 130};
    }
    if (pipe_open_) {
      pollfd fd{coordinator.stdout_pipe, POLLIN, 0};
      if (::poll(&fd, 1, 100) > 0) pipe_open_ = Forward(echo);
    } else {
      ::usleep(50000);
    }
    ChildProcess* ended = nullptr;
    while (Reap(children_, &ended)) {
      if (ended == &coordinator) {
        while (pipe_open_) pipe_open_ = Forward(echo);
        const int result = ExitCode(coordinator.status);
        if (result != 0) {
          say << "dlc launch: coordinator " << DescribeExitStatus(coordinator.status) << "; see "
              << coordinator.log << ":\n" << Tail(coordinator.log, 5);
        }
        // The coordinator's STOP ends the others; give them a moment, then make sure.
        WaitAll(children_, 3);
        StopAll(children_);
        return {LaunchOutcome::How::kCoordinatorEnded, result};
      }
      if (ended->status != 0) {
        say << "dlc launch: " << ended->name << " " << DescribeExitStatus(ended->status)
            << "; stopping the others. See " << ended->log << ":\n" << Tail(ended->log, 5);
        StopAll(children_);
        const int code = ExitCode(ended->status);
        return {LaunchOutcome::How::kProgramFailed, code != 0 ? code : 1};
      }
    }
  }
}

bool LaunchedProcesses::StopRecorder() { return dlc::StopRecorder(recorder_); }

}  // namespace dlc
