#pragma once

// Boost 1.74 Asio under newer standards needs <utility> first.
#include <utility>

#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio.hpp>
#include <lcm/lcm-cpp.hpp>

#include "dlc/transport/bus.h"
#include "dlc/transport/timer_queue.h"

namespace dlc {

/// One process's LCM endpoint on a Boost.Asio event loop: LCM's file descriptor is watched by
/// Asio, so message handlers, timers (retransmission, timeouts) and signals (SIGINT/SIGTERM for
/// a clean shutdown) all run on one thread, one at a time.
///
/// Cheap per message, since a lock-step sample is a few messages: the bus's timers are one
/// TimerQueue behind a single Asio timer, armed again only when a timer earlier than it is
/// scheduled (a cancelled deadline leaves it armed: it wakes the loop once, early, for nothing),
/// so moving a deadline later costs no syscall (docs/benchmarks.md counts the syscalls per
/// sample). Each wake-up of LCM's descriptor dispatches one message with LCM's handle() and no
/// select() before or after it: a message costs the loop an epoll_wait, Asio's epoll_ctl and
/// the read of LCM's notification byte, and a flood on one channel cannot starve the timers.
///
/// An exception thrown by a message handler leaves Run() (it is carried across LCM's C
/// dispatch, never through it). Up to 1000 messages per subscription wait while the loop is
/// busy; beyond that LCM drops them.
class LcmBus final : public Bus {
 public:
  /// Opens LCM at `url` ("" = LCM's default, or $LCM_DEFAULT_URL). Throws std::runtime_error
  /// naming the URL and the fix (e.g. the multicast route) when LCM cannot start.
  explicit LcmBus(const std::string& url);
  ~LcmBus() override;

  TimePoint Now() const override { return BusClock::now(); }
  TimerId ScheduleAt(TimePoint when, std::function<void()> callback) override;
  void Cancel(TimerId id) override;
  /// Runs the loop until Stop() or SIGINT/SIGTERM. Returns true when stopped by a signal.
  /// May be called again after it returned; it then resumes (pending timers are kept).
  bool Run() override;
  /// Callable from any thread or handler. Called from a message handler, it takes effect after
  /// that message: the messages queued behind it wait for the next Run().
  void Stop() override;
  /// The URL LCM was opened with (the effective default when constructed with "").
  std::string url() const override { return url_; }

  /// The Asio loop, for tests that want their own timers on it.
  boost::asio::io_context& io() { return io_; }

 private:
  // Bridges LCM's member-function subscription to a RawHandler.
  class Subscription {
   public:
    Subscription(LcmBus* bus, std::string channel, RawHandler handler)
        : bus_(bus), channel_(std::move(channel)), handler_(std::move(handler)) {}
    // Called by LCM's C dispatch: never throws (a handler's exception is kept for Run()).
    void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel);

   private:
    LcmBus* bus_;
    std::string channel_;
    RawHandler handler_;
  };

  bool DoPublish(const std::string& channel, const void* data, std::size_t size) override;
  void DoSubscribe(const std::string& channel, RawHandler handler) override;
  void WaitForLcm();
  void AcknowledgeTcpAtOnce();
  // Dispatches the one message LCM has ready, then waits for the next (no select per message).
  void HandleReadyMessage();
  // Rethrows a handler's exception (kept by Subscription::OnMessage), the loop left consistent.
  void RethrowHandlerError();
  void WaitForSignal();
  // Arms wakeup_ at `when` unless it is armed at or before it already.
  void WakeUpBy(TimePoint when);
  // wakeup_ fired: runs the timers due, then arms it for the earliest left.
  void RunDueTimers();

  std::string url_;
  boost::asio::io_context io_;
  // Declared before lcm_ so that handlers outlive LCM's subscriptions that point at them.
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  TimerQueue timers_;
  boost::asio::steady_timer wakeup_;  // armed at wakeup_at_ while wakeup_armed_
  TimePoint wakeup_at_{};
  bool wakeup_armed_ = false;
  std::unique_ptr<lcm::LCM> lcm_;
  std::unique_ptr<boost::asio::posix::stream_descriptor> lcm_fd_;
  int lcm_fd_flags_ = -1;  // the descriptor's file status flags as LCM made them
  bool stream_socket_ = false;  // tcpq: LCM's descriptor is a TCP connection
  boost::asio::signal_set signals_;
  std::exception_ptr handler_error_;  // thrown by a handler inside LCM's dispatch
  bool stopped_by_signal_ = false;
};

}  // namespace dlc
