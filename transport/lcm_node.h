#pragma once

// Boost 1.74 Asio under newer standards needs <utility> first.
#include <utility>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio.hpp>
#include <lcm/lcm-cpp.hpp>

namespace dlc {

/// One process's LCM endpoint on a Boost.Asio event loop: LCM's file descriptor is watched by
/// Asio, so message handlers, timers (retransmission, timeouts) and signals (SIGINT/SIGTERM for
/// a clean shutdown) all run on one thread, one at a time. Handlers receive decoded messages;
/// a message that fails to decode is counted and dropped, never delivered.
class LcmNode {
 public:
  /// Opens LCM at `url` ("" = LCM's default, or $LCM_DEFAULT_URL). Throws std::runtime_error
  /// naming the URL and the fix (e.g. the multicast route) when LCM cannot start.
  explicit LcmNode(const std::string& url);
  ~LcmNode();
  LcmNode(const LcmNode&) = delete;
  LcmNode& operator=(const LcmNode&) = delete;

  /// Subscribes to exactly `channel` (no regex). Msg is an lcm-gen type.
  template <class Msg>
  void Subscribe(const std::string& channel, std::function<void(const Msg&)> handler);

  /// Encodes and publishes. Returns false (and counts it) when LCM reports a send failure.
  template <class Msg>
  bool Publish(const std::string& channel, const Msg& message);

  boost::asio::io_context& io() { return io_; }
  /// Runs the loop until Stop() or SIGINT/SIGTERM. Returns true when stopped by a signal.
  bool Run();
  void Stop();

  /// Messages that arrived but could not be decoded.
  long decode_failures() const { return decode_failures_; }
  long publish_failures() const { return publish_failures_; }

 private:
  void WaitForLcm();

  boost::asio::io_context io_;
  lcm::LCM lcm_;
  std::unique_ptr<boost::asio::posix::stream_descriptor> lcm_fd_;
  boost::asio::signal_set signals_;
  std::vector<std::shared_ptr<void>> handlers_;  // keep subscription callbacks alive
  long decode_failures_ = 0;
  long publish_failures_ = 0;
  bool stopped_by_signal_ = false;
};

}  // namespace dlc
