#include "cli/launch_command.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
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
#include "protocol/session.h"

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
/// Forks and execs `argv` with its output in child.log (stdout piped back if `pipe_stdout`).
/// With `ahead`, the program runs ahead of every normal process: the lowest real-time priority
/// (SCHED_FIFO 1), set before exec so that every thread it starts inherits it (needs root).
void Spawn(Child& child, const std::vector<std::string>& argv, bool pipe_stdout,
           bool ahead = false) {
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
    if (ahead) {
      sched_param realtime{};
      realtime.sched_priority = 1;
      ::sched_setscheduler(0, SCHED_FIFO, &realtime);  // the parent checks that it took
    }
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

/// Reaps one ended child of `children` (only those: the recorder is waited for separately).
bool Reap(std::vector<Child>& children, Child** ended) {
  for (Child& c : children) {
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

/// `program` as found on PATH, or empty.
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

/// The UDP port an udpm URL receives on ("udpm://239.255.76.67:7667?ttl=0" -> 7667); an empty
/// URL means LCM's default (LCM_DEFAULT_URL, else udpm://239.255.76.67:7667). -1 if not udpm.
int UdpmPort(const std::string& lcm_url) {
  std::string url = lcm_url;
  if (url.empty()) {
    const char* from_env = std::getenv("LCM_DEFAULT_URL");
    url = from_env != nullptr && *from_env != '\0' ? from_env : "udpm://239.255.76.67:7667";
  }
  if (url.rfind("udpm://", 0) != 0) return -1;
  const std::string address = url.substr(7, url.find('?') == std::string::npos
                                                  ? std::string::npos
                                                  : url.find('?') - 7);
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos) return 7667;
  return std::atoi(address.c_str() + colon + 1);
}

/// True when process `pid` owns a UDP socket bound to local `port`: for lcm-logger on udpm, its
/// receive socket, which LCM creates when it subscribes. From then on every message sent to the
/// group is queued for it, so the run may start.
bool OwnsUdpSocketOnPort(pid_t pid, int port) {
  std::vector<std::string> inodes;
  std::error_code error;
  for (const fs::directory_entry& fd :
       fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", error)) {
    const std::string target = fs::read_symlink(fd.path(), error).string();
    if (!error && target.rfind("socket:[", 0) == 0) {
      inodes.push_back(target.substr(8, target.size() - 9));
    }
  }
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream sockets(table);
    std::string line;
    std::getline(sockets, line);  // header
    while (std::getline(sockets, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      if (!(fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >>
            timeout >> inode)) {
        continue;
      }
      const size_t colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      if (std::stoi(local.substr(colon + 1), nullptr, 16) != port) continue;
      for (const std::string& ours : inodes) {
        if (ours == inode) return true;
      }
    }
  }
  return false;
}

/// Starts lcm-logger recording every channel of `lcm_url` to `log_file` and waits (at most 10 s)
/// until it is subscribed, so that it sees the run's first message.
void StartRecorder(Child& recorder, const std::string& lcm_url, const fs::path& log_file) {
  const std::string logger = FindOnPath("lcm-logger");
  if (logger.empty()) {
    throw std::runtime_error("dlc launch: --lcm-log needs lcm-logger, which is not on PATH; "
                             "install it: apt-get install liblcm-bin");
  }
  std::error_code error;
  fs::create_directories(log_file.parent_path(), error);
  if (error) {
    throw std::runtime_error("dlc launch: --lcm-log " + log_file.string() + ": cannot create " +
                             log_file.parent_path().string() + " (" + error.message() +
                             "); choose a writable path");
  }
  std::vector<std::string> argv = {logger, "--force"};
  if (!lcm_url.empty()) argv.push_back("--lcm-url=" + lcm_url);
  argv.push_back(log_file.string());
  Spawn(recorder, argv, false, /*ahead=*/true);
  // lcm-logger 1.3.1 keeps LCM's default subscription queue (30 messages) and LCM drops, silently,
  // what arrives while the queue is full: on a busy host the lock-step burst outruns it. Running
  // it ahead keeps it complete (measured with two CPU hogs on 2 cores: nice -10 lost messages
  // in 3 of 10 runs, SCHED_FIFO in none of 12).
  if (::sched_getscheduler(recorder.pid) != SCHED_FIFO) {
    std::cerr << "dlc launch: cannot run lcm-logger at real-time priority; on a busy host it may "
                 "miss messages. Fix: run as root" << std::endl;
  }

  const int port = UdpmPort(lcm_url);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (port >= 0 && !OwnsUdpSocketOnPort(recorder.pid, port)) {
    int status = 0;
    if (::waitpid(recorder.pid, &status, WNOHANG) == recorder.pid) {
      recorder.running = false;
      throw std::runtime_error("dlc launch: lcm-logger " + Describe(status) + " before it was "
                               "ready; see " + recorder.log + ":\n" + Tail(recorder.log, 5));
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(recorder.pid, SIGKILL);
      ::waitpid(recorder.pid, &status, 0);
      recorder.running = false;
      throw std::runtime_error("dlc launch: lcm-logger did not subscribe to UDP port " +
                               std::to_string(port) + " within 10 s; see " + recorder.log);
    }
    ::usleep(10000);
  }
}

/// Stops lcm-logger the way a user does (SIGINT: it writes what it holds and closes the log),
/// after every dlc process has ended. Returns false, saying why, if it did not end cleanly.
bool StopRecorder(std::vector<Child>& recorder) {
  if (recorder.empty()) return true;
  Child& logger = recorder.front();
  if (logger.running) {
    ::kill(logger.pid, SIGINT);
    WaitAll(recorder, 5);
    StopAll(recorder);
  }
  if (WIFEXITED(logger.status) && WEXITSTATUS(logger.status) == 0) return true;
  std::cerr << "dlc launch: lcm-logger " << Describe(logger.status) << "; the LCM log may be "
            << "incomplete. See " << logger.log << ":\n" << Tail(logger.log, 5);
  return false;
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

int RunLaunch(const LaunchOptions& options) {
  const std::string& scenario_path = options.scenario_path;
  const std::vector<std::string>& overrides = options.overrides;
  const std::string& lcm_url = options.lcm_url;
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
  const fs::path out = fs::absolute(options.out_dir);
  const fs::path memory = out / "memory";
  const fs::path logs = out / "logs";
  fs::remove_all(memory);  // a fresh run learns from scratch
  fs::create_directories(memory);
  fs::create_directories(logs);

  // The run's session, given to every process up front: nothing of another session, not even a
  // message heard before the coordinator's first START, can open the run.
  const std::string session = std::to_string(NewSessionId());
  auto common = [&](const std::string& program, const std::vector<std::string>& sets) {
    std::vector<std::string> argv = {(bin / program).string(), "--scenario", scenario_path,
                                     "--session", session};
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
  // The recorder first, subscribed before any dlc process publishes; it is stopped last.
  std::vector<Child> recorder;
  const fs::path lcm_log =
      options.lcm_log.empty() ? fs::path() : fs::absolute(options.lcm_log).lexically_normal();
  if (!lcm_log.empty()) {
    recorder.push_back({"lcm-logger", (logs / "lcm-logger.log").string()});
    StartRecorder(recorder.front(), lcm_url, lcm_log);
  }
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
      StopRecorder(recorder);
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
        StopRecorder(recorder);
        return ExitCode(ended->status) != 0 ? ExitCode(ended->status) : 1;
      }
    }
  }
  // The coordinator's STOP ends the others; give them a moment, then make sure.
  WaitAll(children, 3);
  StopAll(children);
  ::close(children[coordinator_index].stdout_pipe);
  const bool recorded = StopRecorder(recorder);
  if (result == 0) {
    std::cout << "dlc launch: results in " << out.string() << " (errors.csv, history.csv, *.png); "
              << "logs in " << logs.string() << std::endl;
    if (!lcm_log.empty() && recorded) {
      std::cout << "dlc launch: LCM log of every channel in " << lcm_log.string()
                << " (replay: lcm-logplayer " << lcm_log.string() << ")" << std::endl;
    }
  }
  return result == 0 && !recorded ? 1 : result;
}

}  // namespace dlc
