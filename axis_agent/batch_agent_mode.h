#pragma once

#include <string>

#include "axis_agent/played_agent_mode.h"

namespace dlc {

/// protocol.mode batch on the agent's side: START(n) is answered with AXIS<i>_TABLE(n),
/// u(0..p-1), at every repeated START until n's history is in (a lost table, or a plant that
/// heard START after it, gets the next one); the plant plays the table and sends the history
/// (PlayedAgentMode). Once n is learned, the report goes at once and the table of n + 1 right
/// after it (the plant keeps it for START(n + 1)); the first START(n + 1) is then not answered,
/// its repetitions are. START(n - 1) (a plant killed after this agent learned from its history,
/// before every agent had, plays n - 1 again) is answered with the table it played, the saved
/// report's input, so that every agent gets the same history. A per-sample output is not of
/// this mode (out of range). The plant may be silent for the peer timeout plus the playing,
/// p T time_scale.
class BatchAgentMode final : public PlayedAgentMode {
 public:
  BatchAgentMode(AgentCore& core, Duration peer_timeout, double sample_time, double time_scale);

  void OnStart(int rep) override;
  bool AnswersOutputsOf(int) const override { return false; }
  void OnOutput(const axis_output_t&) override;
  Duration plant_timeout() const override { return plant_timeout_; }
  std::string PlantChannels() const override;

 private:
  void OnLearned(int rep) override;

  Duration plant_timeout_;
  int table_ahead_ = 0;  // the repetition whose table went with the last report (0: none)
};

}  // namespace dlc
