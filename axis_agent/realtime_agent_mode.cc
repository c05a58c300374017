#include "axis_agent/realtime_agent_mode.h"

#include "dlc/protocol/channels.h"

namespace dlc {

void RealtimeAgentMode::OnOutput(const axis_output_t& message) {
  const int k = message.step;
  if (k >= core_.steps()) return;  // y(p) asks for no input: the history acknowledges it
  const bool replayed = message.rep < core_.next();
  core_.SendInput(message.rep, k,
                  replayed ? core_.last_report()->input(k) : core_.learner().Input(k), false,
                  message.nonce);
}

std::string RealtimeAgentMode::PlantChannels() const {
  return AxisOutputChannel(core_.axis()) + " or " + AxisHistoryChannel(core_.axis());
}

}  // namespace dlc
