#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

namespace dlc {

/// Writes the text of `value` from `out` on and returns its end; `out` has room for
/// kNumberTextCapacity characters. E.g. WriteShortest (text_buffer.h), WriteHexFloat
/// (dlc/storage/durable_file.h).
using NumberFormat = char* (*)(double value, char* out);
/// Room for one number's text, in any NumberFormat.
inline constexpr int kNumberTextCapacity = 32;

/// Appends to `text` each of the `size` values as `format` writes it, followed by `separator`
/// (formatted a few kilobytes at a time on the stack: no per-number append, no zero-filled room).
/// When `ends` is not null, ends[k] is set to where value k's text ends in `text` (at its
/// separator). Precondition: `ends` (when given) has room for `size`; `text` stays under 4 GB.
void AppendFormatted(const double* values, std::size_t size, NumberFormat format, char separator,
                     std::string& text, std::uint32_t* ends = nullptr);

/// The text of one vector as a FormattedVectorCache keeps it: each value's text followed by the
/// separator, e.g. "0x1p+0 0x1.8p+1 " (separator ' ') or "0x1p+0\n0x1.8p+1\n" ('\n').
class FormattedVector {
 public:
  /// How many values.
  std::size_t size() const { return ends_.size(); }
  /// Every value's text, each followed by separator().
  std::string_view text() const { return text_; }
  /// The text of value `k` alone (no separator). Precondition: k < size().
  std::string_view value(std::size_t k) const {
    const std::size_t begin = k == 0 ? 0 : ends_[k - 1] + 1;
    return std::string_view(text_).substr(begin, ends_[k] - begin);
  }
  /// What follows every value's text.
  char separator() const { return separator_; }

 private:
  friend class FormattedVectorCache;
  std::vector<std::uint64_t> bits_;  // the values' bits: what the text is of
  std::string text_;
  std::vector<std::uint32_t> ends_;  // where value k's text ends (at its separator)
  char separator_ = ' ';
};

/// The text of a vector written again and again unchanged (history.csv's y* and time columns,
/// the same in every repetition of a run): formatted once and reused for as long as it is asked
/// for with values of the very same bits. Reuse is never assumed: every Of() compares the
/// values' bits with those of the text kept (0.0 and -0.0 differ, a NaN matches only its own
/// payload), and formats anew on any difference, so its text is always the formatting of the
/// values given.
class FormattedVectorCache {
 public:
  /// Texts written by `format`, each value followed by `separator`.
  FormattedVectorCache(NumberFormat format, char separator)
      : format_(format), separator_(separator) {}

  /// The text of `values`: the kept one when it is of the very same bits, else formatted now
  /// (and kept in its place). Valid until the next Of().
  const FormattedVector& Of(const double* values, std::size_t size);
  /// The same for an Eigen vector.
  const FormattedVector& Of(const Eigen::VectorXd& values) {
    return Of(values.data(), static_cast<std::size_t>(values.size()));
  }

  /// What each Of() did so far: texts reused, and texts formatted.
  long hits() const { return hits_; }
  long misses() const { return misses_; }  ///< texts formatted

 private:
  NumberFormat format_;
  char separator_;
  FormattedVector kept_;
  bool keeps_ = false;  // kept_ holds a text (of no values, possibly)
  long hits_ = 0;
  long misses_ = 0;
};

}  // namespace dlc
