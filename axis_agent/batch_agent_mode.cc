#include "axis_agent/batch_agent_mode.h"

#include <chrono>

#include "dlc/protocol/channels.h"

namespace dlc {

BatchAgentMode::BatchAgentMode(AgentCore& core, Duration peer_timeout, double sample_time,
                               double time_scale)
    : PlayedAgentMode(core),
      plant_timeout_(peer_timeout +
                     std::chrono::duration_cast<Duration>(std::chrono::duration<double>(
                         core.steps() * sample_time * time_scale))) {}

void BatchAgentMode::OnStart(int rep) {
  if (rep == core_.next()) {
    core_.SendTable(rep, core_.learner().memory().input);
  } else if (core_.Replays(rep)) {
    // A plant restarted after we learned from its history, before every agent had: it plays
    // the repetition again, with the table it played (our saved report's input).
    core_.SendTable(rep, core_.last_report()->input);
  }
}

void BatchAgentMode::OnOutput(const axis_output_t&) {
  ++core_.ignored().out_of_range;  // a batch plant sends no per-sample outputs
}

std::string BatchAgentMode::PlantChannels() const { return AxisHistoryChannel(core_.axis()); }

}  // namespace dlc
