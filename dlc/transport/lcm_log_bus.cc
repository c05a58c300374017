#include "dlc/transport/lcm_log_bus.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

namespace dlc {

namespace {

// An event's header in LCM's log format: sync word, event number, timestamp, channel length,
// data length (then the channel and the data).
constexpr std::int64_t kEventHeaderSize = 4 + 8 + 8 + 4 + 4;

}  // namespace

std::string LogEventPlace::ToString() const {
  return "event " + std::to_string(number) + " at byte " + std::to_string(byte_offset);
}

LcmLogBus::LcmLogBus(const std::string& path, Duration drain) : path_(path), drain_(drain) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw std::runtime_error(path + ": cannot read the LCM log: " + std::strerror(errno));
  }
  file_size_ = static_cast<std::int64_t>(info.st_size);
  log_ = std::make_unique<lcm::LogFile>(path, "r");
  if (!log_->good()) {
    throw std::runtime_error(path + ": cannot open the LCM log: " + std::strerror(errno));
  }
  if (!ReadEvent()) {
    throw std::runtime_error(path + ": not an LCM log (no whole event at its beginning" +
                             std::string(file_size_ == 0 ? ": the file is empty" : "") +
                             "); give a file lcm-logger wrote, e.g. dlc launch --lcm-log");
  }
  now_ = TimePoint(std::chrono::microseconds(place_.utime));
}

LcmLogBus::~LcmLogBus() = default;

bool LcmLogBus::ReadEvent() {
  const std::int64_t end_of_last = place_.byte_offset < 0
                                       ? 0
                                       : place_.byte_offset + kEventHeaderSize +
                                             static_cast<std::int64_t>(place_.channel.size()) +
                                             static_cast<std::int64_t>(data_.size());
  const lcm::LogEvent* event = log_->readNextEvent();
  if (event == nullptr) {
    at_end_ = true;
    if (end_of_last < file_size_) cut_at_ = end_of_last;
    return false;
  }
  // The header's place, from where the reader stopped: it skips anything before a sync word.
  const std::int64_t after = static_cast<std::int64_t>(::ftello(log_->getFilePtr()));
  place_.number = event->eventnum;
  place_.utime = event->timestamp;
  place_.channel = event->channel;
  place_.byte_offset = after - kEventHeaderSize - static_cast<std::int64_t>(event->channel.size()) -
                       static_cast<std::int64_t>(event->datalen);
  const auto* bytes = static_cast<const std::uint8_t*>(event->data);
  data_.assign(bytes, bytes + event->datalen);
  have_event_ = true;
  ++events_read_;
  return true;
}

LcmLogBus::TimerId LcmLogBus::ScheduleAt(TimePoint when, std::function<void()> callback) {
  const TimerId id = next_timer_++;
  timers_.emplace(std::make_pair(when, id), std::move(callback));
  timer_times_.emplace(id, when);
  return id;
}

void LcmLogBus::Cancel(TimerId id) {
  const auto it = timer_times_.find(id);
  if (it == timer_times_.end()) return;
  timers_.erase(std::make_pair(it->second, id));
  timer_times_.erase(it);
}

void LcmLogBus::RunTimersUntil(TimePoint until) {
  while (!stop_requested_ && !timers_.empty() && timers_.begin()->first.first <= until) {
    const auto first = timers_.begin();
    const TimePoint when = first->first.first;
    const TimerId id = first->first.second;
    std::function<void()> callback = std::move(first->second);
    timers_.erase(first);
    timer_times_.erase(id);
    if (when > now_) now_ = when;  // time never runs backwards
    callback();
  }
}

bool LcmLogBus::Run() {
  if (stop_requested_) {
    stop_requested_ = false;
    return false;
  }
  while (!stop_requested_) {
    if (!have_event_ && (at_end_ || !ReadEvent())) break;
    const TimePoint when(std::chrono::microseconds(place_.utime));
    RunTimersUntil(when);
    if (stop_requested_) break;
    if (when > now_) now_ = when;
    have_event_ = false;
    const auto handlers = subscriptions_.find(place_.channel);
    if (handlers != subscriptions_.end()) {
      for (const RawHandler& handler : handlers->second) handler(data_.data(), data_.size());
    }
    if (after_event_) after_event_(place_);
  }
  if (!stop_requested_) RunTimersUntil(now_ + drain_);
  const bool stopped = stop_requested_;
  stop_requested_ = false;
  return !stopped;
}

std::int64_t LcmLogBus::WallClockNanos() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(now_.time_since_epoch()).count();
}

bool LcmLogBus::DoPublish(const std::string&, const void*, std::size_t) {
  ++published_;
  return true;
}

void LcmLogBus::DoSubscribe(const std::string& channel, RawHandler handler) {
  subscriptions_[channel].push_back(std::move(handler));
}

}  // namespace dlc
