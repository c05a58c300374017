#include "dlc/transport/lcm_bus.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <optional>
#include <stdexcept>

namespace dlc {
namespace {

// LCM 1.3.1's default when neither a URL nor $LCM_DEFAULT_URL is given.
constexpr char kLcmBuiltinDefaultUrl[] = "udpm://239.255.76.67:7667?ttl=0";

// LCM's default (30 per subscription) drops messages when the process is descheduled for a
// few tens of milliseconds; the protocol survives losses, but needless ones slow it down.
constexpr int kSubscriptionQueueCapacity = 1000;

std::string EffectiveUrl(const std::string& url) {
  if (!url.empty()) return url;
  const char* env = std::getenv("LCM_DEFAULT_URL");
  return (env != nullptr && *env != '\0') ? std::string(env) : std::string(kLcmBuiltinDefaultUrl);
}

}  // namespace

void LcmBus::AcknowledgeTcpAtOnce() {
  if (!stream_socket_) return;
  const int on = 1;  // the kernel clears it again by itself: set before every read
  ::setsockopt(lcm_fd_->native_handle(), IPPROTO_TCP, TCP_QUICKACK, &on, sizeof on);
}

LcmBus::LcmBus(const std::string& url)
    : url_(EffectiveUrl(url)), wakeup_(io_), signals_(io_, SIGINT, SIGTERM) {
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
  lcm_fd_flags_ = ::fcntl(fd, F_GETFL);
  // tcpq: LCM sends each field of a message with its own send(), and so does LCM's relay
  // (java lcm.lcm.TCPService); Nagle's algorithm then holds the rest of every message
  // until the peer's delayed ACK (up to 40 ms on Linux). No Nagle here, and ACKs at once
  // (AcknowledgeTcpAtOnce), so that the relay's next small segment is not held either.
  int type = 0;
  socklen_t type_size = sizeof type;
  if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &type_size) == 0 && type == SOCK_STREAM) {
    const int on = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    stream_socket_ = true;
  } else {
    // udpm, mpudpm, memq: a pipe holding one byte while messages are queued. HandleReadyMessage
    // calls handle() only when the pipe is readable; should that ever be wrong, LCM's read then
    // fails (and LCM says so) instead of blocking the loop, every timer behind it.
    ::fcntl(fd, F_SETFL, lcm_fd_flags_ | O_NONBLOCK);
  }
  lcm_fd_ = std::make_unique<boost::asio::posix::stream_descriptor>(io_, fd);
  WaitForLcm();
  WaitForSignal();
}

LcmBus::~LcmBus() {
  wakeup_.cancel();  // while its io_context is still whole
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
  const TimerId id = timers_.Schedule(when, std::move(callback));
  WakeUpBy(when);
  return id;
}

// Leaves wakeup_ armed even when it was armed for this timer: it then fires early and finds
// nothing due, once, which costs less than re-arming the kernel's timer at every Cancel.
void LcmBus::Cancel(TimerId id) { timers_.Cancel(id); }

void LcmBus::WakeUpBy(TimePoint when) {
  if (wakeup_armed_ && wakeup_at_ <= when) return;
  wakeup_armed_ = true;
  wakeup_at_ = when;
  wakeup_.expires_at(when);  // cancels the wait for the later moment
  wakeup_.async_wait([this](const boost::system::error_code& error) {
    if (error) return;  // re-armed for an earlier moment, or the bus is going away
    wakeup_armed_ = false;
    RunDueTimers();
  });
}

void LcmBus::RunDueTimers() {
  for (const TimerId id : timers_.DueAt(Now())) {
    if (std::optional<std::function<void()>> callback = timers_.Take(id)) (*callback)();
  }
  if (const std::optional<TimePoint> next = timers_.earliest()) WakeUpBy(*next);
}

void LcmBus::WaitForLcm() {
  lcm_fd_->async_wait(boost::asio::posix::stream_descriptor::wait_read,
                      [this](const boost::system::error_code& error) {
                        if (error) return;  // cancelled: the bus is going away
                        HandleReadyMessage();
                      });
  // Asio's wait turns O_NONBLOCK on, but LCM reads its descriptor as it made it: tcpq reads a
  // whole message with blocking recv() and fails on EAGAIN mid-message. Asio only waits for
  // readiness here, it never reads, so LCM gets its flags back. (udpm and mpudpm give a pipe,
  // which Asio's wait leaves as it is: no syscall for it per message.)
  if (stream_socket_ && ::fcntl(lcm_fd_->native_handle(), F_GETFL) != lcm_fd_flags_) {
    ::fcntl(lcm_fd_->native_handle(), F_SETFL, lcm_fd_flags_);
  }
}

void LcmBus::RethrowHandlerError() {
  WaitForLcm();  // keep the loop consistent for a later Run(), then let the error leave Run()
  std::exception_ptr error = handler_error_;
  handler_error_ = nullptr;
  std::rethrow_exception(error);
}

void LcmBus::HandleReadyMessage() {
  // The wait completed, so LCM's descriptor holds data now: every wait registers it again
  // (Asio's EPOLL_CTL_MOD), epoll reports a descriptor only if it is still readable when
  // epoll_wait returns, and nothing but this loop reads it. handle() then reads LCM's one
  // notification byte and dispatches one message without blocking, and no select() is needed
  // before it nor after it: when more messages are queued, LCM writes the byte back and the
  // next wait completes at once (timers and signals get their turn between messages).
  AcknowledgeTcpAtOnce();
  lcm_->handle();
  if (handler_error_) RethrowHandlerError();
  if (lcm_->getFileno() != lcm_fd_->native_handle()) {
    // tcpq closes its socket when the server goes away (and connects anew on a later publish):
    // the descriptor waited on is gone, so no message would ever arrive again.
    throw std::runtime_error("LCM at '" + url_ + "' lost its connection (the tcpq server "
                             "stopped?); restart the server, then the run");
  }
  WaitForLcm();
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
