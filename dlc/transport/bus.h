#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "dlc/transport/wire_bounds.h"

namespace dlc {

/// The clock of every bus: the steady clock for a real one, virtual time for InMemoryBus.
using BusClock = std::chrono::steady_clock;

/// Current wall time in microseconds since the epoch, for the messages' `utime` fields.
inline std::int64_t WallClockMicros() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

/// Faults a FaultyBus injected into what it received (all zero on other buses).
struct InjectedFaults {
  long dropped = 0;     ///< copies never delivered
  long duplicated = 0;  ///< messages delivered (up to) twice
  long delayed = 0;     ///< copies held back
  /// Every fault: dropped + duplicated + delayed.
  long total() const { return dropped + duplicated + delayed; }
};

/// Messages an AuthenticatingBus refused, by reason (dlc/transport/authenticating_bus.h).
struct AuthRejections {
  long malformed = 0;          ///< too short to carry an auth_t trailer
  long unsigned_messages = 0;  ///< no key set: sent by a process without --keys
  long foreign_key_set = 0;    ///< signed in another deployment's key set
  long wrong_writer = 0;       ///< signed by a role that may not write the channel
  long bad_tag = 0;            ///< tampered with, or signed with another key
  long replayed = 0;           ///< counter not newer than its writer's last accepted one
  /// Signed too far from this host's clock: a recording of an older run, or a writer whose
  /// clock is set wrong.
  long outside_window = 0;
  std::map<std::string, long> by_channel;  ///< all reasons, by the channel they arrived on

  // What the failure line names (dlc/transport/authenticating_bus.h, RejectionHint).
  std::int64_t key_set = 0;        ///< this process's
  std::int64_t other_key_set = 0;  ///< the last foreign key set heard
  std::string other_key_set_channel;  ///< the channel it was heard on
  std::int64_t window_ns = 0;      ///< the accepted distance from this host's clock
  /// Of the messages outside the window: the one farthest from this host's clock, as its
  /// writer's clock minus ours [ns] (negative: signed in the past), and its channel.
  std::int64_t worst_skew_ns = 0;
  std::string worst_skew_channel;  ///< the channel of that message

  /// Every refusal: the sum of the reasons' counts.
  long total() const {
    return malformed + unsigned_messages + foreign_key_set + wrong_writer + bad_tag + replayed +
           outside_window;
  }
  /// "none", or e.g. "3 unsigned, 1 bad tag" (the non-zero reasons).
  std::string ToString() const;
  /// The channel most were refused on ("" when none was).
  std::string WorstChannel() const;
};

/// A message bus as the protocol's endpoints see it: publish and subscribe by exact channel
/// name, one-shot timers on the bus's clock, and a loop that runs handlers one at a time.
/// Implementations: LcmBus (LCM on a Boost.Asio loop), InMemoryBus (a seeded lossy network in
/// virtual time, for tests and studies) and FaultyBus (wraps any bus and injects receive
/// faults). Messages are bytes; `Publish<Msg>`/`Subscribe<Msg>` encode and decode lcm-gen types
/// (a message that does not decode is counted and never delivered). Subscribe<Msg> checks the
/// bytes against WireBounds<Msg> (dlc/transport/wire_bounds.h) before the generated decoder runs:
/// the decoder trusts the array counts it reads, so a forged count must never reach it.
///
/// Threading: everything except Stop() must be called from the thread that runs the loop (or
/// before it runs).
class Bus {
 public:
  using TimePoint = BusClock::time_point;  ///< a moment on the bus's clock
  using Duration = BusClock::duration;    ///< a span on the bus's clock
  /// Receives one message's bytes; they are valid only during the call.
  using RawHandler = std::function<void(const std::uint8_t* data, std::size_t size)>;
  using TimerId = std::uint64_t;  ///< names a timer of ScheduleAt(), for Cancel()

  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  /// Publishes `size` bytes on exactly `channel`. Returns false (and counts it) when the bus
  /// cannot send. Throws std::invalid_argument for a channel that is not a plain name.
  bool PublishRaw(const std::string& channel, const void* data, std::size_t size);
  /// Every message on exactly `channel` goes to `handler`; several handlers of one channel each
  /// get every message, in subscription order. Throws std::invalid_argument unless `channel` is
  /// non-empty and made only of letters, digits and '_' (these names mean only themselves).
  void SubscribeRaw(const std::string& channel, RawHandler handler);

  /// Encodes an lcm-gen message and publishes it.
  template <class Msg>
  bool Publish(const std::string& channel, const Msg& message);
  /// Decodes every message of `channel` as Msg; one that is not exactly one valid Msg is
  /// counted in decode_failures() and dropped. Bytes whose size or array counts do not fit
  /// WireBounds<Msg> are refused before decoding (nothing is allocated for them) and also
  /// counted in out_of_bounds(). Precondition: WireBounds<Msg> is specialized and visible
  /// (dlc/transport/lcm_wire_bounds.h for the dlc types); otherwise this does not compile.
  template <class Msg>
  void Subscribe(const std::string& channel, std::function<void(const Msg&)> handler);

  /// Now on this bus's clock.
  virtual TimePoint Now() const = 0;
  /// Calls `callback` once, from the loop, at or after `when`. Returns an id for Cancel().
  virtual TimerId ScheduleAt(TimePoint when, std::function<void()> callback) = 0;
  /// Forgets a timer that has not fired yet; a fired or unknown id is ignored.
  virtual void Cancel(TimerId id) = 0;
  /// Runs the loop until Stop() (or, for a process bus, SIGINT/SIGTERM). Returns true when a
  /// signal ended it. May be called again after it returned; it then resumes.
  virtual bool Run() = 0;
  /// Makes Run() return soon; a Stop() before Run() makes the next Run() return at once.
  virtual void Stop() = 0;
  /// What the bus is connected to, for logs (an LCM URL, "memory:NAME").
  virtual std::string url() const = 0;
  /// Faults injected into what this bus receives (see FaultyBus).
  virtual InjectedFaults injected_faults() const { return {}; }
  /// Messages refused for their authentication, or nullptr when this bus checks none (a
  /// process without --keys).
  virtual const AuthRejections* auth_rejections() const { return nullptr; }

  /// Messages that arrived but could not be decoded (all channels / one channel).
  long decode_failures() const { return decode_failures_; }
  /// Messages of `channel` that arrived but could not be decoded.
  long decode_failures(const std::string& channel) const;
  /// Of decode_failures(): messages refused by WireBounds before decoding (a size or an array
  /// count that does not fit the bytes: truncated, padded or forged).
  long out_of_bounds() const { return out_of_bounds_; }
  /// Messages decoded and handed to handlers (all channels).
  long messages_delivered() const { return messages_delivered_; }
  /// Messages that could not be encoded or sent (Publish and PublishRaw returned false).
  long publish_failures() const { return publish_failures_; }

  /// Throws std::invalid_argument unless `channel` is a plain name (see SubscribeRaw).
  static void CheckChannelName(const std::string& channel);

 protected:
  Bus() = default;
  /// Sends `size` bytes on `channel` (a plain name, already checked); false when it cannot.
  virtual bool DoPublish(const std::string& channel, const void* data, std::size_t size) = 0;
  /// Delivers every message of `channel` (a plain name, already checked) to `handler`, from the
  /// loop, after the handlers subscribed before it.
  virtual void DoSubscribe(const std::string& channel, RawHandler handler) = 0;

 private:
  void CountDecodeFailure(const std::string& channel);
  void CountOutOfBounds(const std::string& channel);

  std::map<std::string, long> decode_failures_by_channel_;
  long decode_failures_ = 0;
  long out_of_bounds_ = 0;
  long messages_delivered_ = 0;
  long publish_failures_ = 0;
};

template <class Msg>
bool Bus::Publish(const std::string& channel, const Msg& message) {
  const int size = message.getEncodedSize();
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (message.encode(bytes.data(), 0, size) != size) {
    ++publish_failures_;
    return false;
  }
  return PublishRaw(channel, bytes.data(), bytes.size());
}

template <class Msg>
void Bus::Subscribe(const std::string& channel, std::function<void(const Msg&)> handler) {
  SubscribeRaw(channel, [this, channel, handler = std::move(handler)](const std::uint8_t* data,
                                                                      std::size_t size) {
    if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
        !WireBounds<Msg>::Check(data, size)) {
      CountOutOfBounds(channel);
      return;
    }
    Msg message;
    const int length = static_cast<int>(size);
    if (message.decode(data, 0, length) != length) {
      CountDecodeFailure(channel);
      return;
    }
    ++messages_delivered_;
    handler(message);
  });
}

}  // namespace dlc
