// FormattedVectorCache: its text is always the formatting of the values asked for (the
// independent truth: each value formatted alone), reused only for values of the very same bits.

#include "dlc/common/formatted_vector_cache.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/common/text_buffer.h"

namespace dlc {
namespace {

// Each value formatted alone, each followed by `separator`.
std::string Expected(const Eigen::VectorXd& values, char separator) {
  std::string text;
  for (const double value : values) {
    char buffer[kNumberTextCapacity];
    text.append(buffer, WriteShortest(value, buffer)).push_back(separator);
  }
  return text;
}

double FromBits(std::uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

TEST(FormattedVectorCacheTest, TextIsEachValueFormattedAndFollowedByTheSeparator) {
  FormattedVectorCache cache(&WriteShortest, ',');
  Eigen::VectorXd values(5);
  values << 0.1, -0.0, 1e-300, 5e-324, 0.30000000000000004;
  const FormattedVector& text = cache.Of(values);
  EXPECT_EQ(text.text(), "0.1,-0,1e-300,5e-324,0.30000000000000004,");
  EXPECT_EQ(text.text(), Expected(values, ','));
  ASSERT_EQ(text.size(), 5u);
  EXPECT_EQ(text.value(0), "0.1");
  EXPECT_EQ(text.value(1), "-0");
  EXPECT_EQ(text.value(4), "0.30000000000000004");
  EXPECT_EQ(text.separator(), ',');
  EXPECT_EQ(cache.Of(Eigen::VectorXd()).text(), "");
}

TEST(FormattedVectorCacheTest, ReusedOnlyForTheVerySameBits) {
  FormattedVectorCache cache(&WriteShortest, '\n');
  Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(1001, 0.0, 1.0);
  values(3) = std::numeric_limits<double>::quiet_NaN();
  cache.Of(values);
  EXPECT_EQ(cache.Of(values).text(), Expected(values, '\n'));
  EXPECT_EQ(cache.hits(), 1);
  EXPECT_EQ(cache.misses(), 1);

  Eigen::VectorXd changed = values;
  changed(1000) = std::nextafter(1.0, 0.0);  // only the last value, one ulp off
  EXPECT_EQ(cache.Of(changed).text(), Expected(changed, '\n'));
  EXPECT_EQ(cache.misses(), 2);
  changed(1000) = 1.0;
  changed(0) = -0.0;  // equal to 0.0, not the same bits
  EXPECT_EQ(cache.Of(changed).value(0), "-0");
  EXPECT_EQ(cache.misses(), 3);
  changed(0) = 0.0;
  changed(3) = FromBits(0x7ff8000000000001ull);  // another NaN payload
  cache.Of(changed);
  EXPECT_EQ(cache.misses(), 4);
  EXPECT_EQ(cache.Of(values.head(1000)).text(), Expected(values.head(1000), '\n'));  // shorter
  EXPECT_EQ(cache.misses(), 5);
  EXPECT_EQ(cache.hits(), 1);
}

// An empty vector has no storage (a null data()); under UBSan a memcmp of it is an error
// (fuzz_and_sanitize's run).
TEST(FormattedVectorCacheTest, AnEmptyVectorIsTheEmptyTextAndReused) {
  FormattedVectorCache cache(&WriteShortest, '\n');
  const Eigen::VectorXd none;
  ASSERT_EQ(none.data(), nullptr);
  EXPECT_EQ(cache.Of(none).text(), "");
  EXPECT_EQ(cache.Of(none).text(), "");
  EXPECT_EQ(cache.hits(), 1);
  EXPECT_EQ(cache.Of(Eigen::VectorXd::Zero(1)).text(), "0\n");
  EXPECT_EQ(cache.misses(), 2);
}

}  // namespace
}  // namespace dlc
