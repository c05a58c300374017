// WriteHexFloat (dlc/storage/durable_file.h), written by hand for speed, against the text it
// replaced as the independent truth: std::to_chars(chars_format::hex) of |value| after the sign
// and "0x", "inf"/"-inf", and printf's "nan %016" PRIx64 of the bits. Every edge, and millions
// of random bit patterns drawn so that every exponent, subnormals and short mantissas (trailing
// zero digits) are all hit often.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "dlc/storage/durable_file.h"
#include "tests/support/standard_number_text.h"

namespace dlc {
namespace {

double FromBits(std::uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// The text FormatHexFloat wrote before WriteHexFloat, from the standard library.
std::string Truth(double value) { return test::StandardHexFloat(value); }

std::string Written(double value) {
  char buffer[kHexFloatCapacity];
  const char* end = WriteHexFloat(value, buffer);
  EXPECT_LE(end - buffer, kHexFloatCapacity);
  return std::string(static_cast<const char*>(buffer), end);
}

TEST(WriteHexFloatTest, EveryEdgeIsTheStandardText) {
  const double inf = std::numeric_limits<double>::infinity();
  const double edges[] = {0.0,
                          -0.0,
                          1.0,
                          -1.0,
                          0.5,
                          3.0,
                          0.1,
                          -0.1,
                          std::numeric_limits<double>::denorm_min(),
                          -std::numeric_limits<double>::denorm_min(),
                          FromBits(0x000fffffffffffffull),  // the largest subnormal
                          FromBits(0x0008000000000000ull),  // a subnormal of one digit
                          std::numeric_limits<double>::min(),
                          std::numeric_limits<double>::max(),
                          -std::numeric_limits<double>::max(),
                          std::nextafter(1.0, 2.0),
                          std::nextafter(1.0, 0.0),
                          inf,
                          -inf,
                          std::numeric_limits<double>::quiet_NaN(),
                          -std::numeric_limits<double>::quiet_NaN(),
                          std::numeric_limits<double>::signaling_NaN(),
                          FromBits(0x7ff0000000000001ull),  // NaNs with payloads
                          FromBits(0xfff0000000000001ull),
                          FromBits(0x7fffffffffffffffull),
                          FromBits(0xfff8000000000abcull)};
  for (const double value : edges) EXPECT_EQ(Written(value), Truth(value));
  // Every power of two, from the smallest subnormal to the largest normal, and its negative.
  for (int exponent = -1074; exponent <= 1023; ++exponent) {
    const double power = std::ldexp(1.0, exponent);
    EXPECT_EQ(Written(power), Truth(power)) << exponent;
    EXPECT_EQ(Written(-power), Truth(-power)) << exponent;
  }
  EXPECT_EQ(Written(3.0), "0x1.8p+1");  // what the record format's documentation says
  EXPECT_EQ(Written(-0.0), "-0x0p+0");
}

TEST(WriteHexFloatTest, MillionsOfRandomBitPatternsAreTheStandardText) {
  std::mt19937_64 random(20261221);
  long compared = 0;
  for (int i = 0; i < 4000000; ++i) {
    std::uint64_t bits = random();
    switch (i % 4) {
      case 0:  // any pattern: every exponent alike
        break;
      case 1:  // a subnormal (or zero)
        bits &= 0x800fffffffffffffull;
        break;
      case 2:  // a short mantissa: trailing zero digits of every count
        bits &= ~((std::uint64_t{1} << (random() % 53)) - 1);
        break;
      case 3:  // near 1, the magnitudes of a run's numbers
        bits = (bits & 0x800fffffffffffffull) | ((1003 + random() % 41) << 52);
        break;
    }
    const double value = FromBits(bits);
    const std::string written = Written(value);
    if (written != Truth(value)) {
      ADD_FAILURE() << "bits " << std::hex << bits << ": " << written << " != " << Truth(value);
      break;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 4000000);
}

TEST(WriteHexFloatTest, FormatHexFloatWritesTheSameText) {
  std::array<char, 48> buffer;
  for (const double value : {0.0, -2.5, 1e-310, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_EQ(std::string(FormatHexFloat(value, buffer)), Truth(value));
    EXPECT_EQ(FormatHexFloat(value), Truth(value));
  }
}

}  // namespace
}  // namespace dlc
