#include "dlc/transport/timer_queue.h"

namespace dlc {

TimerQueue::TimerId TimerQueue::Schedule(TimePoint when, std::function<void()> callback) {
  const TimerId id = next_id_++;
  due_order_.emplace(Key{when, id}, std::move(callback));
  by_id_.emplace(id, when);
  return id;
}

void TimerQueue::Cancel(TimerId id) {
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) return;
  due_order_.erase(Key{it->second, id});
  by_id_.erase(it);
}

std::optional<TimerQueue::TimePoint> TimerQueue::earliest() const {
  if (due_order_.empty()) return std::nullopt;
  return due_order_.begin()->first.first;
}

std::vector<TimerQueue::TimerId> TimerQueue::DueAt(TimePoint now) const {
  std::vector<TimerId> due;
  for (auto it = due_order_.begin(); it != due_order_.end() && it->first.first <= now; ++it) {
    due.push_back(it->first.second);
  }
  return due;
}

std::optional<std::function<void()>> TimerQueue::Take(TimerId id) {
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) return std::nullopt;
  const auto entry = due_order_.find(Key{it->second, id});
  std::function<void()> callback = std::move(entry->second);
  due_order_.erase(entry);
  by_id_.erase(it);
  return callback;
}

}  // namespace dlc
