// TextBuffer: the CSVs' writer. Doubles in their shortest round-trip form, integers and text.

#include "dlc/common/text_buffer.h"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "dlc/common/text_format.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using test::Bits;

TEST(TextBufferTest, WritesTextIntegersAndShortestDoubles) {
  TextBuffer out;
  out << "rep" << ',' << 51 << ',' << -7L << ',' << std::string("x") << ',' << 0.1 << ','
      << 1e-300 << ',' << -0.0 << ',' << 0.30000000000000004 << ',' << 1.0;
  EXPECT_EQ(out.str(), "rep,51,-7,x,0.1,1e-300,-0,0.30000000000000004,1");
  EXPECT_EQ(out.Release(), "rep,51,-7,x,0.1,1e-300,-0,0.30000000000000004,1");
  EXPECT_EQ(out.size(), 0u);
}

TEST(TextBufferTest, EveryDoubleReadsBackBitForBit) {
  const double values[] = {1.0 / 3.0, -2.0 / 3.0, 5e-324, DBL_MIN, DBL_MIN / 3, DBL_MAX,
                           -DBL_MAX,  1e22,       1e23,   0.0,     -0.0,        M_PI,
                           std::nextafter(1.0, 2.0), 123456789.0123};
  for (const double value : values) {
    TextBuffer out;
    out << value;
    EXPECT_EQ(Bits(std::strtod(out.str().c_str(), nullptr)), Bits(value)) << out.str();
    EXPECT_EQ(out.str(), FormatShortest(value));
    EXPECT_LE(out.size(), 24u) << out.str();
  }
}

TEST(TextBufferTest, InfinitiesAndNanReadBack) {
  TextBuffer out;
  out << std::numeric_limits<double>::infinity() << ' '
      << -std::numeric_limits<double>::infinity() << ' '
      << std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(out.str(), "inf -inf nan");
}

}  // namespace
}  // namespace dlc
