#pragma once

#include <cstddef>
#include <cstdint>

#include "dlc/axis_history_t.hpp"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/axis_table_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/transport/message_auth.h"
#include "dlc/transport/wire_bounds.h"

namespace dlc {

// The bounds of every dlc message type (see dlc/transport/wire_bounds.h): include this header
// wherever Bus::Subscribe<Msg> is instantiated for one of them. Headers only, beside the
// generated types it bounds (dlc/transport/wire_bounds.h itself knows no LCM type).

template <>
struct WireBounds<repetition_t> : wire::FixedSize<repetition_t> {};
template <>
struct WireBounds<axis_output_t> : wire::FixedSize<axis_output_t> {};
template <>
struct WireBounds<axis_input_t> : wire::FixedSize<axis_input_t> {};
// The variable-size types, walked field by field in the order of their .lcm definition (int64 8,
// int32 4, double 8, int8 1 bytes). wire_bounds_test checks every walk against the generated
// encoder, so a changed .lcm cannot drift silently. Every type ends with its auth_t trailer.
/// The auth_t trailer that ends every type [bytes].
constexpr std::uint64_t kTrailer = AuthTrailer::kSize;

/// plant_status_t: utime, session, rep, step, state, ignored, retransmissions, restarts;
/// num_axes, misses[num_axes] (int32) and applied_digest[num_axes] (int64); total_misses,
/// steps_timed, 3 doubles, overruns; auth.
template <>
struct WireBounds<plant_status_t> {
  /// True when `size` bytes can be exactly one plant_status_t (see WireBounds).
  static bool Check(const std::uint8_t* data, std::size_t size) {
    wire::Walker w(data, size);
    return wire::HasFingerprint<plant_status_t>(data, size) && w.Fixed(8 + 8 + 4 + 4 + 1 + 8 + 8 + 8) &&
           w.Counted(4 + 8) && w.Fixed(8 + 8 + 3 * 8 + 8 + kTrailer) && w.AtEnd();
  }
};

/// axis_report_t: utime, session, rep, axis, max_abs_error, rms_error; num_samples, desired and
/// output (doubles); num_inputs, input (double) and held (int8). 64-bit arithmetic: 2 * 8 *
/// (2^31 - 1) does not fit an int, which is how LCM's own check is fooled.
template <>
struct WireBounds<axis_report_t> {
  /// True when `size` bytes can be exactly one axis_report_t (see WireBounds).
  static bool Check(const std::uint8_t* data, std::size_t size) {
    wire::Walker w(data, size);
    return wire::HasFingerprint<axis_report_t>(data, size) && w.Fixed(8 + 8 + 4 + 4 + 8 + 8) &&
           w.Counted(8 + 8) && w.Counted(8 + 1) && w.Fixed(kTrailer) && w.AtEnd();
  }
};

/// axis_table_t: utime, session, rep; num_inputs, input (double).
template <>
struct WireBounds<axis_table_t> {
  /// True when `size` bytes can be exactly one axis_table_t (see WireBounds).
  static bool Check(const std::uint8_t* data, std::size_t size) {
    wire::Walker w(data, size);
    return wire::HasFingerprint<axis_table_t>(data, size) && w.Fixed(8 + 8 + 4) && w.Counted(8) &&
           w.Fixed(kTrailer) && w.AtEnd();
  }
};

/// axis_history_t: utime, session, rep; num_samples, position and velocity (doubles);
/// num_inputs, input (double) and held (int8); nonce.
template <>
struct WireBounds<axis_history_t> {
  /// True when `size` bytes can be exactly one axis_history_t (see WireBounds).
  static bool Check(const std::uint8_t* data, std::size_t size) {
    wire::Walker w(data, size);
    return wire::HasFingerprint<axis_history_t>(data, size) && w.Fixed(8 + 8 + 4) &&
           w.Counted(8 + 8) && w.Counted(8 + 1) && w.Fixed(8 + kTrailer) && w.AtEnd();
  }
};

}  // namespace dlc
