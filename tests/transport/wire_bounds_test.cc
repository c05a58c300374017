// WireBounds: bytes are checked before LCM's generated decoder runs. A forged count (2^28
// doubles overflows LCM 1.3.1's int length check and reads past the buffer; 10^8 allocates
// gigabytes) is refused and counted, never decoded, never allocated; a genuine report after it
// is still delivered.
#include "dlc/transport/lcm_wire_bounds.h"

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/protocol/report_message.h"
#include "dlc/transport/in_memory_bus.h"

// The largest allocation since the last reset: proves no claimed size is ever allocated.
namespace {
std::atomic<std::size_t> largest_allocation{0};
}  // namespace

void* operator new(std::size_t size) {
  std::size_t seen = largest_allocation.load();
  while (size > seen && !largest_allocation.compare_exchange_weak(seen, size)) {
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace dlc {
namespace {

constexpr std::size_t kNumSamplesAt = 48;  // fingerprint 8, then 40 bytes of fixed fields

std::vector<std::uint8_t> Encode(const axis_report_t& message) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  EXPECT_EQ(message.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

axis_report_t Genuine(int steps) {
  AxisRepetitionReport r;
  r.rep = 1;
  r.axis = 0;
  r.desired = Eigen::VectorXd::LinSpaced(steps + 1, 0, 1);
  r.output = r.desired * 0.5;
  r.input = Eigen::VectorXd::Constant(steps, 0.25);
  return ToMessage(r, 7);
}

void PutInt32(std::vector<std::uint8_t>& bytes, std::size_t at, std::int32_t value) {
  const auto v = static_cast<std::uint32_t>(value);
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

// The forged datagram: a report with empty arrays, num_samples = `count` and 4 more
// bytes (60 in all), so a decoder that trusts the count reads far past them.
std::vector<std::uint8_t> ForgedSamples(std::int32_t count) {
  std::vector<std::uint8_t> bytes = Encode(Genuine(0));
  bytes.resize(60, 0);
  PutInt32(bytes, kNumSamplesAt, count);
  return bytes;
}

// A genuine report of p = 2 whose num_inputs says `count`.
std::vector<std::uint8_t> ForgedInputs(std::int32_t count) {
  std::vector<std::uint8_t> bytes = Encode(Genuine(2));
  PutInt32(bytes, kNumSamplesAt + 4 + 2 * 8 * 3, count);
  return bytes;
}

const std::vector<std::int32_t> kForgedCounts = {
    1 << 28, std::numeric_limits<std::int32_t>::max(), -1, 100000000, 10000000,
    std::numeric_limits<std::int32_t>::min(), 1 << 27, 3};

TEST(WireBoundsTest, TheOffsetsAreThoseOfTheGeneratedEncoder) {
  for (int steps : {0, 1, 5, 40}) {
    const std::vector<std::uint8_t> bytes = Encode(Genuine(steps));
    EXPECT_TRUE(WireBounds<axis_report_t>::Check(bytes.data(), bytes.size())) << steps;
    EXPECT_EQ(wire::ReadInt32(bytes.data(), kNumSamplesAt), steps + 1);
    EXPECT_EQ(wire::ReadInt32(bytes.data(), kNumSamplesAt + 4 + 16 * (steps + 1)), steps);
  }
}

TEST(WireBoundsTest, RefusesForgedCountsAndTruncatedOrPaddedReportsFromTheBytesAlone) {
  for (std::int32_t count : kForgedCounts) {
    const std::vector<std::uint8_t> samples = ForgedSamples(count);
    EXPECT_FALSE(WireBounds<axis_report_t>::Check(samples.data(), samples.size())) << count;
    const std::vector<std::uint8_t> inputs = ForgedInputs(count);
    EXPECT_FALSE(WireBounds<axis_report_t>::Check(inputs.data(), inputs.size())) << count;
  }
  const std::vector<std::uint8_t> bytes = Encode(Genuine(3));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_FALSE(WireBounds<axis_report_t>::Check(bytes.data(), n)) << "truncated to " << n;
  }
  std::vector<std::uint8_t> padded = bytes;
  padded.push_back(0);
  EXPECT_FALSE(WireBounds<axis_report_t>::Check(padded.data(), padded.size()));
  std::vector<std::uint8_t> foreign = bytes;
  foreign[0] ^= 1;  // another type's fingerprint
  EXPECT_FALSE(WireBounds<axis_report_t>::Check(foreign.data(), foreign.size()));
}

TEST(WireBoundsTest, FixedSizeTypesNeedExactlyTheirSizeAndFingerprint) {
  axis_output_t m{};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  EXPECT_TRUE(WireBounds<axis_output_t>::Check(bytes.data(), bytes.size()));
  EXPECT_FALSE(WireBounds<axis_output_t>::Check(bytes.data(), bytes.size() - 1));
  bytes.push_back(0);
  EXPECT_FALSE(WireBounds<axis_output_t>::Check(bytes.data(), bytes.size()));
  bytes.pop_back();
  EXPECT_FALSE(WireBounds<axis_input_t>::Check(bytes.data(), bytes.size()));  // not an input
}

TEST(WireBoundsTest, TheBusCountsForgedReportsAllocatesNothingForThemAndStillDeliversTheNext) {
  InMemoryNetwork net;
  InMemoryBus sender(net, "sender"), receiver(net, "receiver");
  std::vector<axis_report_t> delivered;
  receiver.Subscribe<axis_report_t>("AXIS0_REPORT",
                                    [&](const axis_report_t& m) { delivered.push_back(m); });
  long published = 0;
  largest_allocation = 0;
  for (std::int32_t count : kForgedCounts) {
    const std::vector<std::uint8_t> samples = ForgedSamples(count);
    const std::vector<std::uint8_t> inputs = ForgedInputs(count);
    sender.PublishRaw("AXIS0_REPORT", samples.data(), samples.size());
    sender.PublishRaw("AXIS0_REPORT", inputs.data(), inputs.size());
    published += 2;
  }
  const std::vector<std::uint8_t> genuine = Encode(Genuine(3));
  for (std::size_t n : {std::size_t{0}, std::size_t{7}, std::size_t{51}, genuine.size() - 1}) {
    sender.PublishRaw("AXIS0_REPORT", genuine.data(), n);  // truncated
    ++published;
  }
  net.RunUntil([] { return false; });
  EXPECT_LT(largest_allocation.load(), std::size_t{1} << 20);  // 2^28 doubles would be 2 GiB
  EXPECT_TRUE(delivered.empty());
  EXPECT_EQ(receiver.out_of_bounds(), published);
  EXPECT_EQ(receiver.decode_failures("AXIS0_REPORT"), published);

  ASSERT_TRUE(sender.Publish("AXIS0_REPORT", Genuine(3)));
  net.RunUntil([] { return false; });
  ASSERT_EQ(delivered.size(), 1u);
  EXPECT_EQ(delivered[0].num_samples, 4);
  EXPECT_EQ(delivered[0].output, Genuine(3).output);
  EXPECT_EQ(receiver.out_of_bounds(), published);
}

}  // namespace
}  // namespace dlc
