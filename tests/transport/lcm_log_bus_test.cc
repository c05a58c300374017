// LcmLogBus: a log written with LCM's own writer (lcm::LogFile, as lcm-logger writes it) played
// back as a bus: events go to their channel's handlers in order, each with its number, byte
// offset (checked against the sizes of LCM's format) and time; timers run in the log's time
// between events; publishing goes nowhere; a log cut inside an event reads up to its last whole
// event and says where the cut is; a file that is no log is refused in one line.
#include "dlc/transport/lcm_log_bus.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "dlc/repetition_t.hpp"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

struct Written {
  std::string channel;
  std::int64_t utime;
  std::vector<std::uint8_t> data;
};

// Writes `events` with LCM's writer, numbered 0, 1, ... as lcm-logger numbers them.
void WriteLog(const std::string& path, const std::vector<Written>& events) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  for (std::size_t i = 0; i < events.size(); ++i) {
    lcm::LogEvent event;
    event.eventnum = static_cast<int64_t>(i);
    event.timestamp = events[i].utime;
    event.channel = events[i].channel;
    event.datalen = static_cast<int32_t>(events[i].data.size());
    event.data = const_cast<std::uint8_t*>(events[i].data.data());
    ASSERT_EQ(log.writeEvent(&event), 0);
  }
}

std::vector<std::uint8_t> Encoded(int rep) {
  repetition_t message{};
  message.session = 77;
  message.rep = rep;
  message.steps = 10;
  message.sample_time = 0.1;
  message.phase = repetition_t::START;
  std::vector<std::uint8_t> bytes(message.getEncodedSize());
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

class LcmLogBusTest : public ::testing::Test {
 protected:
  std::string path_ = (fs::temp_directory_path() /
                       ("lcm_log_bus_test_" + std::to_string(::getpid()) + ".lcm")).string();
  void TearDown() override { fs::remove(path_); }
};

TEST_F(LcmLogBusTest, HandsOutEventsInOrderWithTheirPlaceAndTime) {
  const std::int64_t t0 = 1'700'000'000'000'000;
  WriteLog(path_, {{"DLC_REPETITION", t0, Encoded(1)},
                   {"OTHER", t0 + 500, {1, 2, 3}},
                   {"DLC_REPETITION", t0 + 1000, Encoded(2)}});
  LcmLogBus bus(path_);
  EXPECT_EQ(bus.Now(), Bus::TimePoint(std::chrono::microseconds(t0)));
  std::vector<int> reps;
  std::vector<std::int64_t> numbers, offsets, times;
  bus.Subscribe<repetition_t>("DLC_REPETITION", [&](const repetition_t& m) {
    reps.push_back(m.rep);
    EXPECT_EQ(bus.WallClockNanos(), bus.place().utime * 1000);
  });
  bus.SetAfterEachEvent([&](const LogEventPlace& place) {
    numbers.push_back(place.number);
    offsets.push_back(place.byte_offset);
    times.push_back(place.utime);
  });
  EXPECT_TRUE(bus.Run());  // the log ran out
  EXPECT_EQ(reps, (std::vector<int>{1, 2}));
  EXPECT_EQ(numbers, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(times, (std::vector<std::int64_t>{t0, t0 + 500, t0 + 1000}));
  // LCM's format: a 28-byte header, the channel, the data.
  const std::int64_t first = 28 + 14 + static_cast<std::int64_t>(Encoded(1).size());
  EXPECT_EQ(offsets, (std::vector<std::int64_t>{0, first, first + 28 + 5 + 3}));
  EXPECT_EQ(bus.events_read(), 3);
  EXPECT_TRUE(bus.at_end());
  EXPECT_FALSE(bus.cut_short());
  EXPECT_EQ(bus.place().ToString(), "event 2 at byte " + std::to_string(first + 36));
}

TEST_F(LcmLogBusTest, TimersRunInTheLogsTimeBetweenEvents) {
  const std::int64_t t0 = 1'000'000;
  WriteLog(path_, {{"A", t0, {0}}, {"A", t0 + 10'000, {1}}, {"A", t0 + 20'000, {2}}});
  LcmLogBus bus(path_, std::chrono::milliseconds(5));
  std::vector<std::string> seen;
  bus.SubscribeRaw("A", [&](const std::uint8_t* data, std::size_t) {
    seen.push_back("event" + std::to_string(data[0]));
  });
  const auto at = [&](std::int64_t us) { return Bus::TimePoint(std::chrono::microseconds(us)); };
  bus.ScheduleAt(at(t0 + 15'000), [&] {
    EXPECT_EQ(bus.Now(), at(t0 + 15'000));
    seen.push_back("timer15");
  });
  const Bus::TimerId cancelled = bus.ScheduleAt(at(t0 + 5'000), [&] { seen.push_back("x"); });
  bus.Cancel(cancelled);
  bus.ScheduleAt(at(t0 + 24'000), [&] { seen.push_back("drained"); });  // within the drain
  bus.ScheduleAt(at(t0 + 26'000), [&] { seen.push_back("too late"); });
  EXPECT_TRUE(bus.Run());
  EXPECT_EQ(seen, (std::vector<std::string>{"event0", "event1", "timer15", "event2", "drained"}));
}

TEST_F(LcmLogBusTest, StopEndsRunAndPublishingGoesNowhere) {
  WriteLog(path_, {{"A", 1, {0}}, {"A", 2, {1}}, {"A", 3, {2}}});
  LcmLogBus bus(path_);
  int seen = 0;
  bus.SubscribeRaw("A", [&](const std::uint8_t*, std::size_t) {
    if (++seen == 2) bus.Stop();
  });
  EXPECT_TRUE(bus.PublishRaw("A", "x", 1));
  EXPECT_EQ(seen, 0);  // a replay speaks to no one, itself included
  EXPECT_EQ(bus.published(), 1);
  EXPECT_FALSE(bus.Run());  // stopped
  EXPECT_EQ(seen, 2);
  EXPECT_TRUE(bus.Run());  // resumes, and runs out
  EXPECT_EQ(seen, 3);
}

TEST_F(LcmLogBusTest, ACutLogReadsItsWholeEventsAndSaysWhereTheCutIs) {
  WriteLog(path_, {{"A", 1, {0}}, {"A", 2, std::vector<std::uint8_t>(100, 7)}});
  const auto size = static_cast<std::int64_t>(fs::file_size(path_));
  fs::resize_file(path_, size - 40);  // the second event's data cut
  LcmLogBus bus(path_);
  int seen = 0;
  bus.SubscribeRaw("A", [&](const std::uint8_t*, std::size_t) { ++seen; });
  EXPECT_TRUE(bus.Run());
  EXPECT_EQ(seen, 1);
  EXPECT_TRUE(bus.cut_short());
  EXPECT_EQ(bus.cut_at(), 28 + 1 + 1);
  EXPECT_EQ(bus.file_size(), size - 40);
}

TEST_F(LcmLogBusTest, AFileThatIsNoLogIsRefused) {
  std::ofstream(path_) << "this is not an LCM log, only text";
  try {
    LcmLogBus bus(path_);
    FAIL() << "a text file was read as a log";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an LCM log"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LcmLogBus("/nonexistent/run.lcm"), std::runtime_error);
}

}  // namespace
}  // namespace dlc
