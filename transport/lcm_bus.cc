#include "transport/lcm_bus.h"

#include <chrono>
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

LcmBus::LcmBus(const std::string& url) : url_(EffectiveUrl(url)), signals_(io_, SIGINT, SIGTERM) {
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) {
    std::string fix = "check the URL's syntax (e.g. udpm://239.255.76.67:7667?ttl=0 or memq://)";
    if (url_.rfind("udpm", 0) == 0 || url_.rfind("mpudpm", 0) == 0) {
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

LcmBus::~LcmBus() {
  timers_.clear();  // cancels them while their io_context is still whole
  if (lcm_fd_) {
    boost::system::error_code ignored;
    lcm_fd_->cancel(ignored);
    lcm_fd_->release();  // the descriptor belongs to LCM, which closes it itself
  }
}

void LcmBus::DoSubscribe(const std::string& channel, RawHandler handler) {
  auto sub = std::make_unique<Subscription>(this, channel, std::move(handler));
  lcm::Subscription* subscription = lcm_->subscribe(channel, &Subscription::OnMessage, sub.get());
  if (subscription == nullptr) {
    throw std::runtime_error("LCM at '" + url_ + "' refused a subscription to " + channel);
  }
  subscription->setQueueCapacity(kSubscriptionQueueCapacity);
  subscriptions_.push_back(std::move(sub));
}

void LcmBus::Subscription::OnMessage(const lcm::ReceiveBuffer* buffer,
                                     const std::string& channel) {
  // LCM calls this from C code: nothing may be thrown through it.
  if (channel != channel_) return;  // cannot happen for a plain name; kept as the invariant
  try {
    handler_(static_cast<const std::uint8_t*>(buffer->data), buffer->data_size);
  } catch (...) {
    if (!bus_->handler_error_) bus_->handler_error_ = std::current_exception();
  }
}

bool LcmBus::DoPublish(const std::string& channel, const void* data, std::size_t size) {
  return lcm_->publish(channel, data, static_cast<unsigned int>(size)) == 0;
}

Bus::TimerId LcmBus::ScheduleAt(TimePoint when, std::function<void()> callback) {
  const TimerId id = next_timer_++;
  auto& timer = timers_[id];
  timer = std::make_unique<boost::asio::steady_timer>(io_, when);
  timer->async_wait([this, id, callback = std::move(callback)](const boost::system::error_code& e) {
    if (e) return;  // cancelled
    timers_.erase(id);  // destroys the timer, not this handler (Asio moved it out)
    callback();
  });
  return id;
}

void LcmBus::Cancel(TimerId id) { timers_.erase(id); }

void LcmBus::WaitForLcm() {
  lcm_fd_->async_wait(boost::asio::posix::stream_descriptor::wait_read,
                      [this](const boost::system::error_code& error) {
                        if (error) return;  // cancelled: the bus is going away
                        HandleReadyMessages();
                      });
}

void LcmBus::HandleReadyMessages() {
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

void LcmBus::WaitForSignal() {
  signals_.async_wait([this](const boost::system::error_code& error, int /*signal*/) {
    if (error) return;
    stopped_by_signal_ = true;
    io_.stop();
    WaitForSignal();
  });
}

bool LcmBus::Run() {
  stopped_by_signal_ = false;
  io_.run();
  io_.restart();  // so that a later Run() resumes; a Stop() before Run() still ends it at once
  return stopped_by_signal_;
}

void LcmBus::Stop() { io_.stop(); }

}  // namespace dlc
