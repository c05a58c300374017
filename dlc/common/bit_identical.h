#pragma once

#include <cstdint>
#include <cstring>

#include <Eigen/Dense>

namespace dlc {

/// The bits of a double, for comparing values exactly (0.0 and -0.0 differ, a NaN equals
/// itself): what "the same bytes" means for a restart that must resume exactly.
inline std::uint64_t DoubleBits(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

/// True when `a` and `b` have the same size and every element the same bits (DoubleBits).
inline bool BitIdentical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    if (DoubleBits(a(k)) != DoubleBits(b(k))) return false;
  }
  return true;
}

}  // namespace dlc
