// SerialWorker: the coordinator's recording thread (coordinator/serial_worker.h).
#include "coordinator/serial_worker.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace dlc {
namespace {

TEST(SerialWorkerTest, RunsEachJobOnItsOwnThreadAndWaitReturnsOnceItIsDone) {
  SerialWorker worker;
  std::thread::id ran_on;
  std::atomic<bool> done{false};
  worker.Post([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // still running at Wait()
    ran_on = std::this_thread::get_id();
    done = true;
  });
  worker.Wait();
  EXPECT_TRUE(done);
  EXPECT_NE(ran_on, std::this_thread::get_id());
  int runs = 0;
  for (int i = 0; i < 100; ++i) {
    worker.Post([&runs] { ++runs; });
    worker.Wait();
  }
  EXPECT_EQ(runs, 100);
}

TEST(SerialWorkerTest, WaitRethrowsWhatTheJobThrewOnce) {
  SerialWorker worker;
  worker.Post([] { throw std::runtime_error("journal: No space left on device"); });
  try {
    worker.Wait();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "journal: No space left on device");
  }
  EXPECT_NO_THROW(worker.Wait()) << "said once";
  worker.Post([] { throw std::runtime_error("again"); });
  EXPECT_NO_THROW(worker.WaitQuietly());
  EXPECT_NO_THROW(worker.Wait()) << "WaitQuietly dropped it";
}

TEST(SerialWorkerTest, APostWhileAJobIsPendingIsAProgrammingError) {
  SerialWorker worker;
  std::atomic<bool> release{false};
  worker.Post([&release] {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  EXPECT_THROW(worker.Post([] {}), std::logic_error);
  release = true;
  worker.Wait();
  EXPECT_NO_THROW(worker.Post([] {}));
}

TEST(SerialWorkerTest, TheDestructorWaitsForThePendingJob) {
  std::atomic<bool> done{false};
  {
    SerialWorker worker;
    worker.Post([&done] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      done = true;
    });
  }
  EXPECT_TRUE(done);
}

}  // namespace
}  // namespace dlc
