#include "cli/spy_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "cli/child_process.h"
#include "dlc/app/command_line.h"

namespace dlc {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_spy_signal = 0;
void RememberSpySignal(int signal) { g_spy_signal = signal; }

// The first of `candidates` that exists, or "".
std::string FirstExisting(const std::vector<fs::path>& candidates) {
  std::error_code error;
  for (const fs::path& candidate : candidates) {
    if (fs::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
  }
  return "";
}

std::string SystemJar(const std::string& name, const std::string& package) {
  const std::string jar =
      FirstExisting({fs::path("/usr/share/java") / name, fs::path("/usr/local/share/java") / name});
  if (jar.empty()) {
    throw std::runtime_error("dlc spy needs " + name + " (from " + package +
                             "), not found in /usr/share/java; install: apt-get install " +
                             kSpyPackages);
  }
  return jar;
}

}  // namespace

SpyPlan PlanSpy(const std::string& lcm_url, const fs::path& bin) {
  const std::string java = FindOnPath("java");
  if (java.empty()) {
    throw std::runtime_error("dlc spy needs java, which is not on PATH; install: apt-get install " +
                             std::string(kSpyPackages));
  }
  const std::string lcm_jar = SystemJar("lcm.jar", "liblcm-java");
  const std::string jchart = SystemJar("jchart2d.jar", "libjchart2d-java");
  const std::string types = FirstExisting({bin / ".." / "share" / "java" / "dlc-lcmtypes.jar",
                                           bin / ".." / "lcmtypes.jar"});
  if (types.empty()) {
    throw std::runtime_error(
        "dlc spy needs dlc's types jar (share/java/dlc-lcmtypes.jar beside " + bin.string() +
        ", or lcmtypes.jar in its build tree), not found: install the dlc package built with a "
        "JDK, or build it: cmake --build <build dir> --target dlc_lcmtypes_jar");
  }
  SpyPlan plan;
  plan.classpath = lcm_jar + ":" + jchart + ":" + types;
  plan.java_options = "-XX:+IgnoreUnrecognizedVMOptions";
  // As LCM's own lcm-spy script starts it (IPv4 for udpm), less its retired -Xincgc.
  plan.argv = {java, "-server", "-Djava.net.preferIPv4Stack=true", "-Xmx128m", "-Xms64m", "-ea",
               "-cp", plan.classpath, "lcm.spy.Spy"};
  if (!lcm_url.empty()) plan.argv.push_back("--lcm-url=" + lcm_url);
  return plan;
}

int RunSpy(const std::string& lcm_url, bool print_classpath) {
  const SpyPlan plan = PlanSpy(lcm_url, fs::read_symlink("/proc/self/exe").parent_path());
  if (print_classpath) {
    std::cout << plan.classpath << std::endl;
    return kExitOk;
  }
  // lcm-spy finds the types it decodes with on $CLASSPATH as well as its own classpath.
  ::setenv("CLASSPATH", plan.classpath.c_str(), 1);
  ::setenv("JDK_JAVA_OPTIONS", plan.java_options.c_str(), 1);
  std::signal(SIGINT, RememberSpySignal);
  std::signal(SIGTERM, RememberSpySignal);
  std::vector<ChildProcess> spy(1);
  spy.front().name = "lcm-spy";  // its log empty: it writes to this terminal
  Spawn(spy.front(), plan.argv, false);
  std::cerr << "dlc spy: lcm-spy (pid " << spy.front().pid << ") on "
            << (lcm_url.empty() ? std::string("LCM's default URL") : lcm_url)
            << " with dlc's types; Ctrl-C ends it" << std::endl;
  ChildProcess* ended = nullptr;
  while (!Reap(spy, &ended)) {
    if (g_spy_signal != 0) {
      ::kill(spy.front().pid, g_spy_signal);  // passed on, as the user meant it
      WaitAll(spy, 3);
      StopAll(spy);
      std::cerr << "dlc spy: interrupted: lcm-spy " << DescribeExitStatus(spy.front().status)
                << std::endl;
      return kExitInterrupted;
    }
    ::usleep(50000);
  }
  return ExitCode(spy.front().status);
}

}  // namespace dlc
