#pragma once

#include <string>

namespace dlc {

/// Asks the kernel to run this process as a real-time one, for a plant that steps on a wall
/// clock: the SCHED_FIFO policy at `priority` (sched_setscheduler(0, ...): the calling thread,
/// and threads it creates afterwards inherit it) and every page locked in memory, now and
/// future (mlockall(MCL_CURRENT | MCL_FUTURE)), so that no step waits for another process or
/// for a page fault. Call it early in main(), before the process starts other threads.
///
/// Memory is locked only when the process has CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK
/// (ulimit -l): under a finite limit, locking future pages would make every allocation beyond
/// it fail later; the line then says memory is not locked and why.
///
/// Returns one line saying exactly what it got, e.g.
///   "real-time scheduling: SCHED_FIFO priority 50, memory locked"
///   "real-time scheduling: not permitted (SCHED_FIFO: Operation not permitted; mlockall:
///    locked memory limited to 8192 kB without CAP_IPC_LOCK): running with normal scheduling;
///    run as root or grant CAP_SYS_NICE and CAP_IPC_LOCK (or ulimit -r 50 and ulimit -l
///    unlimited)"
/// (one line; wrapped here). The line contains "SCHED_FIFO priority <priority>" exactly when
/// the policy was set, "normal scheduling" when it was not, and "memory locked" exactly when
/// memory was locked. Never throws for lack of permission: what was refused stays as it was.
///
/// Throws std::invalid_argument, naming the range, unless
/// sched_get_priority_min(SCHED_FIFO) <= priority <= sched_get_priority_max(SCHED_FIFO)
/// (1..99 on Linux); then it has changed nothing.
std::string RequestRealtimeScheduling(int priority);

}  // namespace dlc
