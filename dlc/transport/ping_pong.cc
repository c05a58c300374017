#include "dlc/transport/ping_pong.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <stdexcept>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/transport/lcm_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {
namespace {

constexpr int kStopStep = -1;  // a ping with this step ends the echo process

// The child: answers pings until told to stop, or until it has been idle for `idle_limit`.
[[noreturn]] void RunEcho(const PingPongOptions& options, std::int64_t session) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the measuring process
  int status = 0;
  try {
    LcmBus node(options.url);
    boost::asio::steady_timer idle(node.io());
    auto arm_idle = [&] {
      idle.expires_after(options.timeout);
      idle.async_wait([&](const boost::system::error_code& e) { if (!e) node.Stop(); });
    };
    node.Subscribe<axis_output_t>(kPingChannel, [&](const axis_output_t& ping) {
      if (ping.session != session) return;
      if (ping.step == kStopStep) {
        node.Stop();
        return;
      }
      axis_input_t pong{};
      pong.utime = ping.utime;
      pong.session = ping.session;
      pong.rep = ping.rep;
      pong.step = ping.step;
      pong.u = ping.position;
      node.Publish(kPongChannel, pong);
      arm_idle();
    });
    arm_idle();
    node.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ping-pong echo process: %s\n", e.what());
    status = 1;
  }
  std::fflush(stderr);
  ::_exit(status);
}

std::string DescribeExit(int wait_status) {
  if (WIFEXITED(wait_status)) return "exited with status " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) return "was killed by signal " + std::to_string(WTERMSIG(wait_status));
  return "ended";
}

}  // namespace

PingPongResult MeasureLcmPingPong(const PingPongOptions& options) {
  if (options.round_trips <= 0 || options.warmup < 1) {
    throw std::invalid_argument("ping-pong needs round_trips >= 1 and warmup >= 1");
  }
  const std::int64_t session = (static_cast<std::int64_t>(::getpid()) << 32) ^ WallClockMicros();
  std::fflush(nullptr);  // don't let the child flush the parent's buffered output again
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error("ping-pong: fork failed");
  if (child == 0) RunEcho(options, session);

  PingPongResult result;
  std::string failure;
  bool child_reaped = false;
  int child_status = 0;
  {
    LcmBus node(options.url);
    boost::asio::steady_timer retransmit(node.io());
    boost::asio::steady_timer deadline(node.io());
    const int total = options.warmup + options.round_trips;
    int expected = 0;  // step of the ping in flight
    std::chrono::steady_clock::time_point start;

    auto send_ping = [&](int step) {
      axis_output_t ping{};
      ping.utime = WallClockMicros();
      ping.session = session;
      ping.rep = 1;
      ping.step = step;
      ping.position = step;
      ping.velocity = 0;
      node.Publish(kPingChannel, ping);
    };
    std::function<void()> arm_retransmit = [&] {
      retransmit.expires_after(options.retransmit_after);
      retransmit.async_wait([&](const boost::system::error_code& e) {
        if (e) return;
        if (::waitpid(child, &child_status, WNOHANG) == child) {
          child_reaped = true;
          failure = "the echo process " + DescribeExit(child_status);
          node.Stop();
          return;
        }
        if (expected >= options.warmup) ++result.retransmissions;
        send_ping(expected);
        arm_retransmit();
      });
    };
    node.Subscribe<axis_input_t>(kPongChannel, [&](const axis_input_t& pong) {
      if (pong.session != session || pong.step != expected) return;  // duplicate or stale
      ++expected;
      if (expected == options.warmup) start = std::chrono::steady_clock::now();
      if (expected == total) {
        result.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        result.round_trips = options.round_trips;
        node.Stop();
        return;
      }
      send_ping(expected);
      arm_retransmit();
    });
    deadline.expires_after(options.timeout);
    deadline.async_wait([&](const boost::system::error_code& e) {
      if (e) return;
      failure = "no answer on " + std::string(kPongChannel) + " to ping " +
                std::to_string(expected) + " on " + kPingChannel + " within " +
                std::to_string(options.timeout.count()) + " ms";
      node.Stop();
    });
    send_ping(0);
    arm_retransmit();
    node.Run();
    for (int i = 0; i < 3 && !child_reaped; ++i) send_ping(kStopStep);  // UDP: say it thrice
  }
  if (!child_reaped) {
    // The echo exits on STOP; if all three were lost it would idle out, so don't wait for that.
    for (int i = 0; i < 200 && ::waitpid(child, &child_status, WNOHANG) == 0; ++i) ::usleep(5000);
    if (::waitpid(child, &child_status, WNOHANG) == 0) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &child_status, 0);
    }
  }
  if (!failure.empty()) throw std::runtime_error("LCM ping-pong at '" + options.url + "': " + failure);
  return result;
}

}  // namespace dlc
