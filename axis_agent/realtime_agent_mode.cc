#include "axis_agent/realtime_agent_mode.h"

#include "dlc/protocol/channels.h"

namespace dlc {

void RealtimeAgentMode::OnOutput(const axis_output_t& message) {
  const int k = message.step;
  if (k >= core().steps()) return;  // y(p) asks for no input: the history acknowledges it
  const bool replayed = message.rep < core().next();
  core().SendInput(message.rep, k,
                  replayed ? core().SavedReport(message.rep)->input(k) : core().learner().Input(k),
                  false,
                  message.nonce);
}

std::string RealtimeAgentMode::PlantChannels() const {
  return AxisOutputChannel(core().axis()) + " or " + AxisHistoryChannel(core().axis());
}

}  // namespace dlc
