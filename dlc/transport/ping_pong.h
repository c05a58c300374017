#pragma once

#include <chrono>
#include <string>

namespace dlc {

/// A bare LCM round trip between two processes: the yardstick for the lock-step loop, which
/// cannot go faster than one such round trip per sample.
struct PingPongOptions {
  /// Both processes open this URL; udpm needs a multicast route (see private_netns.h).
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  int round_trips = 5000;  ///< timed round trips
  int warmup = 200;        ///< untimed round trips first (the echo process is starting up)
  /// A ping without its pong after this long is sent again (UDP may lose either).
  std::chrono::milliseconds retransmit_after{50};
  /// The whole measurement fails after this long.
  std::chrono::milliseconds timeout{60000};
};

/// What MeasureLcmPingPong measured.
struct PingPongResult {
  long round_trips = 0;       ///< timed round trips completed
  long retransmissions = 0;   ///< pings sent again during the timed part
  double seconds = 0;         ///< wall time of the timed part
  /// Timed round trips per second of wall time. Precondition: seconds > 0.
  double RoundTripsPerSecond() const { return round_trips / seconds; }
  /// The mean round trip [µs]. Precondition: round_trips > 0.
  double MeanRoundTripMicros() const { return 1e6 * seconds / round_trips; }
};

/// @{
/// Channels of the measurement (not part of a dlc run).
inline constexpr char kPingChannel[] = "DLC_PING";
inline constexpr char kPongChannel[] = "DLC_PONG";
/// @}

/// Forks an echo process that answers every axis_output_t on DLC_PING with an axis_input_t on
/// DLC_PONG (same session, rep, step), then plays ping-pong with it, one message in flight, both
/// sides on an LcmBus. Reaps the echo process before returning.
/// Precondition: call it from a single-threaded process (it forks), with no LcmBus alive.
/// Throws std::runtime_error naming the channel when the echo never answers, or when it died.
PingPongResult MeasureLcmPingPong(const PingPongOptions& options = {});

}  // namespace dlc
