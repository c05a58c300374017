#include "axis_agent/agent_mode.h"

#include "axis_agent/batch_agent_mode.h"
#include "axis_agent/lockstep_agent_mode.h"
#include "axis_agent/realtime_agent_mode.h"

namespace dlc {

std::unique_ptr<AgentMode> MakeAgentMode(const ProtocolSpec& protocol, AgentCore& core,
                                         ProtocolClock::duration peer_timeout,
                                         double sample_time) {
  switch (protocol.mode) {
    case ProtocolMode::kRealtime:
      return std::make_unique<RealtimeAgentMode>(core, peer_timeout);
    case ProtocolMode::kBatch:
      return std::make_unique<BatchAgentMode>(core, peer_timeout, sample_time,
                                              protocol.time_scale);
    case ProtocolMode::kLockstep:
      break;
  }
  return std::make_unique<LockstepAgentMode>(core, peer_timeout);
}

}  // namespace dlc
