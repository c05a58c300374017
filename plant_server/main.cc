// plant_server --scenario S [--set key=value]... [--lcm-url URL] [--peer-timeout SECONDS]
//
// Owns the coupled dynamics of a scenario's plant and runs it in lock-step with the axis agents
// (see plant_endpoint.h for the protocol); exits when the coordinator sends STOP.
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/scenario.h"
#include "plant_server/plant.h"
#include "plant_server/plant_endpoint.h"
#include "transport/channels.h"
#include "transport/endpoint_driver.h"
#include "transport/lcm_node.h"
#include "transport/process_main.h"

namespace dlc {
namespace {

class LcmPlantOutbox final : public PlantEndpoint::Outbox {
 public:
  explicit LcmPlantOutbox(LcmNode& node, int num_axes) : node_(node) {
    for (int i = 0; i < num_axes; ++i) output_channels_.push_back(AxisOutputChannel(i));
  }
  void SendOutput(int axis, const axis_output_t& message) override {
    PublishStamped(node_, output_channels_[axis], message);
  }
  void SendStatus(const plant_status_t& message) override {
    PublishStamped(node_, PlantStatusChannel(), message);
  }

 private:
  LcmNode& node_;
  std::vector<std::string> output_channels_;
};

int Main(int argc, char** argv) {
  CLI::App app{"dlc plant_server: the plant of a dlc run, over LCM"};
  ProcessOptions common;
  common.AddTo(app);
  double retransmit_ms = 20.0;
  app.add_option("--retransmit-ms", retransmit_ms, "ms before a late axis's output is sent again")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  return RunReportingErrors("plant_server", [&] {
    const Scenario scenario = LoadScenario(common.scenario_path, common.overrides);
    std::unique_ptr<Plant> plant = MakePlant(scenario);
    const int num_axes = plant->num_axes();

    LcmNode node(common.lcm_url);
    LcmPlantOutbox outbox(node, num_axes);
    PlantEndpoint::Options options;
    options.retransmit_interval = std::chrono::duration_cast<ProtocolClock::duration>(
        std::chrono::duration<double, std::milli>(retransmit_ms));
    options.peer_timeout = common.peer_timeout();
    options.session = common.session;
    options.repetition_channel = RepetitionChannel();
    for (int i = 0; i < num_axes; ++i) options.input_channels.push_back(AxisInputChannel(i));

    EndpointDriver<PlantEndpoint> driver(node);
    driver.Subscribe<repetition_t>(
        RepetitionChannel(),
        [](PlantEndpoint& e, const repetition_t& m, ProtocolClock::time_point now) {
          e.OnRepetition(m, now);
        });
    for (int i = 0; i < num_axes; ++i) {
      driver.Subscribe<axis_input_t>(
          AxisInputChannel(i),
          [i](PlantEndpoint& e, const axis_input_t& m, ProtocolClock::time_point now) {
            e.OnInput(i, m, now);
          });
    }
    PlantEndpoint endpoint(std::move(plant), outbox, options, ProtocolClock::now());
    driver.Attach(&endpoint);
    std::cerr << "plant_server: " << scenario.name << ", " << num_axes << " axes, p = "
              << scenario.steps() << ", LCM " << node.url() << '\n';
    const bool interrupted = driver.Run();
    return ReportEndOfRun("plant_server", node, endpoint.Summary(), interrupted,
                          endpoint.failure());
  });
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) { return dlc::Main(argc, argv); }
