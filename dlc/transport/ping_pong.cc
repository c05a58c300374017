#include "dlc/transport/ping_pong.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <algorithm>
#include <functional>
#include <stdexcept>
#include <vector>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/transport/lcm_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {
namespace {

constexpr int kStopStep = -1;  // a ping with this step ends the echo process

// Echo `echo`: answers its pings until told to stop, or until it has been idle for `timeout`.
[[noreturn]] void RunEcho(const PingPongOptions& options, std::int64_t session, int echo) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the measuring process
  int status = 0;
  try {
    LcmBus node(options.url);
    boost::asio::steady_timer idle(node.io());
    auto arm_idle = [&] {
      idle.expires_after(options.timeout);
      idle.async_wait([&](const boost::system::error_code& e) { if (!e) node.Stop(); });
    };
    const std::string pong_channel = PongChannel(echo, options.echoes);
    node.Subscribe<axis_output_t>(PingChannel(echo, options.echoes), [&](const axis_output_t& ping) {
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
      node.Publish(pong_channel, pong);
      arm_idle();
    });
    arm_idle();
    node.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ping-pong echo process %d: %s\n", echo, e.what());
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

std::string PingChannel(int echo, int echoes) {
  return echoes == 1 ? "DLC_PING" : "DLC_PING" + std::to_string(echo);
}

std::string PongChannel(int echo, int echoes) {
  return echoes == 1 ? "DLC_PONG" : "DLC_PONG" + std::to_string(echo);
}

PingPongResult MeasureLcmPingPong(const PingPongOptions& options) {
  if (options.round_trips <= 0 || options.warmup < 1 || options.echoes < 1) {
    throw std::invalid_argument("ping-pong needs round_trips >= 1, warmup >= 1 and echoes >= 1");
  }
  const int echoes = options.echoes;
  const std::int64_t session = (static_cast<std::int64_t>(::getpid()) << 32) ^ WallClockMicros();
  std::fflush(nullptr);  // don't let a child flush the parent's buffered output again
  std::vector<pid_t> children;
  for (int echo = 0; echo < echoes; ++echo) {
    const pid_t child = ::fork();
    if (child < 0) {
      for (const pid_t started : children) ::kill(started, SIGKILL);
      for (const pid_t started : children) ::waitpid(started, nullptr, 0);
      throw std::runtime_error("ping-pong: fork failed");
    }
    if (child == 0) RunEcho(options, session, echo);
    children.push_back(child);
  }
  std::vector<bool> reaped(echoes, false);

  PingPongResult result;
  std::string failure;
  {
    LcmBus node(options.url);
    boost::asio::steady_timer retransmit(node.io());
    boost::asio::steady_timer deadline(node.io());
    const int total = options.warmup + options.round_trips;
    int expected = 0;                      // step of the round in flight
    std::vector<bool> answered(echoes);    // which echoes answered it
    int unanswered = echoes;
    std::chrono::steady_clock::time_point start;

    auto send_ping = [&](int echo, int step) {
      axis_output_t ping{};
      ping.utime = WallClockMicros();
      ping.session = session;
      ping.rep = 1;
      ping.step = step;
      ping.position = step;
      ping.velocity = 0;
      node.Publish(PingChannel(echo, echoes), ping);
    };
    auto start_round = [&](int step) {
      std::fill(answered.begin(), answered.end(), false);
      unanswered = echoes;
      for (int echo = 0; echo < echoes; ++echo) send_ping(echo, step);
    };
    std::function<void()> arm_retransmit = [&] {
      retransmit.expires_after(options.retransmit_after);
      retransmit.async_wait([&](const boost::system::error_code& e) {
        if (e) return;
        for (int echo = 0; echo < echoes; ++echo) {
          int status = 0;
          if (::waitpid(children[echo], &status, WNOHANG) == children[echo]) {
            reaped[echo] = true;
            failure = "echo process " + std::to_string(echo) + " " + DescribeExit(status);
            node.Stop();
            return;
          }
        }
        for (int echo = 0; echo < echoes; ++echo) {
          if (answered[echo]) continue;
          if (expected >= options.warmup) ++result.retransmissions;
          send_ping(echo, expected);
        }
        arm_retransmit();
      });
    };
    for (int echo = 0; echo < echoes; ++echo) {
      node.Subscribe<axis_input_t>(PongChannel(echo, echoes), [&, echo](const axis_input_t& pong) {
        if (pong.session != session || pong.step != expected || answered[echo]) return;
        answered[echo] = true;
        if (expected >= options.warmup) ++result.pongs;
        if (--unanswered > 0) return;
        ++expected;
        if (expected == options.warmup) start = std::chrono::steady_clock::now();
        if (expected == total) {
          result.seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          result.round_trips = options.round_trips;
          node.Stop();
          return;
        }
        start_round(expected);
        arm_retransmit();
      });
    }
    deadline.expires_after(options.timeout);
    deadline.async_wait([&](const boost::system::error_code& e) {
      if (e) return;
      failure = "no answer on " + PongChannel(0, echoes) + (echoes == 1 ? "" : "...") +
                " to ping " + std::to_string(expected) + " on " + PingChannel(0, echoes) +
                (echoes == 1 ? "" : "...") + " within " + std::to_string(options.timeout.count()) +
                " ms";
      node.Stop();
    });
    start_round(0);
    arm_retransmit();
    node.Run();
    for (int i = 0; i < 3; ++i) {  // UDP: say it thrice
      for (int echo = 0; echo < echoes; ++echo) {
        if (!reaped[echo]) send_ping(echo, kStopStep);
      }
    }
  }
  for (int echo = 0; echo < echoes; ++echo) {
    if (reaped[echo]) continue;
    // An echo exits on STOP; if all three were lost it would idle out, so don't wait for that.
    int status = 0;
    for (int i = 0; i < 200 && ::waitpid(children[echo], &status, WNOHANG) == 0; ++i) ::usleep(5000);
    if (::waitpid(children[echo], &status, WNOHANG) == 0) {
      ::kill(children[echo], SIGKILL);
      ::waitpid(children[echo], &status, 0);
    }
  }
  if (!failure.empty()) throw std::runtime_error("LCM ping-pong at '" + options.url + "': " + failure);
  return result;
}

}  // namespace dlc
