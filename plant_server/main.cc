// plant_server --scenario S [--set key=value]... [--lcm-url URL] [--peer-timeout SECONDS]
//              [--retransmit-ms MS] [--realtime-priority N]
// plant_server --config plant.yaml [...]
//
// Owns the coupled dynamics of a scenario's plant and runs it with the axis agents in the
// scenario's protocol.mode: lock-step, real time on its own clock, or batch (see
// plant_endpoint.h for the protocol); exits when the coordinator sends STOP.
#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"
#include "dlc/common/text_format.h"
#include "dlc/plants/plant.h"
#include "plant_server/plant_endpoint.h"
#include "plant_server/realtime_scheduling.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/protocol/wiring.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/process_bus.h"
#include "dlc/app/process_main.h"

namespace dlc {
namespace {

int Main(int argc, char** argv) {
  KeepFreedMemory();
  CLI::App app{"dlc plant_server: the plant of a dlc run, over LCM"};
  ConfigureCommandLine(app, "plant_server");
  ProcessOptions common;
  common.AddTo(app);
  double retransmit_ms = 20.0;
  app.add_option("--retransmit-ms", retransmit_ms, "ms before a late axis's output is sent again")
      ->check(PositiveNumber());
  int realtime_priority = 0;
  app.add_option("--realtime-priority", realtime_priority,
                 "SCHED_FIFO priority 1..99 and memory locked, for protocol.mode realtime or a "
                 "clocked batch (needs root or CAP_SYS_NICE; says what it got); 0: normal")
      ->check(IntegerRange(0, 99));
  if (const std::optional<int> exit_code = ParseCommandLine(app, argc, argv)) return *exit_code;
  if (const std::string missing = common.MissingInput("plant_server"); !missing.empty()) {
    return ReportError("plant_server", missing, kExitBadUsage);
  }

  return RunReportingErrors("plant_server", [&] {
    // First, before any other thread (the scheduling is per thread, inherited by new ones).
    if (realtime_priority > 0) {
      std::cerr << "plant_server: " << RequestRealtimeScheduling(realtime_priority) << '\n';
    }
    // The plant's file of a dlc split is a whole scenario: the robot knows its own physics and
    // every joint servo's reference.
    const Scenario scenario =
        common.config_path.empty() ? LoadScenario(common.scenario_path, common.overrides)
                                   : LoadPlantConfig(common.config_path);
    std::unique_ptr<Plant> plant = MakePlant(scenario);
    const int num_axes = plant->num_axes();

    ProcessBus process_bus(common.lcm_url, "plant_server", common.KeysFor(Role::Plant(), num_axes));
    Bus& bus = process_bus.bus();
    BusPlantOutbox outbox(bus, num_axes);
    PlantEndpoint::Options options;
    options.retransmit_interval = std::chrono::duration_cast<ProtocolClock::duration>(
        std::chrono::duration<double, std::milli>(retransmit_ms));
    options.peer_timeout = common.peer_timeout();
    options.session = common.session;
    options.mode = scenario.protocol.mode;
    options.time_scale = scenario.protocol.time_scale;

    EndpointDriver<PlantEndpoint> driver(bus);
    WirePlant(driver, num_axes);
    NameSecondCoordinator(bus, "plant_server");
    PlantEndpoint endpoint(std::move(plant), outbox, options, bus.Now());
    driver.Attach(&endpoint);
    std::cerr << "plant_server: " << scenario.name << ", " << num_axes << " axes, p = "
              << scenario.steps() << ", T = " << scenario.sample_time << " s, "
              << ToString(scenario.protocol.mode)
              << (scenario.protocol.clocked()
                      ? " on a clock of period T x " + FormatShortest(scenario.protocol.time_scale)
                      : std::string())
              << ", LCM " << bus.url() << '\n';
    const bool interrupted = driver.Run();
    return ReportEndOfRun("plant_server", bus, endpoint.Summary(), interrupted,
                          endpoint.failure());
  });
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) { return dlc::Main(argc, argv); }
