#include "dlc/scenario/q_filter_spec.h"

#include <algorithm>

#include "dlc/common/text_format.h"

namespace dlc {

const std::vector<std::string> kQFilterKeys = {"order", "cutoff", "taps"};

DigitalFilter QFilterSpec::Filter() const {
  return order > 0 ? ButterworthLowPass(order, cutoff) : FirFilter(taps);
}

int QFilterSpec::min_steps() const {
  const int length = order > 0 ? order + 1 : static_cast<int>(std::max<Eigen::Index>(taps.size(), 1));
  return 3 * length + 1;
}

std::string QFilterSpec::Describe() const {
  if (order > 0) {
    return "Butterworth order " + std::to_string(order) + ", cutoff " + FormatNumber(cutoff, 6);
  }
  return "FIR " + std::to_string(taps.size()) + " taps";
}

QFilterSpec ReadQFilter(const MapView& map) {
  map.RequireKnownKeys(kQFilterKeys);
  const Reporter& reporter = map.reporter();
  const std::string example = "give {order: 2, cutoff: 0.2} (Butterworth) or {taps: [0.25, 0.5, "
                              "0.25]} (FIR)";
  QFilterSpec spec;
  const bool has_taps = map.Has("taps");
  if (has_taps) {
    const YAML::Node taps = *map.Get("taps");
    if (!taps.IsSequence() || taps.size() == 0) {
      reporter.Fail(map.key("taps"), "must be a non-empty list of finite numbers, e.g. [0.25, "
                                     "0.5, 0.25] (got " + Describe(taps) + ")");
    }
    for (const char* butterworth_only : {"order", "cutoff"}) {
      if (map.Has(butterworth_only)) {
        reporter.Fail(map.key(butterworth_only), "taps give an FIR filter, order and cutoff a "
                                                 "Butterworth one: give one of them");
      }
    }
    // Vector() refuses an item that is not a finite number, naming it.
    spec.taps = map.Vector(taps, map.key("taps"));
    return spec;
  }
  if (!map.Has("order")) reporter.Fail(map.key("order"), "missing: " + example);
  if (!map.Has("cutoff")) reporter.Fail(map.key("cutoff"), "missing: " + example);
  spec.order = map.Int("order", 0);
  if (spec.order < 1 || spec.order > kMaxButterworthOrder) {
    reporter.Fail(map.key("order"), "must be 1.." + std::to_string(kMaxButterworthOrder) +
                                        " (got " + std::to_string(spec.order) + ")");
  }
  spec.cutoff = map.Double("cutoff", 0.0);
  if (!(spec.cutoff > 0.0 && spec.cutoff < 1.0)) {
    reporter.Fail(map.key("cutoff"), "must be 0 < cutoff < 1, a fraction of the Nyquist "
                                     "frequency (got " + FormatNumber(spec.cutoff, 12) + ")");
  }
  return spec;
}

void RequireQFilterFits(const QFilterSpec& spec, int steps, const Reporter& reporter,
                        const std::string& key) {
  if (steps >= spec.min_steps()) return;
  reporter.Fail(key, spec.Describe() + " filters zero-phase (filtfilt) only a repetition longer "
                     "than its padlen " + std::to_string(spec.min_steps() - 1) + ": p = " +
                     std::to_string(steps) + ", needs p >= " + std::to_string(spec.min_steps()) +
                     "; lower the order (or the taps), or sample finer");
}

}  // namespace dlc
