#include "cli/launch_command.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/study.h"
#include "plant_server/plant.h"
#include "transport/private_netns.h"

namespace dlc {

namespace fs = std::filesystem;

namespace {

/// True when the routing table has an explicit multicast route (like `ip route show 224.0.0.0/4`),
/// which LCM's udpm needs.
bool HasMulticastRoute() {
  std::ifstream routes("/proc/net/route");
  std::string line;
  std::getline(routes, line);  // header
  const uint32_t group = ntohl(inet_addr("224.0.0.1"));
  while (std::getline(routes, line)) {
    std::istringstream fields(line);
    std::string iface, destination, gateway, flags, refcnt, use, metric, mask;
    if (!(fields >> iface >> destination >> gateway >> flags >> refcnt >> use >> metric >> mask)) {
      continue;
    }
    // The kernel prints the network-order addresses as host-order hex.
    const uint32_t dest = ntohl(static_cast<uint32_t>(std::stoul(destination, nullptr, 16)));
    const uint32_t netmask = ntohl(static_cast<uint32_t>(std::stoul(mask, nullptr, 16)));
    const unsigned long route_flags = std::stoul(flags, nullptr, 16);
    // A default route (mask 0) would carry udpm onto the real network: it does not count.
    if ((route_flags & 0x1) != 0 && netmask != 0 && (group & netmask) == dest) return true;
  }
  return false;
}

volatile std::sig_atomic_t g_signal = 0;
void RememberSignal(int signal) { g_signal = signal; }

struct Child {
  std::string name;   // e.g. axis_agent1
  std::string log;    // OUT/logs/<name>.log
  pid_t pid = -1;
  int stdout_pipe = -1;  // coordinator only: its progress lines, echoed and logged
  bool running = false;
  int status = 0;
};

std::string Describe(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "ended";
}

int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

/// Forks and execs `argv` with stdout and stderr to the child's log (or stdout to a pipe).
void Spawn(Child& child, const std::vector<std::string>& argv, bool pipe_stdout) {
  int pipe_fds[2] = {-1, -1};
  if (pipe_stdout && ::pipe(pipe_fds) != 0) {
    throw std::runtime_error(std::string("dlc launch: pipe: ") + std::strerror(errno));
  }
  const int log_fd = ::open(child.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    throw std::runtime_error("dlc launch: cannot write " + child.log + ": " + std::strerror(errno));
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("dlc launch: fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive dlc launch
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::dup2(pipe_stdout ? pipe_fds[1] : log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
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
  ::close(log_fd);
  if (pipe_stdout) {
    ::close(pipe_fds[1]);
    child.stdout_pipe = pipe_fds[0];
  }
  child.pid = pid;
  child.running = true;
}

/// The last lines of a log, for the error message of a failed process.
std::string Tail(const std::string& path, size_t lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string text;
  for (const std::string& l : last) text += "  | " + l + "\n";
  return text;
}

void SignalAll(std::vector<Child>& children, int signal) {
  for (Child& c : children) {
    if (c.running) ::kill(c.pid, signal);
  }
}

bool Reap(std::vector<Child>& children, Child** ended) {
  int status = 0;
  const pid_t pid = ::waitpid(-1, &status, WNOHANG);
  if (pid <= 0) return false;
  for (Child& c : children) {
    if (c.pid == pid) {
      c.running = false;
      c.status = status;
      *ended = &c;
      return true;
    }
  }
  return false;
}

bool AnyRunning(const std::vector<Child>& children) {
  for (const Child& c : children) {
    if (c.running) return true;
  }
  return false;
}

/// Waits up to `seconds` for every child to end, reaping them.
void WaitAll(std::vector<Child>& children, double seconds) {
  for (int i = 0; i < seconds * 20 && AnyRunning(children); ++i) {
    Child* ended = nullptr;
    while (Reap(children, &ended)) {
    }
    if (AnyRunning(children)) ::usleep(50000);
  }
}

void StopAll(std::vector<Child>& children) {
  WaitAll(children, 0);
  SignalAll(children, SIGTERM);
  WaitAll(children, 3);
  SignalAll(children, SIGKILL);
  WaitAll(children, 5);
}

/// Echoes and logs what the coordinator printed; returns false at end of file.
bool Forward(Child& coordinator, std::ofstream& log) {
  char buffer[4096];
  const ssize_t n = ::read(coordinator.stdout_pipe, buffer, sizeof buffer);
  if (n <= 0) return false;
  std::cout.write(buffer, n);
  std::cout.flush();
  log.write(buffer, n);
  log.flush();
  return true;
}

}  // namespace

int RunLaunch(const std::string& scenario_path, const std::vector<std::string>& overrides,
              const std::string& out_dir, const std::string& lcm_url) {
  // Everything an agent must be told that only the plant knows: its own C_i B_i.
  const Scenario given = LoadScenario(scenario_path, overrides);
  Scenario resolved = given;
  {
    const std::unique_ptr<Plant> plant = MakePlant(resolved);
    ResolveInputInfluences(resolved, *plant);
    if (resolved.learning.refuse_unstable) {
      const double radius = AnalyzeScenario(resolved, *plant).spectral_radius;
      if (!(radius < 1.0)) {
        throw ScenarioError(given.source + ": learning.eigenvalue: learning diverges (spectral "
                            "radius " + std::to_string(radius) + " >= 1); choose an eigenvalue "
                            "with |λ| < 1 or set learning.refuse_unstable=false");
      }
    }
  }
  std::vector<std::string> agent_overrides = overrides;
  for (int i = 0; i < given.num_axes(); ++i) {
    if (given.axes[i].input_influence || given.axes[i].gain || !resolved.axes[i].input_influence) {
      continue;
    }
    char value[64];
    std::snprintf(value, sizeof value, "%.17g", *resolved.axes[i].input_influence);
    agent_overrides.push_back("axes." + std::to_string(i) + ".input_influence=" + value);
  }

  // udpm needs a multicast route; without one, keep the run inside a private namespace.
  const bool udpm = lcm_url.empty() || lcm_url.rfind("udpm", 0) == 0;
  if (udpm && !InsidePrivateNetworkNamespace() && !HasMulticastRoute()) {
    const std::string why = EnterPrivateNetworkNamespace();
    if (!why.empty()) {
      throw std::runtime_error(
          "dlc launch: this host has no multicast route for LCM (ip route show 224.0.0.0/4 is "
          "empty) and " + why + "; fix: run as root, or add one: sudo ip route add 224.0.0.0/4 "
          "dev lo");
    }
    std::cout << "dlc launch: no multicast route on this host: running inside a private network "
                 "namespace" << std::endl;
  }

  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  for (const char* program : {"plant_server", "axis_agent", "coordinator"}) {
    if (!fs::exists(bin / program)) {
      throw std::runtime_error("dlc launch: " + (bin / program).string() +
                               " not found; build it: cmake --build <build dir> --target " +
                               program);
    }
  }
  const fs::path out = fs::absolute(out_dir);
  const fs::path memory = out / "memory";
  const fs::path logs = out / "logs";
  fs::remove_all(memory);  // a fresh run learns from scratch
  fs::create_directories(memory);
  fs::create_directories(logs);

  auto common = [&](const std::string& program, const std::vector<std::string>& sets) {
    std::vector<std::string> argv = {(bin / program).string(), "--scenario", scenario_path};
    for (const std::string& s : sets) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    if (!lcm_url.empty()) {
      argv.push_back("--lcm-url");
      argv.push_back(lcm_url);
    }
    return argv;
  };

  std::signal(SIGINT, RememberSignal);
  std::signal(SIGTERM, RememberSignal);
  std::vector<Child> children;
  children.reserve(given.num_axes() + 2);
  children.push_back({"plant_server", (logs / "plant_server.log").string()});
  Spawn(children.back(), common("plant_server", overrides), false);
  for (int i = 0; i < given.num_axes(); ++i) {
    const std::string name = "axis_agent" + std::to_string(i);
    children.push_back({name, (logs / (name + ".log")).string()});
    std::vector<std::string> argv = common("axis_agent", agent_overrides);
    argv.insert(argv.end(), {"--axis", std::to_string(i), "--memory", memory.string()});
    Spawn(children.back(), argv, false);
  }
  children.push_back({"coordinator", (logs / "coordinator.log").string()});
  std::vector<std::string> coordinator_argv = common("coordinator", overrides);
  coordinator_argv.insert(coordinator_argv.end(), {"--out", out.string()});
  Spawn(children.back(), coordinator_argv, true);
  const size_t coordinator_index = children.size() - 1;

  std::ofstream coordinator_log(children[coordinator_index].log, std::ios::app);
  bool pipe_open = true;
  int result = -1;
  while (result < 0) {
    if (g_signal != 0) {
      std::cerr << "dlc launch: interrupted; stopping every process\n";
      StopAll(children);
      return 130;
    }
    if (pipe_open) {
      pollfd fd{children[coordinator_index].stdout_pipe, POLLIN, 0};
      if (::poll(&fd, 1, 100) > 0) pipe_open = Forward(children[coordinator_index], coordinator_log);
    } else {
      ::usleep(50000);
    }
    Child* ended = nullptr;
    while (Reap(children, &ended)) {
      Child& coordinator = children[coordinator_index];
      if (ended == &coordinator) {
        while (pipe_open) pipe_open = Forward(coordinator, coordinator_log);
        result = ExitCode(coordinator.status);
        if (result != 0) {
          std::cerr << "dlc launch: coordinator " << Describe(coordinator.status) << "; see "
                    << coordinator.log << ":\n" << Tail(coordinator.log, 5);
        }
        break;
      }
      if (ended->status != 0) {
        std::cerr << "dlc launch: " << ended->name << " " << Describe(ended->status)
                  << "; stopping the others. See " << ended->log << ":\n"
                  << Tail(ended->log, 5);
        StopAll(children);
        return ExitCode(ended->status) != 0 ? ExitCode(ended->status) : 1;
      }
    }
  }
  // The coordinator's STOP ends the others; give them a moment, then make sure.
  WaitAll(children, 3);
  StopAll(children);
  ::close(children[coordinator_index].stdout_pipe);
  if (result == 0) {
    std::cout << "dlc launch: results in " << out.string() << " (errors.csv, history.csv, *.png); "
              << "logs in " << logs.string() << std::endl;
  }
  return result;
}

}  // namespace dlc
