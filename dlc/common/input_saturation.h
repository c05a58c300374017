#pragma once

namespace dlc {

/// What an actuator of limit `limit` applies of the input `u`: u clipped to [-limit, limit]
/// (limits.saturate_input); `limit` <= 0 is no limit, and u is returned as it is, bit for bit.
/// The plant clips with it, and a lock-step agent, which gets no history, clips its own record
/// of what was applied with it, so that both learn from the same input.
inline double SaturateInput(double u, double limit) {
  if (!(limit > 0.0)) return u;
  if (u > limit) return limit;
  if (u < -limit) return -limit;
  return u;  // NaN too: it is refused where inputs are checked, not hidden here
}

}  // namespace dlc
