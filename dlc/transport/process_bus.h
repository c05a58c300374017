#pragma once

#include <memory>
#include <optional>
#include <string>

#include "dlc/transport/authenticating_bus.h"
#include "dlc/transport/bus.h"
#include "dlc/transport/faulty_bus.h"
#include "dlc/transport/lcm_bus.h"

namespace dlc {

/// The bus a run's process talks on: LCM at `url`, wrapped in a FaultyBus when
/// $DLC_LCM_FAULTS asks for receive faults (FaultPlan::FromEnvironment), so that a test can
/// inject faults into real processes without their cooperation, and in an AuthenticatingBus
/// when the process was given keys (outermost: faults hit the wire, before the checks).
class ProcessBus {
 public:
  /// Throws std::invalid_argument for a bad $DLC_LCM_FAULTS and std::runtime_error when LCM
  /// cannot start at `url` (both one line naming the problem and the fix). Without `policy`
  /// says once, on stderr as `who`, that nothing is authenticated.
  ProcessBus(const std::string& url, const std::string& who,
             std::optional<AuthPolicy> policy);

  /// The outermost bus (authenticating, else faulty, else LCM): the one to publish and
  /// subscribe on. Valid while this ProcessBus lives.
  Bus& bus() { return *outer_; }
  /// The same, read-only (its counters).
  const Bus& bus() const { return *outer_; }

 private:
  std::unique_ptr<LcmBus> lcm_;
  std::unique_ptr<FaultyBus> faulty_;       // declared after lcm_: destroyed first
  std::unique_ptr<AuthenticatingBus> auth_;  // and this before both
  Bus* outer_ = nullptr;
};

}  // namespace dlc
