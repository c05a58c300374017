#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace dlc {

/// A program that `dlc launch` runs and supervises, with its output in a log file of its own.
struct ChildProcess {
  std::string name;      ///< e.g. axis_agent1
  std::string log;       ///< OUT/logs/<name>.log: its stderr, and its stdout unless piped
  pid_t pid = -1;
  int stdout_pipe = -1;  ///< the read end of its stdout when spawned with `pipe_stdout`
  bool running = false;  ///< spawned and not yet reaped
  int status = 0;        ///< its wait status, once reaped
};

/// Forks and execs `argv` (argv[0] a path) with its output in child.log (stdout piped back if
/// `pipe_stdout`); with an empty child.log it keeps this process's stdout and stderr. The child gets SIGTERM when dlc launch dies, and the default SIGINT/SIGTERM
/// handling. With `ahead`, the program runs ahead of every normal process: the lowest real-time
/// priority (SCHED_FIFO 1), set before exec so that every thread it starts inherits it (needs
/// root; the caller checks that it took). Throws std::runtime_error when it cannot start.
void Spawn(ChildProcess& child, const std::vector<std::string>& argv, bool pipe_stdout,
           bool ahead = false);

/// A wait status in words: "exited with status 3", "killed by Segmentation fault".
std::string DescribeExitStatus(int status);
/// A wait status as a shell would report it: the exit status, or 128 + the signal.
int ExitCode(int status);

/// The last `lines` lines of a log, each indented as "  | ...", for an error message, led by
/// the log's last error line ("PROGRAM: error: MESSAGE") and "..." when that line is older than
/// the tail: libraries may write after a program's error (LCM's tcpq client retries its
/// connection, a line at a time, while the program exits), and the error is what the reader needs.
std::string Tail(const std::string& path, size_t lines);

/// Sends `signal` to every running child.
void SignalAll(std::vector<ChildProcess>& children, int signal);
/// Reaps one ended child of `children` (only those), pointing `ended` at it; false if none.
bool Reap(std::vector<ChildProcess>& children, ChildProcess** ended);
bool AnyRunning(const std::vector<ChildProcess>& children);
/// Waits up to `seconds` for every child to end, reaping them.
void WaitAll(std::vector<ChildProcess>& children, double seconds);
/// Ends every child: reaps those already ended, then SIGTERM, and SIGKILL after 3 s.
void StopAll(std::vector<ChildProcess>& children);

/// `program` as found on PATH, or empty.
std::string FindOnPath(const std::string& program);

}  // namespace dlc
