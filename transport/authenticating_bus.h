#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "transport/bus.h"
#include "transport/message_auth.h"
#include "transport/wrapping_bus.h"

namespace dlc {

/// Who may write one channel, and the key its messages are tagged and checked with.
struct ChannelAuthority {
  std::int32_t writer = 0;  ///< the one signer whose messages the channel accepts
  ChannelKey key;
};

/// What one process may write and can check: built from its key file (protocol/key_set.h).
/// A channel missing here can be neither published nor subscribed.
struct AuthPolicy {
  std::int64_t key_set = 0;  ///< non-zero
  std::int32_t self = 0;     ///< this process's signer id
  std::map<std::string, ChannelAuthority> channels;
};

/// A bus that signs everything it publishes and hands its subscribers only messages that are
/// signed in this key set, by the channel's writer, untampered and newer than the last one
/// accepted on that channel. The rest is counted by reason (AuthRejections) and dropped before
/// anything decodes it. The clock, timers and the loop are the wrapped bus's.
///
/// Replay: each message's counter must exceed the last accepted on its channel. A sender's
/// counter starts at its start's wall time in nanoseconds and grows by one per message, so a
/// restarted sender is ahead of everything it sent before (unless its clock stepped back by
/// more than the time it was down). A reordered message is refused like a replay: the
/// protocol treats it as lost and asks again.
///
/// Precondition: as WrappingBus's.
class AuthenticatingBus final : public WrappingBus {
 public:
  /// Throws std::invalid_argument for a zero key set.
  AuthenticatingBus(Bus& inner, AuthPolicy policy);

  const AuthRejections* auth_rejections() const override { return &rejections_; }

  const AuthPolicy& policy() const { return policy_; }
  /// Messages published and accepted so far.
  long signed_count() const { return signed_; }
  long accepted_count() const { return accepted_; }

 private:
  /// Throws std::logic_error when this process may not write `channel`.
  bool DoPublish(const std::string& channel, const void* data, std::size_t size) override;
  /// Throws std::invalid_argument when the policy has no key for `channel`.
  void DoSubscribe(const std::string& channel, RawHandler handler) override;
  bool Accept(const std::string& channel, const ChannelAuthority& authority,
              const std::uint8_t* data, std::size_t size);

  AuthPolicy policy_;
  std::int64_t counter_;
  std::map<std::string, std::int64_t> last_accepted_;  // by channel
  std::vector<std::uint8_t> scratch_;
  AuthRejections rejections_;
  long signed_ = 0;
  long accepted_ = 0;
};

}  // namespace dlc
