#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dlc/transport/bus.h"

namespace lcm {
class LogFile;
}

namespace dlc {

/// Where one event of an LCM log file is, and when it was recorded.
struct LogEventPlace {
  std::int64_t number = -1;       ///< the event number lcm-logger wrote in its header
  std::int64_t byte_offset = -1;  ///< where its header begins in the file
  std::int64_t utime = 0;         ///< its timestamp: when lcm-logger received it [us, epoch]
  std::string channel;            ///< the channel it was recorded on

  /// "event N at byte B", for a message naming it.
  std::string ToString() const;
};

/// A recorded run played back as a bus, in the log's own time: an LCM log file (lcm-logger's
/// format, read with LCM's own reader, lcm::LogFile) whose events are handed to the handlers of
/// their channel in the order recorded, as if they had just arrived. Its clock is virtual: Now()
/// is the current event's timestamp, and timers (ScheduleAt) run when the log reaches their
/// time, so an endpoint driven on it (EndpointDriver) sees the run as it happened. What is
/// published goes nowhere (counted): a replay speaks to no one.
///
/// Run() reads on until Stop(), or the end of the log; then the timers due within `drain` of
/// the last event run (an endpoint's last heartbeats), and Run() returns true ("ended before
/// stopped": the log ran out). A log cut short (its last event incomplete) reads as far as its
/// last whole event; cut_short() says so.
class LcmLogBus final : public Bus {
 public:
  /// How long after the last event timers still run at the end of the log.
  static constexpr std::chrono::seconds kDefaultDrain{1};

  /// Opens `path` for reading. Throws std::runtime_error naming it when it cannot be read or
  /// is not an LCM log (its first bytes are not an event's).
  explicit LcmLogBus(const std::string& path, Duration drain = kDefaultDrain);
  ~LcmLogBus() override;

  /// The current event's time (before the first one is read: the first event's), or a timer's
  /// while it runs.
  TimePoint Now() const override { return now_; }
  TimerId ScheduleAt(TimePoint when, std::function<void()> callback) override;
  void Cancel(TimerId id) override;
  /// Plays the log on from where it is (see the class). Returns true when the log ran out,
  /// false when Stop() ended it.
  bool Run() override;
  void Stop() override { stop_requested_ = true; }
  /// "lcm-log:PATH".
  std::string url() const override { return "lcm-log:" + path_; }

  /// Called after each event has been handed to its channel's handlers (also for events of a
  /// channel nobody subscribed), with where it is.
  void SetAfterEachEvent(std::function<void(const LogEventPlace&)> hook) {
    after_event_ = std::move(hook);
  }
  /// The event being handed out (during a handler or the after-event hook), or the last one.
  const LogEventPlace& place() const { return place_; }
  /// The current time as wall-clock nanoseconds since the epoch: the recorded run's, for the
  /// checks of an AuthenticatingBus that judge a message by its writer's clock.
  std::int64_t WallClockNanos() const;

  /// Events read so far.
  long events_read() const { return events_read_; }
  /// Messages published on this bus (and dropped).
  long published() const { return published_; }
  /// True once the log has been read to its end.
  bool at_end() const { return at_end_; }
  /// True when, at the end, bytes are left that make no whole event: the log was cut short
  /// (e.g. its recorder killed); cut_at() is where the incomplete event begins.
  bool cut_short() const { return at_end_ && cut_at_ >= 0; }
  /// When cut_short(): the byte offset where the bytes that make no whole event begin (the end
  /// of the last whole event); -1 otherwise.
  std::int64_t cut_at() const { return cut_at_; }
  /// The file's size in bytes.
  std::int64_t file_size() const { return file_size_; }
  /// The log file, as given.
  const std::string& path() const { return path_; }

 private:
  bool DoPublish(const std::string& channel, const void* data, std::size_t size) override;
  void DoSubscribe(const std::string& channel, RawHandler handler) override;
  // Runs every timer due at or before `until`, in time order, each at its own time.
  void RunTimersUntil(TimePoint until);
  // Reads the next event into place_ and the buffer; false at the end of the log.
  bool ReadEvent();

  std::string path_;
  Duration drain_;
  std::unique_ptr<lcm::LogFile> log_;
  std::int64_t file_size_ = 0;
  TimePoint now_{};
  LogEventPlace place_;
  std::vector<std::uint8_t> data_;
  bool have_event_ = false;  // place_/data_ hold an event read but not yet handed out
  bool at_end_ = false;
  std::int64_t cut_at_ = -1;
  bool stop_requested_ = false;
  long events_read_ = 0;
  long published_ = 0;
  std::map<std::string, std::vector<RawHandler>> subscriptions_;
  // Timers by (time, id): run in time order, ties in the order scheduled.
  std::map<std::pair<TimePoint, TimerId>, std::function<void()>> timers_;
  std::map<TimerId, TimePoint> timer_times_;
  TimerId next_timer_ = 1;
  std::function<void(const LogEventPlace&)> after_event_;
};

}  // namespace dlc
