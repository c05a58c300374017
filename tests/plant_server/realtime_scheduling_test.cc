// RequestRealtimeScheduling: its line says what the kernel then reports. Each request runs in a
// forked child, so this test process keeps its own scheduling and unlocked memory.

#include "plant_server/realtime_scheduling.h"

#include <linux/capability.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace dlc {
namespace {

// What a child saw: the line, then the kernel's view of the child after the request.
struct ChildView {
  std::string line;
  int policy = -1;
  int priority = -1;
  long locked_kb_before = -1;  // VmLck in /proc/self/status
  long locked_kb_after = -1;
};

long LockedKilobytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmLck:") {
      long kb = -1;
      status >> kb;
      return kb;
    }
    status.ignore(1 << 20, '\n');
  }
  return -1;
}

// What a child gives up before its request.
struct Drop {
  bool fifo = false;  // CAP_SYS_NICE, and RLIMIT_RTPRIO to 0
  bool lock = false;  // CAP_IPC_LOCK, and RLIMIT_MEMLOCK to 0
};

// Takes the privileges away, so that the process may not run SCHED_FIFO or lock memory, root
// or not. False if it could not.
bool DropPrivileges(Drop drop) {
  const rlimit none{0, 0};
  if (drop.fifo && setrlimit(RLIMIT_RTPRIO, &none) != 0) return false;
  if (drop.lock && setrlimit(RLIMIT_MEMLOCK, &none) != 0) return false;
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3] = {};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  for (const int capability : {CAP_SYS_NICE, CAP_IPC_LOCK}) {
    if (capability == CAP_SYS_NICE ? !drop.fifo : !drop.lock) continue;
    const unsigned bit = 1u << (capability % 32);
    data[capability / 32].effective &= ~bit;
    data[capability / 32].permitted &= ~bit;
    data[capability / 32].inheritable &= ~bit;
  }
  return syscall(SYS_capset, &header, data) == 0;
}

// Runs RequestRealtimeScheduling(priority) in a forked child (after dropping the privileges
// `drop` names) and returns what the child saw.
ChildView RequestInChild(int priority, Drop drop) {
  int fds[2];
  if (pipe(fds) != 0) ADD_FAILURE() << "pipe failed";
  const pid_t pid = fork();
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return {};
  }
  if (pid == 0) {
    close(fds[0]);
    std::ostringstream out;
    const long before = LockedKilobytes();
    std::string line;
    if (!DropPrivileges(drop)) {
      line = "child: could not drop privileges";
    } else {
      try {
        line = RequestRealtimeScheduling(priority);
      } catch (const std::exception& error) {
        line = std::string("child: threw ") + error.what();
      }
    }
    sched_param param{};
    sched_getparam(0, &param);
    out << sched_getscheduler(0) << ' ' << param.sched_priority << ' ' << before << ' '
        << LockedKilobytes() << ' ' << line;
    const std::string text = out.str();
    ssize_t written = 0;
    while (written < static_cast<ssize_t>(text.size())) {
      const ssize_t n = write(fds[1], text.data() + written, text.size() - written);
      if (n <= 0) break;
      written += n;
    }
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buffer[4096];
  ssize_t n;
  while ((n = read(fds[0], buffer, sizeof buffer)) > 0) text.append(buffer, n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  ChildView view;
  std::istringstream in(text);
  in >> view.policy >> view.priority >> view.locked_kb_before >> view.locked_kb_after;
  in.get();
  std::getline(in, view.line);
  return view;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The line names what the child has afterwards, whichever of it the kernel granted here.
void ExpectLineMatchesKernel(const ChildView& view, int priority) {
  SCOPED_TRACE(view.line);
  EXPECT_EQ(view.line.rfind("real-time scheduling: ", 0), 0u);
  if (view.policy == SCHED_FIFO) {
    EXPECT_EQ(view.priority, priority);
    EXPECT_TRUE(Contains(view.line, "SCHED_FIFO priority " + std::to_string(priority)));
    EXPECT_FALSE(Contains(view.line, "normal scheduling"));
  } else {
    EXPECT_EQ(view.policy, SCHED_OTHER);
    EXPECT_TRUE(Contains(view.line, "not permitted") || Contains(view.line, "not available"));
    EXPECT_TRUE(Contains(view.line, "running with normal scheduling"));
    EXPECT_FALSE(Contains(view.line, "SCHED_FIFO priority"));
  }
  EXPECT_EQ(view.locked_kb_before, 0);
  EXPECT_EQ(Contains(view.line, "memory locked"), view.locked_kb_after > 0)
      << "VmLck " << view.locked_kb_after << " kB";
}

TEST(RealtimeSchedulingTest, TheLineSaysWhatTheKernelGranted) {
  const int priority = sched_get_priority_min(SCHED_FIFO);  // the lowest: nothing starves
  const ChildView view = RequestInChild(priority, Drop{});
  ExpectLineMatchesKernel(view, priority);
  std::cout << "here: " << view.line << "\n";
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);  // this process untouched
}

TEST(RealtimeSchedulingTest, WithoutPrivilegesItRunsNormallyAndSaysWhy) {
  const int priority = sched_get_priority_min(SCHED_FIFO);
  const ChildView view = RequestInChild(priority, Drop{true, true});
  ASSERT_NE(view.line, "child: could not drop privileges");
  ExpectLineMatchesKernel(view, priority);
  EXPECT_EQ(view.policy, SCHED_OTHER);
  EXPECT_EQ(view.locked_kb_after, 0);
  EXPECT_EQ(view.line,
            "real-time scheduling: not permitted (SCHED_FIFO: Operation not permitted; "
            "mlockall: locked memory limited to 0 kB without CAP_IPC_LOCK): running with normal "
            "scheduling; run as root or grant CAP_SYS_NICE and CAP_IPC_LOCK (or ulimit -r " +
                std::to_string(priority) + " and ulimit -l unlimited)");
}

TEST(RealtimeSchedulingTest, EachRefusalIsReportedOnItsOwn) {
  const int priority = sched_get_priority_min(SCHED_FIFO);
  const ChildView no_fifo = RequestInChild(priority, Drop{true, false});
  ASSERT_NE(no_fifo.line, "child: could not drop privileges");
  ExpectLineMatchesKernel(no_fifo, priority);
  EXPECT_EQ(no_fifo.policy, SCHED_OTHER);
  EXPECT_TRUE(Contains(no_fifo.line, "(SCHED_FIFO: Operation not permitted")) << no_fifo.line;

  const ChildView no_lock = RequestInChild(priority, Drop{false, true});
  ASSERT_NE(no_lock.line, "child: could not drop privileges");
  ExpectLineMatchesKernel(no_lock, priority);
  EXPECT_EQ(no_lock.locked_kb_after, 0);
  EXPECT_TRUE(
      Contains(no_lock.line, "mlockall: locked memory limited to 0 kB without CAP_IPC_LOCK"))
      << no_lock.line;
  if (no_lock.policy == SCHED_FIFO) {  // where the kernel grants SCHED_FIFO (root, here)
    EXPECT_EQ(no_lock.line, "real-time scheduling: SCHED_FIFO priority " +
                                std::to_string(priority) +
                                ", memory not locked (mlockall: locked memory limited to 0 kB "
                                "without CAP_IPC_LOCK): steps may wait for page faults; grant "
                                "CAP_IPC_LOCK (or ulimit -l unlimited)");
  }
}

TEST(RealtimeSchedulingTest, APriorityOutOfRangeThrowsNamingTheRangeAndChangesNothing) {
  const int min = sched_get_priority_min(SCHED_FIFO);
  const int max = sched_get_priority_max(SCHED_FIFO);
  const std::string range = std::to_string(min) + ".." + std::to_string(max);
  const int policy = sched_getscheduler(0);
  for (const int priority : {min - 1, max + 1, 0, -1, INT_MAX, INT_MIN}) {
    if (priority >= min && priority <= max) continue;
    try {
      RequestRealtimeScheduling(priority);
      ADD_FAILURE() << "priority " << priority << " did not throw";
    } catch (const std::invalid_argument& error) {
      EXPECT_TRUE(Contains(error.what(), "SCHED_FIFO's range " + range)) << error.what();
      EXPECT_TRUE(Contains(error.what(), "priority " + std::to_string(priority)))
          << error.what();
    }
  }
  EXPECT_EQ(sched_getscheduler(0), policy);
  EXPECT_EQ(LockedKilobytes(), 0);
}

}  // namespace
}  // namespace dlc
