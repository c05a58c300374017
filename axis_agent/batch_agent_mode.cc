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
  if (rep == core().next()) {
    if (table_ahead_ == rep) {
      // Sent with the report (OnLearned): the plant holds it. Only a repeated START, the
      // coordinator's heartbeat, means it may have been lost.
      table_ahead_ = 0;
      return;
    }
    core().SendTable(rep, core().learner().memory().input);
  } else if (core().Replays(rep)) {
    // A plant restarted after we learned from its history, before every agent had (n - 1), or
    // a coordinator resumed from a journal a power cut shortened (n - 2): the repetition is
    // played again, with the table it played (our saved report's input).
    core().SendTable(rep, core().SavedReport(rep)->input);
  }
}

void BatchAgentMode::OnLearned(int rep) {
  // The report first, on the critical path (the coordinator starts the next repetition once
  // every report is in), then the next table, so that the plant plays that repetition as soon
  // as its START comes.
  core().SendReport(rep);
  core().SendTable(rep + 1, core().learner().memory().input);
  table_ahead_ = rep + 1;
}

void BatchAgentMode::OnOutput(const axis_output_t&) {
  ++core().ignored().out_of_range;  // a batch plant sends no per-sample outputs
}

std::string BatchAgentMode::PlantChannels() const { return AxisHistoryChannel(core().axis()); }

}  // namespace dlc
