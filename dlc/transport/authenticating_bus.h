#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "dlc/transport/bus.h"
#include "dlc/transport/message_auth.h"
#include "dlc/transport/wrapping_bus.h"

namespace dlc {

/// Who may write one channel, and the key its messages are tagged and checked with.
struct ChannelAuthority {
  std::int32_t writer = 0;  ///< the one signer whose messages the channel accepts
  ChannelKey key;  ///< how its messages are tagged and checked
};

/// What one process may write and can check: built from its key file (dlc/protocol/key_set.h).
/// A channel missing here can be neither published nor subscribed.
struct AuthPolicy {
  std::int64_t key_set = 0;  ///< non-zero
  std::int32_t self = 0;     ///< this process's signer id
  std::map<std::string, ChannelAuthority> channels;  ///< by channel name
};

/// A bus that signs everything it publishes and hands its subscribers only messages that are
/// signed in this key set, by the channel's writer, untampered, fresh and newer than the last
/// one accepted from their writer. The rest is counted by reason (AuthRejections) and dropped
/// before anything decodes it. The timers and the loop are the wrapped bus's; the signed
/// timestamps are wall time (`clock`).
///
/// Freshness: every message carries its writer's wall clock at sending (auth_t.counter), and
/// is accepted only within kClockWindow of this host's clock. So a recording of an older run
/// played back is refused (`outside the clock window`), however long ago this receiver
/// started and whatever session it follows; so is a writer whose clock is off by more than the
/// window (the failure line says by how much: RejectionHint).
///
/// Replay within the window: a writer process draws a random instance id at start, and each
/// message's timestamp must exceed the last accepted from that instance on its channel. A
/// restarted writer is a new instance; two processes writing one channel with one key (two
/// coordinators) are two instances, each accepted in its own order, so that the protocol (the
/// session) tells them apart instead of one blocking the other. A reordered message is
/// refused like a replay: the protocol treats it as lost and asks again.
///
/// Precondition: as WrappingBus's.
class AuthenticatingBus final : public WrappingBus {
 public:
  /// Wall time in nanoseconds since the epoch.
  using WallClock = std::function<std::int64_t()>;
  /// How far a message's timestamp may be from this host's clock, either way: the clocks of
  /// one deployment's hosts must agree to within it (NTP does to milliseconds), and a
  /// recording played back is refused once it is this old.
  static constexpr std::chrono::seconds kClockWindow{10};

  /// Throws std::invalid_argument for a zero key set. `clock` stamps and checks (tests set it).
  AuthenticatingBus(Bus& inner, AuthPolicy policy, WallClock clock = SystemWallClockNanos);

  const AuthRejections* auth_rejections() const override { return &rejections_; }

  /// What this process may write and can check.
  const AuthPolicy& policy() const { return policy_; }
  /// This process's random writer id (auth_t.instance), drawn at construction.
  std::int64_t instance() const { return instance_; }
  /// Messages published (signed) so far.
  long signed_count() const { return signed_; }
  /// Messages received and accepted (handed to the subscribers) so far.
  long accepted_count() const { return accepted_; }

  /// The system's wall clock in nanoseconds since the epoch: the default `clock`.
  static std::int64_t SystemWallClockNanos();

 private:
  /// Throws std::logic_error when this process may not write `channel`.
  bool DoPublish(const std::string& channel, const void* data, std::size_t size) override;
  /// Throws std::invalid_argument when the policy has no key for `channel`.
  void DoSubscribe(const std::string& channel, RawHandler handler) override;
  bool Accept(const std::string& channel, const ChannelAuthority& authority,
              const std::uint8_t* data, std::size_t size);

  AuthPolicy policy_;
  WallClock clock_;
  std::int64_t instance_;
  std::int64_t counter_ = 0;  // the last timestamp sent
  // By channel: the handlers (one authentication per message, however many subscribe), and
  // each writer instance's last accepted timestamp, kept while it is inside the window.
  std::map<std::string, std::vector<RawHandler>> handlers_;
  std::map<std::string, std::map<std::int64_t, std::int64_t>> last_accepted_;
  std::vector<std::uint8_t> scratch_;
  AuthRejections rejections_;
  long signed_ = 0;
  long accepted_ = 0;
};

/// The end of the line that reports `rejections` when a run failed: what they most likely
/// mean and the fix, naming the clock's skew, the other key set, or the missing --keys.
/// Precondition: rejections.total() > 0.
std::string RejectionHint(const AuthRejections& rejections);

}  // namespace dlc
