#include "coordinator/serial_worker.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <utility>

namespace dlc {

SerialWorker::SerialWorker(int nice_increment)
    : thread_([this, nice_increment] { Loop(nice_increment); }) {}

SerialWorker::~SerialWorker() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !pending_; });
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void SerialWorker::Post(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) throw std::logic_error("SerialWorker::Post: a job is pending (Wait() first)");
    job_ = std::move(job);
    pending_ = true;
  }
  changed_.notify_all();
}

void SerialWorker::Wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !pending_; });
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

void SerialWorker::WaitQuietly() noexcept {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !pending_; });
  failure_ = nullptr;
}

void SerialWorker::Loop(int nice_increment) {
  if (nice_increment > 0) {
    // This thread only (PRIO_PROCESS with a thread id). Best effort: a failure costs speed only.
    const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
    errno = 0;
    const int nice = ::getpriority(PRIO_PROCESS, tid);
    if (errno == 0) ::setpriority(PRIO_PROCESS, tid, nice + nice_increment);
  }
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return pending_ || stopping_; });
    if (!pending_) return;  // stopping, nothing pending
    const std::function<void()> job = std::exchange(job_, nullptr);
    lock.unlock();
    std::exception_ptr failure;
    try {
      job();
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    pending_ = false;
    failure_ = failure;
    changed_.notify_all();
  }
}

}  // namespace dlc
