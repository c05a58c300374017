// libFuzzer harness: the scenario loader (dlc/scenario/scenario.h) fed YAML text, as `dlc simulate`,
// `dlc split` and the three programs read a scenario; lines starting with "#set " (YAML
// comments) are also passed as --set overrides. A loaded scenario is then split into what each
// process reads (dlc/scenario/process_config.h). Bad text must end in an exception that derives from
// std::exception and says what is wrong (the programs report e.what() and exit); anything else,
// a crash, a leak, undefined behaviour or a runaway allocation is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"

namespace {

// LoadScenario reads a file: one per fuzzing process, rewritten for every input.
const std::string& ScratchPath() {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("dlc_scenario_fuzzer_" + std::to_string(::getpid()) + ".yaml"))
                                      .string();
  return path;
}

void RemoveScratch() { std::remove(ScratchPath().c_str()); }

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "scenario_fuzzer: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::atexit(RemoveScratch);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dlc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
  }
  std::ofstream(ScratchPath(), std::ios::binary | std::ios::trunc) << text;
  try {
    const Scenario scenario = LoadScenario(ScratchPath(), overrides);
    if (!(scenario.sample_time > 0.0) || scenario.steps() < 1 || scenario.num_axes() < 1) {
      Finding("LoadScenario accepted a scenario without samples or axes");
    }
    for (int i = 0; i < scenario.num_axes(); ++i) (void)AxisConfigOf(scenario, i);
    (void)CoordinatorConfigOf(scenario, StudyTitle(scenario.name, overrides));
  } catch (const std::exception& e) {
    if (std::string(e.what()).empty()) Finding("an error without a message");
  }
  // The same text as one process's file (role: axis_agent / coordinator, or refused as such).
  try {
    (void)LoadAxisConfig(ScratchPath());
  } catch (const std::exception& e) {
    if (std::string(e.what()).empty()) Finding("an error without a message");
  }
  try {
    (void)LoadCoordinatorConfig(ScratchPath());
  } catch (const std::exception& e) {
    if (std::string(e.what()).empty()) Finding("an error without a message");
  }
  return 0;
}
