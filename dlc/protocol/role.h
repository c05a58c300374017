#pragma once

#include <cstdint>
#include <string>

namespace dlc {

/// A process's part in a run: the one coordinator, the one plant, or the agent of one axis.
/// Each role writes its own channels (dlc/protocol/channels.h: ChannelRoutes) and, with keys, signs
/// them with its own keys (dlc/protocol/key_set.h).
class Role {
 public:
  /// The run's coordinator.
  static Role Coordinator() { return Role(kCoordinator); }
  /// The plant (plant_server).
  static Role Plant() { return Role(kPlant); }
  /// The agent of axis `axis` (0-based). Precondition: axis >= 0.
  static Role Axis(int axis) { return Role(kAxis0 + axis); }
  /// "coordinator", "plant", "axis0", "axis1", ...; throws std::invalid_argument naming the accepted names.
  static Role Parse(const std::string& name);
  /// The role of auth_t.signer; throws std::invalid_argument for a negative one.
  static Role FromSigner(std::int32_t signer);

  /// auth_t.signer: COORDINATOR 0, PLANT 1, AXIS0 + i.
  std::int32_t signer() const { return signer_; }
  /// True for an axis agent's role.
  bool is_axis() const { return signer_ >= kAxis0; }
  /// Precondition: is_axis().
  int axis() const { return signer_ - kAxis0; }
  /// As Parse() reads it; also the key file's name without ".key".
  std::string name() const;

  /// @{
  /// Compared by signer(): coordinator < plant < axis 0 < axis 1 < ...
  bool operator==(const Role& other) const { return signer_ == other.signer_; }
  bool operator!=(const Role& other) const { return signer_ != other.signer_; }
  bool operator<(const Role& other) const { return signer_ < other.signer_; }
  /// @}

 private:
  // The auth_t constants (lcmtypes/auth_t.lcm); key_set_test checks they agree.
  static constexpr std::int32_t kCoordinator = 0;
  static constexpr std::int32_t kPlant = 1;
  static constexpr std::int32_t kAxis0 = 2;
  explicit Role(std::int32_t signer) : signer_(signer) {}
  std::int32_t signer_;
};

}  // namespace dlc
