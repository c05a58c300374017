#pragma once

#include <cstdint>
#include <cstring>

#include <Eigen/Dense>

namespace dlc {

/// A fingerprint of a repetition's inputs u(0..p−1) as applied to one axis: FNV-1a 64 over each
/// value's bits, in order. The plant keeps one per axis and sends it with DONE
/// (plant_status_t.applied_digest); the coordinator compares it with the inputs of the agent's
/// report, so a report whose inputs are not the plant's record is never written as a result.
/// Equal digests mean equal bits (up to a 2^-64 collision; this guards against mistakes and
/// unsigned forgeries, not against a key holder, whose messages are trusted anyway).
class InputDigest {
 public:
  /// Adds the next input `u` (its 8 bytes, least significant first).
  void Add(double u) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &u, sizeof bits);
    for (int b = 0; b < 8; ++b) {
      hash_ ^= (bits >> (8 * b)) & 0xff;
      hash_ *= kPrime;
    }
  }
  /// The digest of the inputs added since construction or Reset().
  std::uint64_t value() const { return hash_; }
  /// Forgets every input: back to the digest of none.
  void Reset() { hash_ = kOffset; }

  /// The digest of `inputs` in order: what a digest to which each was added holds.
  static std::uint64_t Of(const Eigen::VectorXd& inputs) {
    InputDigest digest;
    for (Eigen::Index k = 0; k < inputs.size(); ++k) digest.Add(inputs(k));
    return digest.value();
  }

 private:
  static constexpr std::uint64_t kOffset = 14695981039346656037ULL;
  static constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t hash_ = kOffset;
};

}  // namespace dlc
