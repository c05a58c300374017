#pragma once

// What the LCM benchmarks share: the bare ping-pong measurement loop, timed `dlc launch` runs,
// LCM's tcpq relay, a log-log fit, and a main() that first moves the process into a private
// network namespace. Header-only: every bench/*_bench.cc is
// its own program (bench/CMakeLists.txt).

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "dlc/transport/ping_pong.h"
#include "dlc/transport/private_netns.h"

namespace dlc {
namespace bench {

/// Totals over a benchmark's iterations of MeasureLcmPingPong.
struct PingPongTotals {
  long round_trips = 0;
  long retransmissions = 0;
  double seconds = 0;
  double round_trips_per_second() const { return round_trips / seconds; }
};

/// The body of a ping-pong benchmark with manual time: each iteration measures
/// state.range(0) round trips. Sets the counters round_trips_per_s and us_per_round_trip.
/// `url`: the LCM provider every process opens (default: udpm on loopback); `echoes`: the
/// processes that answer each round (PingPongOptions::echoes).
inline PingPongTotals RunPingPong(benchmark::State& state,
                                  const std::string& url = PingPongOptions().url, int echoes = 1) {
  PingPongOptions options;
  options.url = url;
  options.echoes = echoes;
  options.round_trips = static_cast<int>(state.range(0));
  PingPongTotals totals;
  for (auto _ : state) {
    const PingPongResult result = MeasureLcmPingPong(options);
    state.SetIterationTime(result.seconds);
    totals.round_trips += result.round_trips;
    totals.retransmissions += result.retransmissions;
    totals.seconds += result.seconds;
  }
  state.counters["round_trips_per_s"] = totals.round_trips_per_second();
  state.counters["us_per_round_trip"] = 1e6 * totals.seconds / totals.round_trips;
  return totals;
}

/// What one timed `dlc launch` did between the coordinator's first and last progress lines (so
/// that process start-up and the first repetition are not counted).
struct LaunchTiming {
  int repetitions = 0;  ///< timed: all but the first
  long samples = 0;     ///< timed repetitions x (p + 1)
  double seconds = 0;
  /// CPU time (user + system) of every process of the run, start-up and first repetition
  /// included: dlc launch and all it started (getrusage of the reaped children).
  double cpu_seconds = 0;
};

/// CPU time (user + system) of this process's reaped children so far.
inline double ChildrenCpuSeconds() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

/// Runs `dlc launch SCENARIO` (the dlc beside this program; `scenario` is the file and its
/// --set options) over its 1 s maneuver at T = 1/steps with `repetitions`, no plots, plus
/// `extra` (e.g. " --set protocol.mode=batch", " --lcm-url mpudpm://..."), its results and the
/// agents' memory in `out_dir` (default: a folder in the temporary directory), and times its
/// progress lines. Throws std::runtime_error with the transcript when it fails.
/// Precondition: the scenario's duration is 1 s; repetitions >= 2.
inline LaunchTiming TimeLaunchOf(const std::string& scenario, int repetitions, int steps,
                                 const std::string& extra = "",
                                 std::filesystem::path out_dir = {}) {
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const fs::path out =
      out_dir.empty() ? fs::temp_directory_path() / "dlc_launch_bench" : out_dir;
  const std::string command =
      (bin / "dlc").string() + " launch " + scenario + " --set sample_time=" +
      std::to_string(1.0 / steps) + " --set repetitions=" + std::to_string(repetitions) +
      " --no-plots" + extra + " --out " + out.string() + " 2>&1";
  const double cpu_before = ChildrenCpuSeconds();
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + command);
  std::vector<Clock::time_point> progress;
  char line[4096];
  std::string transcript;
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    transcript += line;
    if (std::string(line).rfind("rep ", 0) == 0) progress.push_back(Clock::now());
  }
  const int status = ::pclose(pipe);
  const double cpu_seconds = ChildrenCpuSeconds() - cpu_before;
  fs::remove_all(out);
  if (status != 0 || static_cast<int>(progress.size()) != repetitions || repetitions < 2) {
    throw std::runtime_error("dlc launch failed:\n" + transcript);
  }
  LaunchTiming timing;
  timing.repetitions = repetitions - 1;
  timing.samples = static_cast<long>(repetitions - 1) * (steps + 1);
  timing.seconds = std::chrono::duration<double>(progress.back() - progress.front()).count();
  timing.cpu_seconds = cpu_seconds;
  return timing;
}

/// TimeLaunchOf() for Example 1 with a = 5.
inline LaunchTiming TimeLaunch(int repetitions, int steps, const std::string& extra = "",
                               std::filesystem::path out_dir = {}) {
  return TimeLaunchOf(DLC_SOURCE_DIR "/scenarios/example1.yaml --set plant.coupling=5",
                      repetitions, steps, extra, std::move(out_dir));
}

/// The slope of the least-squares line through (log x, log y): the exponent b of y ≈ a x^b.
/// Precondition: x and y of equal size >= 2, all positive, not all x equal.
inline double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// LCM's TCP relay for tcpq:// (LCM 1.3.1 ships it in Java only: lcm.lcm.TCPService in
/// liblcm-java's lcm.jar), started on 127.0.0.1:`port` for as long as this object lives.
class TcpqRelay {
 public:
  /// Starts `java -cp JAR lcm.lcm.TCPService PORT` and waits (up to 20 s) until it accepts
  /// connections. available() is false, and nothing runs, without java or the jar.
  explicit TcpqRelay(int port, const std::string& jar = "/usr/share/java/lcm.jar")
      : port_(port) {
    if (::access(jar.c_str(), R_OK) != 0 || std::system("command -v java > /dev/null") != 0) {
      return;
    }
    pid_ = ::fork();
    if (pid_ == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, STDOUT_FILENO);  // it prints its traffic once a second
      const std::string port_text = std::to_string(port);
      ::execlp("java", "java", "-cp", jar.c_str(), "lcm.lcm.TCPService", port_text.c_str(),
               static_cast<char*>(nullptr));
      ::_exit(127);
    }
    for (int attempt = 0; attempt < 200; ++attempt) {
      if (Accepts()) return;
      ::usleep(100000);
    }
    ::kill(pid_, SIGTERM);  // no destructor runs after a constructor throws
    ::waitpid(pid_, nullptr, 0);
    throw std::runtime_error("the tcpq relay (java lcm.lcm.TCPService) does not accept on port " +
                             std::to_string(port));
  }
  ~TcpqRelay() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  TcpqRelay(const TcpqRelay&) = delete;
  TcpqRelay& operator=(const TcpqRelay&) = delete;

  bool available() const { return pid_ > 0; }
  std::string url() const { return "tcpq://127.0.0.1:" + std::to_string(port_); }
  /// CPU time (user + system) the relay has used so far (it is not a reaped child).
  double CpuSeconds() const {
    std::ifstream stat("/proc/" + std::to_string(pid_) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    std::istringstream fields(text.substr(text.rfind(')') + 2));  // after "pid (comm) "
    std::string field;
    double ticks = 0;
    for (int i = 3; i <= 15 && fields >> field; ++i) {
      if (i == 14 || i == 15) ticks += std::stod(field);  // utime, stime
    }
    return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
  }

 private:
  bool Accepts() const {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port_));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool connected =
        ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
    ::close(fd);
    return connected;
  }

  int port_;
  pid_t pid_ = -1;
};

/// main() of an LCM benchmark program: enters a private network namespace unless already
/// inside one (scripts/in_netns), so that its multicast traffic stays in this process tree,
/// then runs the registered benchmarks. Returns the exit code: 1, with one line on stderr
/// starting with `program`, when the namespace cannot be entered or an argument is unknown.
/// Precondition: no thread has started yet (see EnterPrivateNetworkNamespace).
inline int RunBenchmarksInPrivateNetwork(int argc, char** argv, const char* program) {
  if (!InsidePrivateNetworkNamespace()) {
    const std::string error = EnterPrivateNetworkNamespace();
    if (!error.empty()) {
      std::fprintf(stderr, "%s: %s\n", program, error.c_str());
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace bench
}  // namespace dlc
