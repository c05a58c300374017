#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "dlc/analysis/digital_filter.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {

/// `axes.N.q_filter`: the axis's Q-filter, u^{j+1} = Q(u^j + L e^j) with Q applied zero-phase
/// (ZeroPhaseFilter: scipy.signal.filtfilt). Either a Butterworth low-pass,
/// `{order: N, cutoff: Wn}` (scipy.signal.butter(N, Wn), Wn a fraction of the Nyquist
/// frequency), or FIR taps, `{taps: [b0, b1, ...]}`.
struct QFilterSpec {
  int order = 0;        ///< Butterworth order, 1..kMaxButterworthOrder; 0 for taps
  double cutoff = 0.0;  ///< Butterworth cutoff, 0 < cutoff < 1 (of Nyquist)
  Eigen::VectorXd taps;  ///< FIR taps when order is 0: non-empty, finite

  /// The filter's b and a (ButterworthLowPass or FirFilter).
  DigitalFilter Filter() const;
  /// The shortest repetition it can filter: 3·max(len(a), len(b)) + 1 samples (filtfilt's
  /// padlen + 1).
  int min_steps() const;
  /// E.g. "Butterworth order 2, cutoff 0.2" or "FIR 3 taps".
  std::string Describe() const;
};

/// The keys of a q_filter map.
extern const std::vector<std::string> kQFilterKeys;

/// Reads a q_filter map, refusing in one line naming the key and the allowed range: an order
/// outside 1..kMaxButterworthOrder, a cutoff outside (0, 1), taps empty or not finite, taps
/// together with order or cutoff, an order without a cutoff or the reverse.
QFilterSpec ReadQFilter(const MapView& q_filter);

/// Refuses (through `reporter`, naming `key`) a filter that needs more samples than the p of a
/// repetition: filtfilt's "the input must be longer than padlen", with p and the minimum.
void RequireQFilterFits(const QFilterSpec& spec, int steps, const Reporter& reporter,
                        const std::string& key);

}  // namespace dlc
