// DatagramScript reads back what DatagramScriptWriter wrote, and makes a script of any bytes.
#include "fuzz/datagram_script.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace dlc {
namespace fuzz {
namespace {

const std::uint8_t* Bytes(const std::string& s) {
  return reinterpret_cast<const std::uint8_t*>(s.data());
}

TEST(DatagramScriptTest, ReadsBackWhatTheWriterWrote) {
  DatagramScriptWriter writer(0x2a);
  const std::vector<std::uint8_t> first = {1, 2, 3};
  const std::vector<std::uint8_t> second(300, 7);  // a length above one byte
  writer.Add(4, first);
  writer.Add(127, second, /*timer_first=*/true);
  writer.Add(0, {});
  const std::string& bytes = writer.bytes();
  ASSERT_EQ(bytes.size(), 1u + 3 + 3 + 3 + 300 + 3);

  DatagramScript script(Bytes(bytes), bytes.size(), 128);
  EXPECT_EQ(script.config(), 0x2a);
  ScriptedDatagram d;
  ASSERT_TRUE(script.Next(&d));
  EXPECT_EQ(d.channel, 4);
  EXPECT_FALSE(d.timer_first);
  EXPECT_EQ(std::vector<std::uint8_t>(d.data, d.data + d.size), first);
  ASSERT_TRUE(script.Next(&d));
  EXPECT_EQ(d.channel, 127);
  EXPECT_TRUE(d.timer_first);
  EXPECT_EQ(std::vector<std::uint8_t>(d.data, d.data + d.size), second);
  ASSERT_TRUE(script.Next(&d));
  EXPECT_EQ(d.channel, 0);
  EXPECT_EQ(d.size, 0u);
  EXPECT_FALSE(script.Next(&d));
}

TEST(DatagramScriptTest, AnyBytesAreAScript) {
  // Channel 9 of 4 is channel 1; the length says 0x0105 but only 2 bytes follow.
  const std::string bytes = {'\x05', '\x89', '\x01', '\x05', 'a', 'b'};
  DatagramScript script(Bytes(bytes), bytes.size(), 4);
  EXPECT_EQ(script.config(), 5);
  ScriptedDatagram d;
  ASSERT_TRUE(script.Next(&d));
  EXPECT_EQ(d.channel, 1);
  EXPECT_TRUE(d.timer_first);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(d.data), d.size), "ab");
  EXPECT_FALSE(script.Next(&d));

  // A tag without its length: one empty datagram. Nothing at all: no datagram.
  const std::string tag_only = {'\x00', '\x03'};
  DatagramScript short_script(Bytes(tag_only), tag_only.size(), 2);
  ASSERT_TRUE(short_script.Next(&d));
  EXPECT_EQ(d.channel, 1);
  EXPECT_EQ(d.size, 0u);
  EXPECT_FALSE(short_script.Next(&d));
  DatagramScript empty(nullptr, 0, 2);
  EXPECT_EQ(empty.config(), 0);
  EXPECT_FALSE(empty.Next(&d));
}

TEST(DatagramScriptTest, TheWriterRefusesWhatTheFormatCannotSay) {
  DatagramScriptWriter writer(0);
  EXPECT_THROW(writer.Add(128, {}), std::invalid_argument);
  EXPECT_THROW(writer.Add(0, std::vector<std::uint8_t>(65536)), std::invalid_argument);
}

}  // namespace
}  // namespace fuzz
}  // namespace dlc
