#include "fuzz/fuzz_run.h"

#include <array>
#include <memory>
#include <optional>

#include "dlc/study/study.h"
#include "dlc/plants/plant.h"
#include "dlc/protocol/channels.h"

namespace dlc {
namespace fuzz {

FuzzConfig FuzzConfig::Of(std::uint8_t byte) {
  FuzzConfig config;
  config.variant = byte & 3;
  config.session_given = (byte & 4) != 0;
  config.axis = (byte >> 3) & 1;
  return config;
}

std::uint8_t FuzzConfig::byte() const {
  return static_cast<std::uint8_t>(variant | (session_given ? 4 : 0) | (axis << 3));
}

namespace {

Scenario LoadFuzzScenario(int variant) {
  static const char* const kModes[kFuzzVariants] = {"lockstep", "realtime", "batch", "batch"};
  Scenario scenario = LoadScenario(
      DLC_SOURCE_DIR "/scenarios/example1.yaml",
      {"plant.coupling=5", "duration=0.1", "repetitions=3", "plots.repetitions=[1]",
       std::string("protocol.mode=") + kModes[variant],
       variant == 3 ? "protocol.time_scale=0" : "protocol.time_scale=1"});
  ResolveInputInfluences(scenario, *MakePlant(scenario));
  return scenario;
}

}  // namespace

const Scenario& FuzzScenario(int variant) {
  static std::array<std::optional<Scenario>, kFuzzVariants> scenarios;
  std::optional<Scenario>& scenario = scenarios.at(static_cast<std::size_t>(variant));
  if (!scenario) scenario = LoadFuzzScenario(variant);
  return *scenario;
}

std::vector<std::string> PlantChannels(int num_axes) {
  std::vector<std::string> channels = {RepetitionChannel()};
  for (int i = 0; i < num_axes; ++i) {
    channels.push_back(AxisInputChannel(i));
    channels.push_back(AxisTableChannel(i));
  }
  return channels;
}

std::vector<std::string> AgentChannels(int axis) {
  return {RepetitionChannel(), AxisOutputChannel(axis), AxisHistoryChannel(axis)};
}

std::vector<std::string> CoordinatorChannels(int num_axes) {
  std::vector<std::string> channels = {PlantStatusChannel()};
  for (int i = 0; i < num_axes; ++i) channels.push_back(AxisReportChannel(i));
  return channels;
}

}  // namespace fuzz
}  // namespace dlc
