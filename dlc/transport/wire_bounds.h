#pragma once

#include <cstddef>
#include <cstdint>

namespace dlc {

/// How the bytes of one message type are bounded, checked by Bus::Subscribe<Msg> before the
/// generated decoder sees them. LCM 1.3.1's decoders trust the element counts they read: a count
/// of 2^28 doubles overflows their int length check and reads past the buffer, and counts of
/// 10^7..10^8 allocate that much before noticing the datagram is short. So a specialization
/// must answer, from the bytes alone and without allocating, whether `size` bytes can be
/// exactly one Msg: the fingerprint, then every variable-length array's count non-negative and
/// its encoded size (computed in 64 bits) within the bytes present.
///
///   template <> struct WireBounds<my_t> {
///     static bool Check(const std::uint8_t* data, std::size_t size);
///   };
///
/// The primary template is only declared: a type nobody bounded does not compile, so there is
/// no unchecked decode by omission. dlc/transport/lcm_wire_bounds.h bounds the dlc types.
template <class Msg>
struct WireBounds;

/// Readers of LCM's wire format (big-endian), for WireBounds specializations.
namespace wire {

/// The big-endian int32 at `offset`. Precondition: offset + 4 <= the buffer's size.
inline std::int32_t ReadInt32(const std::uint8_t* data, std::size_t offset) {
  const std::uint32_t v = (std::uint32_t{data[offset]} << 24) |
                          (std::uint32_t{data[offset + 1]} << 16) |
                          (std::uint32_t{data[offset + 2]} << 8) | std::uint32_t{data[offset + 3]};
  return static_cast<std::int32_t>(v);
}

/// The big-endian int64 at `offset`. Precondition: offset + 8 <= the buffer's size.
inline std::int64_t ReadInt64(const std::uint8_t* data, std::size_t offset) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | data[offset + i];
  return static_cast<std::int64_t>(v);
}

/// True when the datagram starts with Msg's 8-byte fingerprint.
template <class Msg>
bool HasFingerprint(const std::uint8_t* data, std::size_t size) {
  return size >= 8 && ReadInt64(data, 0) == Msg::getHash();
}

/// The bounds of a type without variable-length arrays: its fingerprint and exactly its one
/// encoded size.
template <class Msg>
struct FixedSize {
  /// True when `size` is Msg's encoded size and the bytes start with its fingerprint.
  static bool Check(const std::uint8_t* data, std::size_t size) {
    // Msg{}'s size is computed from the field types only (there is no count to read).
    static const std::size_t kSize = static_cast<std::size_t>(Msg{}.getEncodedSize());
    return size == kSize && HasFingerprint<Msg>(data, size);
  }
};

/// Walks an encoded message of fixed fields and int32-counted arrays, in the order of its .lcm
/// definition, without reading past `size` or allocating; every count is checked >= 0 and every
/// length computed in 64 bits. Starts after the fingerprint. A WireBounds<Msg>::Check is then:
///
///   wire::Walker w(data, size);
///   return HasFingerprint<Msg>(data, size) && w.Fixed(20) && w.Counted(8) && w.AtEnd();
class Walker {
 public:
  /// Walks the `size` bytes at `data`, which must outlive it.
  Walker(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  /// Skips `bytes` of fixed fields; false when they are not all there.
  bool Fixed(std::uint64_t bytes) {
    if (at_ + bytes > size_) return false;
    at_ += bytes;
    return true;
  }
  /// Reads an int32 count n >= 0, then skips n elements of `bytes_per_element` (the sum over
  /// every array of that count, e.g. 16 for two double arrays); false when it cannot.
  bool Counted(std::uint64_t bytes_per_element) {
    if (at_ + 4 > size_) return false;
    const std::int64_t count = ReadInt32(data_, at_);
    if (count < 0) return false;
    at_ += 4;
    return Fixed(bytes_per_element * static_cast<std::uint64_t>(count));
  }
  /// True when exactly every byte was walked.
  bool AtEnd() const { return at_ == size_; }

 private:
  const std::uint8_t* data_;
  std::uint64_t size_;
  std::uint64_t at_ = 8;  // after the fingerprint
};

}  // namespace wire
}  // namespace dlc
