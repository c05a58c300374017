#pragma once

#include <memory>
#include <string>

#include "transport/bus.h"
#include "transport/faulty_bus.h"
#include "transport/lcm_bus.h"

namespace dlc {

/// The bus a run's process talks on: LCM at `url`, wrapped in a FaultyBus when
/// $DLC_LCM_FAULTS asks for receive faults (FaultPlan::FromEnvironment), so that a test can
/// inject faults into real processes without their cooperation.
class ProcessBus {
 public:
  /// Throws std::invalid_argument for a bad $DLC_LCM_FAULTS and std::runtime_error when LCM
  /// cannot start at `url` (both one line naming the problem and the fix).
  explicit ProcessBus(const std::string& url);

  Bus& bus() { return faulty_ ? static_cast<Bus&>(*faulty_) : *lcm_; }
  const Bus& bus() const { return faulty_ ? static_cast<const Bus&>(*faulty_) : *lcm_; }

 private:
  std::unique_ptr<LcmBus> lcm_;
  std::unique_ptr<FaultyBus> faulty_;  // declared after lcm_: destroyed first
};

}  // namespace dlc
