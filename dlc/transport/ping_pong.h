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
  /// Echo processes, each answering on its own pair of channels: a round trip ends when every
  /// echo has answered it (a plant's outputs to N agents and their inputs back: the bare
  /// transport's cost of one lock-step sample of N axes). Precondition: >= 1.
  int echoes = 1;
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
  long pongs = 0;             ///< answers taken during the timed part: echoes x round_trips
  double seconds = 0;         ///< wall time of the timed part
  /// Timed round trips per second of wall time. Precondition: seconds > 0.
  double RoundTripsPerSecond() const { return round_trips / seconds; }
  /// The mean round trip [µs]. Precondition: round_trips > 0.
  double MeanRoundTripMicros() const { return 1e6 * seconds / round_trips; }
};

/// @{
/// Channels of the measurement (not part of a dlc run): echo i of PingPongOptions::echoes hears
/// DLC_PING followed by i (DLC_PING0, DLC_PING1, ...) and answers on DLC_PONG followed by i;
/// with one echo, DLC_PING and DLC_PONG.
std::string PingChannel(int echo, int echoes);
std::string PongChannel(int echo, int echoes);
/// @}

/// Forks PingPongOptions::echoes echo processes, each answering every axis_output_t on its ping
/// channel with an axis_input_t on its pong channel (same session, rep, step), then plays
/// ping-pong with them, one round in flight (a ping to each echo, then every pong), all sides
/// on an LcmBus. Reaps the echo processes before returning.
/// Precondition: call it from a single-threaded process (it forks), with no LcmBus alive.
/// Throws std::runtime_error naming the channel when the echo never answers, or when it died.
PingPongResult MeasureLcmPingPong(const PingPongOptions& options = {});

}  // namespace dlc
