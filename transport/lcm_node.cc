#include "transport/lcm_node.h"

#include <csignal>
#include <cstdlib>
#include <stdexcept>

namespace dlc {
namespace {

// LCM 1.3.1's default when neither a URL nor $LCM_DEFAULT_URL is given.
constexpr char kLcmBuiltinDefaultUrl[] = "udpm://239.255.76.67:7667?ttl=0";

// At most this many messages are dispatched before timers and signals get their turn, so a
// flood on one channel cannot starve retransmission timers.
constexpr int kMaxMessagesPerTurn = 64;

// LCM's default (30 per subscription) drops messages when the process is descheduled for a
// few tens of milliseconds; the protocol survives losses, but needless ones slow it down.
constexpr int kSubscriptionQueueCapacity = 1000;

std::string EffectiveUrl(const std::string& url) {
  if (!url.empty()) return url;
  const char* env = std::getenv("LCM_DEFAULT_URL");
  return (env != nullptr && *env != '\0') ? std::string(env) : std::string(kLcmBuiltinDefaultUrl);
}

}  // namespace

LcmNode::LcmNode(const std::string& url)
    : url_(EffectiveUrl(url)), signals_(io_, SIGINT, SIGTERM) {
  // First, while nothing owns LCM's descriptor: a throw later would have it closed twice.
  SetReceiveFaults(FaultPlan::FromEnvironment());
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) {
    std::string fix = "check the URL's syntax (e.g. udpm://239.255.76.67:7667?ttl=0 or memq://)";
    if (url_.rfind("udpm", 0) == 0) {
      fix = "udpm needs a multicast route: run inside scripts/in_netns, or as root "
            "`ip link set lo up; ip route add 224.0.0.0/4 dev lo` in a private network namespace";
    }
    throw std::runtime_error("LCM cannot start at '" + url_ + "': " + fix);
  }
  const int fd = lcm_->getFileno();
  if (fd < 0) throw std::runtime_error("LCM at '" + url_ + "' gives no file descriptor to wait on");
  lcm_fd_ = std::make_unique<boost::asio::posix::stream_descriptor>(io_, fd);
  WaitForLcm();
  WaitForSignal();
}

LcmNode::~LcmNode() {
  delayed_deliveries_.clear();  // cancels them while their io_context is still whole
  boost::system::error_code ignored;
  lcm_fd_->cancel(ignored);
  lcm_fd_->release();  // the descriptor belongs to LCM, which closes it itself
}

void LcmNode::CheckChannelName(const std::string& channel) {
  bool ok = !channel.empty();
  for (char c : channel) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '_';
    ok = ok && plain;
  }
  if (!ok) {
    throw std::invalid_argument("LCM channel '" + channel +
                                "' is not a plain name: use only letters, digits and '_' "
                                "(subscriptions are exact, never patterns)");
  }
}

void LcmNode::AddSubscription(const std::string& channel, std::unique_ptr<SubscriptionBase> sub) {
  lcm::Subscription* subscription =
      lcm_->subscribe(channel, &SubscriptionBase::OnMessage, sub.get());
  if (subscription == nullptr) {
    throw std::runtime_error("LCM at '" + url_ + "' refused a subscription to " + channel);
  }
  subscription->setQueueCapacity(kSubscriptionQueueCapacity);
  subscriptions_.push_back(std::move(sub));
}

void LcmNode::SubscriptionBase::OnMessage(const lcm::ReceiveBuffer* buffer,
                                          const std::string& channel) {
  // LCM calls this from C code: nothing may be thrown through it.
  if (channel != channel_) return;  // cannot happen for a plain name; kept as the invariant
  try {
    node_->Receive(*this, static_cast<const std::uint8_t*>(buffer->data), buffer->data_size);
  } catch (...) {
    if (!node_->handler_error_) node_->handler_error_ = std::current_exception();
  }
}

void LcmNode::SubscriptionBase::Deliver(const std::uint8_t* data, std::size_t size) {
  if (DecodeAndDeliver(data, static_cast<int>(size))) {
    ++node_->messages_delivered_;
  } else {
    ++node_->decode_failures_;
    ++node_->decode_failures_by_channel_[channel_];
  }
}

void LcmNode::SetReceiveFaults(const FaultPlan& plan) {
  faults_ = plan;
  fault_rng_.seed(plan.seed);
}

void LcmNode::Receive(SubscriptionBase& subscription, const std::uint8_t* data, std::size_t size) {
  if (!faults_.active()) {
    subscription.Deliver(data, size);
    return;
  }
  int copies = 1;
  if (faults_.duplicate > 0 && Draw() < faults_.duplicate) {
    copies = 2;
    ++injected_faults_.duplicated;
  }
  for (int copy = 0; copy < copies; ++copy) {
    if (faults_.drop > 0 && Draw() < faults_.drop) {
      ++injected_faults_.dropped;
    } else if (faults_.delay > 0 && Draw() < faults_.delay) {
      ++injected_faults_.delayed;
      DeliverLater(subscription, data, size);
    } else {
      subscription.Deliver(data, size);
    }
  }
}

void LcmNode::DeliverLater(SubscriptionBase& subscription, const std::uint8_t* data,
                           std::size_t size) {
  // Uniform in (0, max_delay]: never zero, so a delayed copy really waits for the loop.
  const auto max_us = static_cast<double>(faults_.max_delay.count());
  const auto delay = std::chrono::microseconds(
      1 + static_cast<long long>((1.0 - Draw()) * (max_us - 1.0)));
  auto timer = delayed_deliveries_.emplace(delayed_deliveries_.end(), io_, delay);
  auto bytes = std::make_shared<std::vector<std::uint8_t>>(data, data + size);
  timer->async_wait([this, &subscription, timer, bytes](const boost::system::error_code& e) {
    if (e) return;  // the node is going away
    delayed_deliveries_.erase(timer);
    subscription.Deliver(bytes->data(), bytes->size());  // a handler's exception leaves Run()
  });
}

long LcmNode::decode_failures(const std::string& channel) const {
  const auto it = decode_failures_by_channel_.find(channel);
  return it == decode_failures_by_channel_.end() ? 0 : it->second;
}

bool LcmNode::PublishRaw(const std::string& channel, const void* data, std::size_t size) {
  CheckChannelName(channel);
  if (lcm_->publish(channel, data, static_cast<unsigned int>(size)) != 0) {
    ++publish_failures_;
    return false;
  }
  return true;
}

void LcmNode::WaitForLcm() {
  lcm_fd_->async_wait(boost::asio::posix::stream_descriptor::wait_read,
                      [this](const boost::system::error_code& error) {
                        if (error) return;  // cancelled: the node is going away
                        HandleReadyMessages();
                      });
}

void LcmNode::HandleReadyMessages() {
  int handled = 0;
  while (handled < kMaxMessagesPerTurn && lcm_->handleTimeout(0) > 0) {
    ++handled;
    if (handler_error_) {
      // Keep the loop consistent for a later Run(), then let the error leave Run().
      WaitForLcm();
      std::exception_ptr error = handler_error_;
      handler_error_ = nullptr;
      std::rethrow_exception(error);
    }
  }
  if (handled == kMaxMessagesPerTurn) {
    // Maybe more are queued; come back after whatever else is ready.
    boost::asio::post(io_, [this] { HandleReadyMessages(); });
  } else {
    WaitForLcm();
  }
}

void LcmNode::WaitForSignal() {
  signals_.async_wait([this](const boost::system::error_code& error, int /*signal*/) {
    if (error) return;
    stopped_by_signal_ = true;
    io_.stop();
    WaitForSignal();
  });
}

bool LcmNode::Run() {
  stopped_by_signal_ = false;
  io_.run();
  io_.restart();  // so that a later Run() resumes; a Stop() before Run() still ends it at once
  return stopped_by_signal_;
}

void LcmNode::Stop() { io_.stop(); }

std::int64_t LcmNode::NowMicros() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

}  // namespace dlc
