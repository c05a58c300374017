#pragma once

// Boost 1.74 Asio under newer standards needs <utility> first.
#include <utility>

#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <boost/asio.hpp>
#include <lcm/lcm-cpp.hpp>

#include "transport/fault_plan.h"

namespace dlc {

/// One process's LCM endpoint on a Boost.Asio event loop: LCM's file descriptor is watched by
/// Asio, so message handlers, timers (retransmission, timeouts) and signals (SIGINT/SIGTERM for
/// a clean shutdown) all run on one thread, one at a time. Handlers receive decoded messages;
/// a message that fails to decode is counted and dropped, never delivered.
///
/// Threading: everything except Stop() must be called from the thread that runs the loop (or
/// before the loop runs). An exception thrown by a message handler leaves Run() (it is carried
/// across LCM's C dispatch, never through it).
class LcmNode {
 public:
  /// Opens LCM at `url` ("" = LCM's default, or $LCM_DEFAULT_URL). Throws std::runtime_error
  /// naming the URL and the fix (e.g. the multicast route) when LCM cannot start.
  /// Receive faults start as FaultPlan::FromEnvironment() ($DLC_LCM_FAULTS; none when unset).
  explicit LcmNode(const std::string& url);
  ~LcmNode();
  LcmNode(const LcmNode&) = delete;
  LcmNode& operator=(const LcmNode&) = delete;

  /// Subscribes to exactly `channel` (no regex). Msg is an lcm-gen type. Several handlers may
  /// subscribe to one channel; each gets every message, in subscription order. Up to 1000
  /// messages per subscription wait while the loop is busy; beyond that LCM drops them.
  /// Throws std::invalid_argument unless `channel` is non-empty and made only of letters, digits
  /// and '_' (LCM reads a channel as a regex; these names mean only themselves).
  template <class Msg>
  void Subscribe(const std::string& channel, std::function<void(const Msg&)> handler);

  /// Encodes and publishes. Returns false (and counts it) when LCM reports a send failure.
  template <class Msg>
  bool Publish(const std::string& channel, const Msg& message);

  /// Publishes raw bytes (for tests and fault injection: e.g. garbage a peer must survive).
  bool PublishRaw(const std::string& channel, const void* data, std::size_t size);

  boost::asio::io_context& io() { return io_; }
  /// Runs the loop until Stop() or SIGINT/SIGTERM. Returns true when stopped by a signal.
  /// May be called again after it returned; it then resumes (pending timers are kept).
  bool Run();
  /// Makes Run() return soon; callable from any thread or handler. A Stop() before Run() makes
  /// the next Run() return at once.
  void Stop();

  /// From now on, injects `plan`'s faults (loss, duplication, delay and so reordering) into
  /// every message this node receives, before decoding. Delayed messages wait on io() timers.
  void SetReceiveFaults(const FaultPlan& plan);
  struct InjectedFaults {
    long dropped = 0;     ///< copies never delivered
    long duplicated = 0;  ///< messages delivered (up to) twice
    long delayed = 0;     ///< copies held back
  };
  const InjectedFaults& injected_faults() const { return injected_faults_; }

  /// Messages that arrived but could not be decoded (all channels / one channel).
  long decode_failures() const { return decode_failures_; }
  long decode_failures(const std::string& channel) const;
  /// Messages decoded and handed to handlers (all channels), counted once per message.
  long messages_delivered() const { return messages_delivered_; }
  long publish_failures() const { return publish_failures_; }
  /// The URL LCM was opened with (the effective default when constructed with "").
  const std::string& url() const { return url_; }

  /// Current wall time in microseconds since the epoch, for the messages' `utime` fields.
  static std::int64_t NowMicros();

 private:
  // Bridges LCM's member-function subscription to a std::function; decoding happens here so
  // that failures can be counted instead of printed.
  class SubscriptionBase {
   public:
    SubscriptionBase(LcmNode* node, std::string channel)
        : node_(node), channel_(std::move(channel)) {}
    virtual ~SubscriptionBase() = default;
    // Called by LCM's C dispatch: never throws (a handler's exception is kept for Run()).
    void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel);
    // Decodes, counts and hands the message to the handler, whose exceptions propagate.
    void Deliver(const std::uint8_t* data, std::size_t size);

   protected:
    // Returns false when `data` is not exactly one valid message.
    virtual bool DecodeAndDeliver(const std::uint8_t* data, int size) = 0;

   private:
    LcmNode* node_;
    std::string channel_;
  };

  template <class Msg>
  class TypedSubscription final : public SubscriptionBase {
   public:
    TypedSubscription(LcmNode* node, std::string channel, std::function<void(const Msg&)> fn)
        : SubscriptionBase(node, std::move(channel)), handler_(std::move(fn)) {}

   private:
    bool DecodeAndDeliver(const std::uint8_t* data, int size) override {
      Msg message;
      if (message.decode(data, 0, size) != size) return false;
      handler_(message);
      return true;
    }
    std::function<void(const Msg&)> handler_;
  };

  static void CheckChannelName(const std::string& channel);
  void AddSubscription(const std::string& channel, std::unique_ptr<SubscriptionBase> sub);
  // Applies the fault plan, then delivers now, later, twice or never.
  void Receive(SubscriptionBase& subscription, const std::uint8_t* data, std::size_t size);
  void DeliverLater(SubscriptionBase& subscription, const std::uint8_t* data, std::size_t size);
  double Draw() { return std::uniform_real_distribution<double>(0.0, 1.0)(fault_rng_); }
  void WaitForLcm();
  void HandleReadyMessages();
  void WaitForSignal();

  std::string url_;
  boost::asio::io_context io_;
  // Declared before lcm_ so that handlers outlive LCM's subscriptions that point at them.
  std::vector<std::unique_ptr<SubscriptionBase>> subscriptions_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::unique_ptr<boost::asio::posix::stream_descriptor> lcm_fd_;
  boost::asio::signal_set signals_;
  FaultPlan faults_;
  std::mt19937_64 fault_rng_;
  std::list<boost::asio::steady_timer> delayed_deliveries_;
  InjectedFaults injected_faults_;
  std::exception_ptr handler_error_;  // thrown by a handler inside LCM's dispatch
  std::map<std::string, long> decode_failures_by_channel_;
  long decode_failures_ = 0;
  long messages_delivered_ = 0;
  long publish_failures_ = 0;
  bool stopped_by_signal_ = false;
};

template <class Msg>
void LcmNode::Subscribe(const std::string& channel, std::function<void(const Msg&)> handler) {
  CheckChannelName(channel);
  AddSubscription(channel,
                  std::make_unique<TypedSubscription<Msg>>(this, channel, std::move(handler)));
}

template <class Msg>
bool LcmNode::Publish(const std::string& channel, const Msg& message) {
  const int size = message.getEncodedSize();
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (message.encode(bytes.data(), 0, size) != size) {
    ++publish_failures_;
    return false;
  }
  return PublishRaw(channel, bytes.data(), bytes.size());
}

}  // namespace dlc
