#pragma once

// The coordinator's DLC_REPETITION message as the endpoint tests send it by hand.

#include <cstdint>

#include "dlc/repetition_t.hpp"

namespace dlc {
namespace test {

/// A repetition_t of `session` for repetition `rep` of `steps` samples of `sample_time` s in
/// `phase` (repetition_t::START, END or STOP); utime stays 0.
inline repetition_t RepetitionMessage(int64_t session, int rep, int steps, int8_t phase,
                                      double sample_time) {
  repetition_t m{};
  m.session = session;
  m.rep = rep;
  m.steps = steps;
  m.sample_time = sample_time;
  m.phase = phase;
  return m;
}

}  // namespace test
}  // namespace dlc
