#include "transport/process_bus.h"

namespace dlc {

ProcessBus::ProcessBus(const std::string& url) {
  // First, before LCM opens anything: a bad plan fails without a socket to clean up.
  const FaultPlan plan = FaultPlan::FromEnvironment();
  lcm_ = std::make_unique<LcmBus>(url);
  if (plan.active()) faulty_ = std::make_unique<FaultyBus>(*lcm_, plan);
}

}  // namespace dlc
