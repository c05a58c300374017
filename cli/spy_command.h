#pragma once

#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

namespace dlc {

/// How `dlc spy` starts lcm-spy: the Java program, its classpath and options, decided before it
/// starts.
struct SpyPlan {
  std::vector<std::string> argv;  ///< java ... lcm.spy.Spy [--lcm-url=URL]
  /// lcm.jar, jchart2d.jar and dlc's types jar, as given to java and in $CLASSPATH (where
  /// lcm-spy looks for the types it decodes with).
  std::string classpath;
  /// $JDK_JAVA_OPTIONS: -XX:+IgnoreUnrecognizedVMOptions, so that a newer JVM starts with the
  /// options LCM's own lcm-spy script gives (-Xincgc is gone since Java 10).
  std::string java_options;
};

/// The Debian packages `dlc spy` needs, for its error lines.
inline constexpr char kSpyPackages[] = "default-jre liblcm-java libjchart2d-java";

/// The plan for LCM at `lcm_url` (empty: LCM's default), with the `dlc` program in `bin`: java
/// from PATH; lcm.jar and jchart2d.jar from /usr/share/java (or /usr/local/share/java); dlc's
/// types jar installed beside the program (bin/../share/java/dlc-lcmtypes.jar) or in its build
/// tree (bin/../lcmtypes.jar). Throws std::runtime_error, one line naming what is missing and the
/// packages (kSpyPackages) or the build target to get it.
SpyPlan PlanSpy(const std::string& lcm_url, const std::filesystem::path& bin);

/// `dlc spy [--lcm-url URL] [--print-classpath]`: starts lcm-spy (PlanSpy()) with this
/// terminal's output and waits for it; SIGINT or SIGTERM to dlc spy is passed on to it, and it
/// is stopped (SIGKILL after 3 s) if it does not end. Returns lcm-spy's exit code, or
/// kExitInterrupted once a signal ended it. With `print_classpath` prints the classpath and
/// starts nothing.
int RunSpy(const std::string& lcm_url, bool print_classpath);

}  // namespace dlc
