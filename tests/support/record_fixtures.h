#pragma once

// What the record files under tests/<layer>/data/ were written from: dlc at cb256b0 (before the
// shared record format, dlc/storage/record_format.h) wrote the oldest of them from these very
// numbers, and each later format's files are written from them too, so a test can show that
// today's code reads those files and writes the same bytes, or refuses a former format naming
// it.

#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dlc/common/bit_identical.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace test {

/// `n` numbers only a lossless format keeps: a third, -0, the smallest denormal, 1e300, both
/// infinities, a negative NaN with a payload, 0.1; repeating from the ninth on, times `scale`.
/// The NaN is a quiet one: a signaling NaN would come out quieted or not depending on whether
/// the compiler folds the product by 1.0.
inline Eigen::VectorXd AwkwardNumbers(int n, double scale) {
  const double values[] = {1.0 / 3.0,
                           -0.0,
                           std::numeric_limits<double>::denorm_min(),
                           1e300,
                           std::numeric_limits<double>::infinity(),
                           FromBits(0xfff8000000000123ull),
                           -std::numeric_limits<double>::infinity(),
                           0.1};
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v(k) = values[k % 8] * (k < 8 ? 1.0 : scale);
  return v;
}

/// The bytes of `values` as the record format stores a vector's values: each double's IEEE 754
/// binary64 bits, least significant byte first, built from the bits (not copied from memory).
inline std::string LittleEndianBytes(const Eigen::VectorXd& values) {
  std::string bytes;
  for (const double value : values) {
    const std::uint64_t bits = Bits(value);
    for (int b = 0; b < 8; ++b) bytes.push_back(static_cast<char>((bits >> (8 * b)) & 0xff));
  }
  return bytes;
}

/// The path of the fixture `name` in the source tree, e.g. "records/data/coordinator.journal".
inline std::string FixturePath(const std::string& name) {
  return std::string(DLC_SOURCE_DIR) + "/tests/" + name;
}

/// The bytes of the fixture `name` (a test failure when it cannot be read).
inline std::string FixtureBytes(const std::string& name) {
  std::ifstream in(FixturePath(name), std::ios::binary);
  EXPECT_TRUE(in) << "no fixture " << FixturePath(name);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace test
}  // namespace dlc
