#pragma once

#include <string>

#include "axis_agent/played_agent_mode.h"

namespace dlc {

/// protocol.mode realtime on the agent's side: the plant steps on its clock and holds an input
/// that does not come in time, so OUTPUT(n, k < p) is answered with u(k) at once, nothing
/// recorded and no restart (a missed sample is the plant's to hold); what really happened comes
/// in the history (PlayedAgentMode). OUTPUT(n - 1, k) (a plant killed after this agent learned
/// from its history, before every agent had, plays n - 1 again) is answered with the input the
/// saved report says was applied, so that the other agents get one really applied.
class RealtimeAgentMode final : public PlayedAgentMode {
 public:
  RealtimeAgentMode(AgentCore& core, Duration peer_timeout)
      : PlayedAgentMode(core), peer_timeout_(peer_timeout) {}

  void OnStart(int) override {}
  bool AnswersOutputsOf(int rep) const override { return core().Replays(rep); }
  void OnOutput(const axis_output_t& message) override;
  Duration plant_timeout() const override { return peer_timeout_; }
  std::string PlantChannels() const override;

 private:
  Duration peer_timeout_;
};

}  // namespace dlc
