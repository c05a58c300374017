#include "cli/child_process.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dlc {

namespace fs = std::filesystem;

void Spawn(ChildProcess& child, const std::vector<std::string>& argv, bool pipe_stdout,
           bool ahead) {
  int pipe_fds[2] = {-1, -1};
  if (pipe_stdout && ::pipe(pipe_fds) != 0) {
    throw std::runtime_error("cannot start " + argv.front() + ": pipe: " + std::strerror(errno));
  }
  const int log_fd =
      child.log.empty()
          ? -1
          : ::open(child.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (!child.log.empty() && log_fd < 0) {
    throw std::runtime_error("cannot write " + child.log + ": " + std::strerror(errno));
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    throw std::runtime_error("cannot start " + argv.front() + ": fork: " + std::strerror(errno));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive dlc launch
    if (ahead) {
      sched_param realtime{};
      realtime.sched_priority = 1;
      ::sched_setscheduler(0, SCHED_FIFO, &realtime);  // the parent checks that it took
    }
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    if (pipe_stdout) {
      ::dup2(pipe_fds[1], STDOUT_FILENO);
    } else if (log_fd >= 0) {
      ::dup2(log_fd, STDOUT_FILENO);
    }
    if (log_fd >= 0) ::dup2(log_fd, STDERR_FILENO);
    if (pipe_stdout) {
      ::close(pipe_fds[0]);
      ::close(pipe_fds[1]);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::fprintf(stderr, "dlc launch: cannot run %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  if (log_fd >= 0) ::close(log_fd);
  if (pipe_stdout) {
    ::close(pipe_fds[1]);
    child.stdout_pipe = pipe_fds[0];
  }
  child.pid = pid;
  child.running = true;
}

std::string DescribeExitStatus(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "ended";
}

int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string Tail(const std::string& path, size_t lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  std::string error_line;
  size_t count = 0, error_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++count;
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
    if (line.find(": error: ") != std::string::npos) {
      error_line = line;
      error_number = count;
    }
  }
  if (!error_line.empty() && count - error_number >= lines) {
    last.push_front("...");
    last.push_front(error_line);
  }
  std::string text;
  for (const std::string& l : last) text += "  | " + l + "\n";
  return text;
}

void SignalAll(std::vector<ChildProcess>& children, int signal) {
  for (ChildProcess& c : children) {
    if (c.running) ::kill(c.pid, signal);
  }
}

bool Reap(std::vector<ChildProcess>& children, ChildProcess** ended) {
  for (ChildProcess& c : children) {
    int status = 0;
    if (c.running && ::waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.running = false;
      c.status = status;
      *ended = &c;
      return true;
    }
  }
  return false;
}

bool AnyRunning(const std::vector<ChildProcess>& children) {
  for (const ChildProcess& c : children) {
    if (c.running) return true;
  }
  return false;
}

void WaitAll(std::vector<ChildProcess>& children, double seconds) {
  for (int i = 0; i < seconds * 20 && AnyRunning(children); ++i) {
    ChildProcess* ended = nullptr;
    while (Reap(children, &ended)) {
    }
    if (AnyRunning(children)) ::usleep(50000);
  }
}

void StopAll(std::vector<ChildProcess>& children) {
  WaitAll(children, 0);
  SignalAll(children, SIGTERM);
  WaitAll(children, 3);
  SignalAll(children, SIGKILL);
  WaitAll(children, 5);
}

std::string FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

}  // namespace dlc
