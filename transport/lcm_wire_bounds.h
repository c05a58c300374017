#pragma once

#include <cstddef>
#include <cstdint>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "transport/wire_bounds.h"

namespace dlc {

// The bounds of every dlc message type (see transport/wire_bounds.h): include this header
// wherever Bus::Subscribe<Msg> is instantiated for one of them. Headers only, beside the
// generated types it bounds (transport/wire_bounds.h itself knows no LCM type).

template <>
struct WireBounds<repetition_t> : wire::FixedSize<repetition_t> {};
template <>
struct WireBounds<axis_output_t> : wire::FixedSize<axis_output_t> {};
template <>
struct WireBounds<axis_input_t> : wire::FixedSize<axis_input_t> {};
template <>
struct WireBounds<plant_status_t> : wire::FixedSize<plant_status_t> {};

/// axis_report_t (lcmtypes/axis_report_t.lcm): the fixed fields, num_samples, desired and
/// output (num_samples doubles each), num_inputs, input (num_inputs doubles). True only when
/// both counts are >= 0 and the message's encoded size is exactly `size`.
template <>
struct WireBounds<axis_report_t> {
  static bool Check(const std::uint8_t* data, std::size_t size) {
    // Offsets after the fingerprint, in the order of lcmtypes/axis_report_t.lcm: utime, session
    // (int64), rep, axis (int32), max_abs_error, rms_error (double). wire_bounds_test checks them
    // against the generated encoder, so a changed .lcm cannot drift silently.
    constexpr std::uint64_t kNumSamplesAt = 8 + 8 + 8 + 4 + 4 + 8 + 8;
    if (!wire::HasFingerprint<axis_report_t>(data, size)) return false;
    // 64-bit arithmetic: 2 * 8 * (2^31 - 1) does not fit an int, which is how LCM's own check
    // is fooled.
    const std::uint64_t available = size;
    if (available < kNumSamplesAt + 4) return false;
    const std::int64_t num_samples = wire::ReadInt32(data, kNumSamplesAt);
    if (num_samples < 0) return false;
    const std::uint64_t num_inputs_at =
        kNumSamplesAt + 4 + 2 * 8 * static_cast<std::uint64_t>(num_samples);
    if (available < num_inputs_at + 4) return false;
    const std::int64_t num_inputs = wire::ReadInt32(data, num_inputs_at);
    if (num_inputs < 0) return false;
    return available == num_inputs_at + 4 + 8 * static_cast<std::uint64_t>(num_inputs);
  }
};

}  // namespace dlc
