#include "dlc/transport/process_bus.h"

#include <iostream>

namespace dlc {

ProcessBus::ProcessBus(const std::string& url, const std::string& who,
                       std::optional<AuthPolicy> policy) {
  // First, before LCM opens anything: a bad plan fails without a socket to clean up.
  const FaultPlan plan = FaultPlan::FromEnvironment();
  lcm_ = std::make_unique<LcmBus>(url);
  outer_ = lcm_.get();
  if (plan.active()) {
    faulty_ = std::make_unique<FaultyBus>(*lcm_, plan);
    outer_ = faulty_.get();
  }
  if (policy) {
    auth_ = std::make_unique<AuthenticatingBus>(*outer_, std::move(*policy));
    outer_ = auth_.get();
  } else {
    std::cerr << who << ": no --keys: messages are neither signed nor checked, so any host on "
              << "this LCM network can drive the run (dlc keys --out DIR makes a key set)\n";
  }
}

}  // namespace dlc
