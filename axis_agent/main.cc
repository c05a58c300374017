// axis_agent --config axisI.yaml [--lcm-url URL] [--memory DIR] [--peer-timeout SECONDS]
// axis_agent --scenario S --axis I [--set key=value]... [...]
//
// One axis's learning controller as a process. It knows only its own axis (its trajectory, its
// learning law, its own C_i B_i: the file `dlc split` writes for it, AxisConfig) and subscribes
// to exactly AXIS<I>_OUTPUT and DLC_REPETITION.
// With --memory it saves what it learned after every repetition and resumes from it when
// started again (its state machine: docs/architecture.md#the-agents-state-machine).
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "axis_agent/agent_endpoint.h"
#include "dlc/learning/agent_store.h"
#include "dlc/learning/axis_learner.h"
#include "dlc/storage/folder_lock.h"
#include "dlc/scenario/learning_rules.h"
#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"
#include "dlc/scenario/trajectory_note.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/wiring.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/process_bus.h"
#include "dlc/app/process_main.h"

namespace dlc {
namespace {

int Main(int argc, char** argv) {
  KeepFreedMemory();
  CLI::App app{"dlc axis_agent: one axis's learning controller, over LCM"};
  ConfigureCommandLine(app, "axis_agent");
  ProcessOptions common;
  common.AddTo(app);
  std::string memory_dir;
  int axis = -1;
  app.add_option("--axis", axis, "this agent's axis, from 0 (with --scenario; a --config file "
                 "names its own)")
      ->default_str("")  // no default to show
      ->check(NonNegativeNumber());
  app.add_option("--memory", memory_dir, "folder for the learning memory (resume on restart)");
  if (const std::optional<int> exit_code = ParseCommandLine(app, argc, argv)) return *exit_code;
  if (const std::string missing = common.MissingInput("axis_agent"); !missing.empty()) {
    return ReportError("axis_agent", missing, kExitBadUsage);
  }

  return RunReportingErrors("axis_agent", [&] {
    AxisConfig config;
    std::string prefix = "axis_spec";
    if (!common.config_path.empty()) {
      config = LoadAxisConfig(common.config_path);
      if (axis >= 0 && axis != config.axis) {
        return ReportError("axis_agent", "--axis " + std::to_string(axis) + " but " +
                                             common.config_path + " is axis " +
                                             std::to_string(config.axis) + "'s file; drop --axis",
                           kExitBadUsage);
      }
    } else {
      const Scenario scenario = LoadScenario(common.scenario_path, common.overrides);
      const std::string axes =
          "the scenario has axes 0.." + std::to_string(scenario.num_axes() - 1);
      if (axis < 0) {
        return ReportError("axis_agent", "--axis is required with --scenario: which axis this "
                                         "agent runs (" + axes + "); a --config file of dlc "
                                         "split names its own (see axis_agent --help)",
                           kExitBadUsage);
      }
      if (axis >= scenario.num_axes()) {
        return ReportError("axis_agent", "--axis " + std::to_string(axis) + ": " + axes,
                           kExitBadUsage);
      }
      config = AxisConfigOf(scenario, axis);
      prefix = "axes." + std::to_string(axis);
    }
    axis = config.axis;
    const std::string who = "axis_agent " + std::to_string(axis);
    if (NeedsInputInfluence(AxisRule(config.learning, config.spec)) && !config.spec.gain &&
        !config.spec.input_influence && !config.spec.identify_input_influence) {
      return ReportError(who, prefix + ".input_influence not given; dlc split writes it, or run "
                                       "dlc analyze to see it (then --set " + prefix +
                                       ".input_influence=VALUE), or let the agent find it (--set " +
                                       prefix + ".input_influence=identify)",
                         kExitBadUsage);
    }
    const std::string note = SparseTableNote(config.spec.trajectory, prefix + ".trajectory_csv",
                                             config.sample_time, config.steps());
    if (!note.empty()) std::cerr << who << ": note: " << note << '\n';
    AxisLearner learner = MakeAxisLearner(config);
    // One agent per folder and axis (two would overwrite each other's memory), and a folder
    // that cannot be written found before the plant runs repetition 1.
    std::optional<FolderLock> memory_lock;
    std::optional<AgentStore> store;
    if (!memory_dir.empty()) {
      memory_lock.emplace(memory_dir, "axis" + std::to_string(axis) + ".lock", "--memory");
      store.emplace(memory_dir, axis);
    }

    ProcessBus process_bus(common.lcm_url, who, common.KeysFor(Role::Axis(axis), 0));
    Bus& bus = process_bus.bus();
    BusAgentOutbox outbox(bus, axis);
    AgentEndpoint::Options options;
    options.peer_timeout = common.peer_timeout();
    options.session = common.session;
    options.sample_time = config.sample_time;
    options.protocol = config.protocol;
    options.note = [&who](const std::string& note) { std::cerr << who << ": " << note << '\n'; };

    EndpointDriver<AgentEndpoint> driver(bus);
    WireAgent(driver, axis);
    NameSecondCoordinator(bus, who);
    AgentEndpoint endpoint(std::move(learner), config.learning.output, outbox,
                           store ? &*store : nullptr, options, bus.Now());
    driver.Attach(&endpoint);
    std::cerr << who << ": " << config.name << ", p = " << config.steps() << ", T = "
              << config.sample_time << " s"
              << ", next repetition " << endpoint.learner().next_repetition()
              << (memory_dir.empty() ? std::string(", no --memory") : ", memory " + memory_dir)
              << ", LCM " << bus.url() << '\n';
    if (!endpoint.resume_note().empty()) {
      std::cerr << who << ": " << endpoint.resume_note() << '\n';
    }
    if (const std::string refusing = endpoint.RefusingNote(); !refusing.empty()) {
      std::cerr << refusing << '\n';
    }
    if (const std::string identification = endpoint.IdentificationSummary();
        !identification.empty()) {
      std::cerr << who << ": " << identification << '\n';
    }
    const bool interrupted = driver.Run();
    if (endpoint.failure().empty() && !endpoint.diverged().empty()) {
      std::cerr << who << ": stopped at " << endpoint.diverged() << '\n';
    }
    return ReportEndOfRun(who, bus, endpoint.Summary(), interrupted, endpoint.failure());
  });
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) { return dlc::Main(argc, argv); }
