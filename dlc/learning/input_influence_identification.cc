#include "dlc/learning/input_influence_identification.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "dlc/common/bit_identical.h"
#include "dlc/common/text_format.h"
#include "dlc/storage/record_format.h"

namespace dlc {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();  // 2^-52

}  // namespace

InputInfluenceIdentification::Next InputInfluenceIdentification::Observe(
    const Eigen::VectorXd& applied, const Eigen::VectorXd& error, double first_output,
    double probe, const std::string& key) {
  if (identified()) throw std::logic_error("InputInfluenceIdentification: already identified");
  ++repetitions_;
  Next next;
  if (repetitions_ == 1) {
    // The reference: u¹ as it was applied, its error, its y(1).
    reference_input_ = applied;
    reference_error_ = error;
    reference_output_ = first_output;
  } else {
    const double input_step = applied(0) - reference_input_(0);
    if (input_step != 0.0) {
      const double output_step = first_output - reference_output_;
      const double estimate = output_step / input_step;
      const double resolution =
          0.5 * kEpsilon * (std::abs(first_output) + std::abs(reference_output_)) /
              std::abs(input_step) +
          2.0 * kEpsilon * std::abs(estimate);
      if (!std::isfinite(estimate) || std::abs(estimate) <= resolution) {
        throw std::runtime_error(
            key + ": identify found no influence of u(0) on y(1) (the probe " +
            FormatNumber(input_step) + " moved y(1) by " + FormatNumber(output_step) +
            ", within the resolution of the difference): this axis's input does not reach its "
            "output in one sample; give its gain, or use rule matrix");
      }
      estimate_ = estimate;
      uncertainty_ = resolution;
      next.learn_input = std::move(reference_input_);
      next.learn_error = std::move(reference_error_);
      reference_input_ = Eigen::VectorXd();
      reference_error_ = Eigen::VectorXd();
      reference_output_ = 0.0;
      return next;
    }
    // The plant held u(0) (it came late): nothing was probed; play the probe again.
  }
  next.probe_input = reference_input_;
  next.probe_input(0) += probe;
  return next;
}

std::string InputInfluenceIdentification::Line(int axis, double probe, double gain,
                                               std::optional<double> odd_gain,
                                               const std::string& rule) const {
  const std::string i = std::to_string(axis);
  std::string line = "axis " + i + ": identified C_" + i + "B_" + i + " = " +
                     FormatNumber(estimate(), 9) + " ± " + FormatNumber(uncertainty(), 2) + " in " +
                     std::to_string(repetitions()) + " repetitions (probe " +
                     FormatNumber(probe) + " on u(0)); gain ";
  line += odd_gain ? FormatNumber(gain, 9) + " at even steps, " + FormatNumber(*odd_gain, 9) +
                         " at odd"
                   : FormatNumber(gain, 9);
  return line + " (rule " + rule + ")";
}

void InputInfluenceIdentification::AppendTo(RecordWriter& file) const {
  file.Field(kFirstItem, repetitions_);
  if (estimate_) {
    file.Field("identified", 1, *estimate_, uncertainty_);
  } else {
    file.Field("identified", 0);
  }
  file.Field("reference_output", reference_output_);
  file.Vector("reference_input", reference_input_);
  file.Vector("reference_error", reference_error_);
}

InputInfluenceIdentification InputInfluenceIdentification::ReadFrom(RecordReader& file,
                                                                    long steps) {
  InputInfluenceIdentification identification;
  identification.repetitions_ = static_cast<int>(file.Count(kFirstItem));
  RecordLine identified = file.Item("identified", "<0 or 1> [<estimate> <uncertainty>]");
  const long flag = identified.Count();
  if (flag > 1) identified.Fail("expected 0 or 1");
  if (flag == 1) {
    identification.estimate_ = identified.Real();
    identification.uncertainty_ = identified.Real();
  }
  identified.ExpectEnd();
  identification.reference_output_ = file.Real("reference_output");
  // Kept from the reference until identified; let go then.
  const long kept = identification.identified() || identification.repetitions_ == 0 ? 0 : steps;
  for (Eigen::VectorXd* vector :
       {&identification.reference_input_, &identification.reference_error_}) {
    const char* name = vector == &identification.reference_input_ ? "reference_input"
                                                                 : "reference_error";
    const long size = file.Count(name);
    if (size != kept) {
      file.Fail(std::string(name) + " has " + std::to_string(size) + " entries, expected " +
                std::to_string(kept));
    }
    *vector = file.Values(name, size);
  }
  return identification;
}

bool operator==(const InputInfluenceIdentification& a, const InputInfluenceIdentification& b) {
  return a.repetitions_ == b.repetitions_ && a.estimate_.has_value() == b.estimate_.has_value() &&
         (!a.estimate_ || DoubleBits(*a.estimate_) == DoubleBits(*b.estimate_)) &&
         DoubleBits(a.uncertainty_) == DoubleBits(b.uncertainty_) &&
         DoubleBits(a.reference_output_) == DoubleBits(b.reference_output_) &&
         BitIdentical(a.reference_input_, b.reference_input_) &&
         BitIdentical(a.reference_error_, b.reference_error_);
}

}  // namespace dlc
