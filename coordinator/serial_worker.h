#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace dlc {

/// One job at a time on a thread of its own: the coordinator records repetition j in its
/// journal (the block and its fdatasync) on one while its event loop goes on with j + 1, and
/// appends j's CSV rows on another, so that neither the disk's latency nor the formatting holds
/// up the next repetition's messages. Post() hands over a job, Wait() waits for it and rethrows
/// what it threw; at most one job is pending, which is the bound docs/protocol.md §5.4 sets
/// (the journal's record of j durable before START(j + 2)). Not copyable; the destructor waits
/// for the pending job and ends the thread.
class SerialWorker {
 public:
  SerialWorker();
  ~SerialWorker();
  SerialWorker(const SerialWorker&) = delete;
  SerialWorker& operator=(const SerialWorker&) = delete;

  /// Runs `job` on the worker thread. Precondition: no job pending (Wait() returned since the
  /// last Post()); throws std::logic_error otherwise.
  void Post(std::function<void()> job);
  /// Returns once no job is pending. Rethrows, once, the exception the last job ended with.
  void Wait();
  /// Wait() that never throws: for the way out after another error (what the job threw is
  /// dropped; the caller reports its own).
  void WaitQuietly() noexcept;

 private:
  void Loop();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> job_;  // handed over, not yet taken by the thread
  bool pending_ = false;       // a job handed over and not finished
  bool stopping_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace dlc
