#include "plant_server/realtime_scheduling.h"

#include <linux/capability.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>

namespace dlc {
namespace {

std::string ErrorText(int error) { return std::system_category().message(error); }

bool HasIpcLockCapability() {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3] = {};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  return (data[CAP_IPC_LOCK / 32].effective & (1u << (CAP_IPC_LOCK % 32))) != 0;
}

// Locks every page, now and future, when that cannot make later allocations fail. Returns ""
// when memory is locked, else why not.
std::string LockMemory() {
  rlimit limit{};
  const bool unlimited =
      getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur == RLIM_INFINITY;
  if (!unlimited && !HasIpcLockCapability()) {
    return "locked memory limited to " + std::to_string(limit.rlim_cur / 1024) +
           " kB without CAP_IPC_LOCK";
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return ErrorText(errno);
  return "";
}

}  // namespace

std::string RequestRealtimeScheduling(int priority) {
  const int min = sched_get_priority_min(SCHED_FIFO);
  const int max = sched_get_priority_max(SCHED_FIFO);
  if (priority < min || priority > max) {
    throw std::invalid_argument("real-time scheduling: priority " + std::to_string(priority) +
                                " is outside SCHED_FIFO's range " + std::to_string(min) + ".." +
                                std::to_string(max));
  }
  sched_param param{};
  param.sched_priority = priority;
  const int fifo_error = sched_setscheduler(0, SCHED_FIFO, &param) == 0 ? 0 : errno;
  const std::string lock_error = LockMemory();

  const std::string prefix = "real-time scheduling: ";
  if (fifo_error == 0) {
    const std::string fifo = prefix + "SCHED_FIFO priority " + std::to_string(priority);
    if (lock_error.empty()) return fifo + ", memory locked";
    return fifo + ", memory not locked (mlockall: " + lock_error +
           "): steps may wait for page faults; grant CAP_IPC_LOCK (or ulimit -l unlimited)";
  }
  const std::string refused = fifo_error == EPERM ? "not permitted" : "not available";
  const std::string rtprio = "ulimit -r " + std::to_string(priority);
  if (lock_error.empty()) {
    return prefix + refused + " (SCHED_FIFO: " + ErrorText(fifo_error) +
           "): running with normal scheduling, memory locked; run as root or grant CAP_SYS_NICE "
           "(or " + rtprio + ")";
  }
  return prefix + refused + " (SCHED_FIFO: " + ErrorText(fifo_error) + "; mlockall: " +
         lock_error +
         "): running with normal scheduling; run as root or grant CAP_SYS_NICE and CAP_IPC_LOCK "
         "(or " + rtprio + " and ulimit -l unlimited)";
}

}  // namespace dlc
