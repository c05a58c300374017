#include "dlc/learning/input_influence_identification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "dlc/common/bit_identical.h"
#include "dlc/common/text_format.h"
#include "dlc/storage/record_format.h"

namespace dlc {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();  // 2^-52
constexpr double kNoiseDeviations = 3.0;  // the noise's part of the uncertainty: 3σ

}  // namespace

InputInfluenceIdentification::Next InputInfluenceIdentification::Observe(
    const Eigen::VectorXd& applied, const Eigen::VectorXd& error, const Eigen::VectorXd& outputs,
    double probe, const Keys& keys) {
  if (done()) throw std::logic_error("InputInfluenceIdentification: already done");
  ++repetitions_;
  Next next;
  switch (phase_) {
    case Phase::kReference:
      reference_outputs_ = outputs;
      reference_input_ = applied;
      reference_error_ = error;
      reference_output_ = outputs(1);
      reference_first_input_ = applied(0);
      phase_ = Phase::kProbe;
      break;
    case Phase::kProbe: {
      ++spent_;  // learned from through the reference, not itself
      const double step = applied(0) - reference_first_input_;
      if (step == 0.0) break;  // the plant held u(0) (it came late): play the probe again
      probe_output_ = outputs(1);
      probe_step_ = step;
      // y(0) depends on no input: a plant that repeats it bit for bit measures without noise.
      if (DoubleBits(outputs(0)) == DoubleBits(reference_outputs_(0))) return FirstEstimate(keys);
      phase_ = Phase::kRepeat;
      next.replay_input = reference_input_;
      return next;
    }
    case Phase::kRepeat: {
      ++spent_;
      if (applied(0) != reference_first_input_) {  // held: y(1) is not the reference's
        next.replay_input = reference_input_;
        return next;
      }
      // The noise from every sample whose inputs so far were the reference's: y(k) depends on
      // u(0..k-1) only.
      Eigen::Index same = 1;
      while (same < applied.size() && applied(same) == reference_input_(same)) ++same;
      const Eigen::VectorXd difference = outputs.head(same + 1) - reference_outputs_.head(same + 1);
      noise_ = std::sqrt(difference.squaredNorm() / (2.0 * static_cast<double>(same + 1)));
      reference_output_ = 0.5 * (reference_outputs_(1) + outputs(1));
      return FirstEstimate(keys);
    }
    case Phase::kLearning:
      if (learning_updates_ < kUpdatesBeforeRefining) {
        ++learning_updates_;
        return next;
      }
      // This repetition, near the desired path, is the refinement's base: the next two play its
      // u(0) + δ₂, then − δ₂. δ₂ is small (learning must then undo its transient); under noise
      // it grows until 3σ̂ of the central difference is at most kRefinedNoise of the first
      // estimate.
      refining_probe_ = probe * kRefiningScale;
      if (noise_ > 0.0) {
        const double needed = kNoiseDeviations * noise_ * std::sqrt(2.0) /
                              (2.0 * kRefinedNoise * std::abs(*estimate_));
        refining_probe_ = std::copysign(std::max(std::abs(refining_probe_), needed), probe);
      }
      reference_first_input_ = applied(0);
      phase_ = Phase::kRefiningUp;
      next.first_input = reference_first_input_ + refining_probe_;
      return next;
    case Phase::kRefiningUp: {
      const double step = applied(0) - reference_first_input_;
      if (step == 0.0) {  // held: nothing probed; again
        next.first_input = reference_first_input_ + refining_probe_;
        return next;
      }
      probe_output_ = outputs(1);
      probe_step_ = step;
      phase_ = Phase::kRefiningDown;
      next.first_input = reference_first_input_ - refining_probe_;
      return next;
    }
    case Phase::kRefiningDown: {
      const double step = applied(0) - reference_first_input_;
      if (step == probe_step_) {  // held at the upper probe: again
        next.first_input = reference_first_input_ - refining_probe_;
        return next;
      }
      // The central difference: a nonlinear plant's second-order terms, the cross ones between
      // the axes probing at once included, cancel.
      Estimate(probe_output_ - outputs(1), probe_step_ - step, outputs(1), probe_output_, 1,
               keys);
      phase_ = Phase::kDone;
      next.estimate_changed = true;
      return next;
    }
    case Phase::kDone:
      break;
  }
  // The probe (again, when the plant held it): the reference with δ on u(0) alone.
  next.replay_input = reference_input_;
  next.replay_input(0) += probe;
  return next;
}

InputInfluenceIdentification::Next InputInfluenceIdentification::FirstEstimate(const Keys& keys) {
  Estimate(probe_output_ - reference_output_, probe_step_, probe_output_, reference_output_,
           noise_ > 0.0 ? 2 : 1, keys);
  Next next;
  next.learn_input = std::move(reference_input_);
  next.learn_error = std::move(reference_error_);
  next.estimate_changed = true;
  reference_input_ = Eigen::VectorXd();
  reference_error_ = Eigen::VectorXd();
  reference_outputs_ = Eigen::VectorXd();
  probe_output_ = 0.0;
  probe_step_ = 0.0;
  phase_ = Phase::kLearning;
  learning_updates_ = 1;  // the learner's next update, from the reference
  return next;
}

void InputInfluenceIdentification::Estimate(double output_step, double input_step, double output,
                                            double reference, int references, const Keys& keys) {
  const double estimate = output_step / input_step;
  const double resolution = 0.5 * kEpsilon * (std::abs(output) + std::abs(reference)) /
                                std::abs(input_step) +
                            2.0 * kEpsilon * std::abs(estimate);
  const double spread = kNoiseDeviations * noise_ * std::sqrt(1.0 + 1.0 / references);
  const double uncertainty = resolution + spread / std::abs(input_step);
  if (!std::isfinite(estimate) || (noise_ == 0.0 && std::abs(estimate) <= resolution)) {
    throw std::runtime_error(
        keys.input_influence + ": identify found no influence of u(0) on y(1) (the probe " +
        FormatNumber(input_step) + " moved y(1) by " + FormatNumber(output_step) +
        ", within the resolution of the difference): this axis's input does not reach its "
        "output in one sample; give its gain, or use rule matrix");
  }
  // The rule is safe while C_iB_i is known to half its value (the gain then within a factor
  // 2/3..2 of the model's).
  if (std::abs(estimate) <= 2.0 * uncertainty) {
    const double largest = std::abs(estimate) + uncertainty;
    throw std::runtime_error(
        keys.probe + ": identify cannot tell C_iB_i from the measurement noise: the probe " +
        FormatNumber(input_step) + " on u(0) moved y(1) by " + FormatNumber(output_step) +
        " ± " + FormatNumber(spread, 2) + " (3σ, σ = " + FormatNumber(noise_, 2) +
        " the noise its repeated reference shows), so C_iB_i = " + FormatNumber(estimate, 3) +
        " ± " + FormatNumber(uncertainty, 2) +
        " is not known to half its value as the rule needs; set it so that C_iB_i times the "
        "probe exceeds " + FormatNumber(2.0 * spread, 2) + " (a probe of at least " +
        FormatNumber(2.0 * spread / largest, 2) + " even if C_iB_i were " +
        FormatNumber(largest, 2) + ")");
  }
  estimate_ = estimate;
  uncertainty_ = uncertainty;
}

std::string InputInfluenceIdentification::Line(int axis, double probe, double gain,
                                               std::optional<double> odd_gain,
                                               const std::string& rule) const {
  const std::string i = std::to_string(axis);
  std::string line = "axis " + i + ": " + (done() ? "identified" : "estimated") + " C_" + i +
                     "B_" + i + " = " + FormatNumber(estimate(), 9) + " ± " +
                     FormatNumber(uncertainty(), 2) + " in " +
                     // the first estimate came after the reference and the repetitions spent
                     std::to_string(done() ? repetitions() : spent() + 1) +
                     " repetitions, " + std::to_string(spent()) + " spent (probe " +
                     FormatNumber(probe) + " on u(0))";
  if (noise_ > 0.0) line += ", measurement noise σ = " + FormatNumber(noise_, 2);
  line += done() ? ", refined in repetitions " + std::to_string(repetitions() - 1) + "-" +
                       std::to_string(repetitions()) + " by probes ±" +
                       FormatNumber(std::abs(refining_probe_), 3)
                 : ", to be refined after " + std::to_string(kUpdatesBeforeRefining) +
                       " learning updates";
  line += "; gain ";
  line += odd_gain ? FormatNumber(gain, 9) + " at even steps, " + FormatNumber(*odd_gain, 9) +
                         " at odd"
                   : FormatNumber(gain, 9);
  return line + " (rule " + rule + ")";
}

void InputInfluenceIdentification::AppendTo(RecordWriter& file) const {
  file.Field(kFirstItem, repetitions_);
  file.Field("identification_spent", spent_);
  file.Field("identification_phase", static_cast<int>(phase_));
  if (estimate_) {
    file.Field("estimate", 1, *estimate_, uncertainty_);
  } else {
    file.Field("estimate", 0);
  }
  file.Field("noise", noise_);
  file.Field("learning_updates", learning_updates_);
  file.Field("reference_output", reference_output_);
  file.Field("reference_first_input", reference_first_input_);
  file.Field("probe_output", probe_output_);
  file.Field("probe_step", probe_step_);
  file.Field("refining_probe", refining_probe_);
  file.Vector("reference_outputs", reference_outputs_);
  file.Vector("reference_input", reference_input_);
  file.Vector("reference_error", reference_error_);
}

InputInfluenceIdentification InputInfluenceIdentification::ReadFrom(RecordReader& file,
                                                                    long steps) {
  InputInfluenceIdentification identification;
  identification.repetitions_ = static_cast<int>(file.Count(kFirstItem));
  identification.spent_ = static_cast<int>(file.Count("identification_spent"));
  const long phase = file.Count("identification_phase");
  if (phase > kLastPhase) {
    file.Fail("identification_phase " + std::to_string(phase) + " is not one (0 to " +
              std::to_string(kLastPhase) + ")");
  }
  identification.phase_ = static_cast<Phase>(phase);
  RecordLine estimated = file.Item("estimate", "<0 or 1> [<estimate> <uncertainty>]");
  const long flag = estimated.Count();
  if (flag > 1) estimated.Fail("expected 0 or 1");
  if ((flag == 1) != (phase >= static_cast<long>(Phase::kLearning))) {
    estimated.Fail("an estimate is there from identification_phase 3 on, and only then");
  }
  if (flag == 1) {
    identification.estimate_ = estimated.Real();
    identification.uncertainty_ = estimated.Real();
  }
  estimated.ExpectEnd();
  identification.noise_ = file.Real("noise");
  identification.learning_updates_ = static_cast<int>(file.Count("learning_updates"));
  identification.reference_output_ = file.Real("reference_output");
  identification.reference_first_input_ = file.Real("reference_first_input");
  identification.probe_output_ = file.Real("probe_output");
  identification.probe_step_ = file.Real("probe_step");
  identification.refining_probe_ = file.Real("refining_probe");
  // The first reference is kept from it until the first estimate; let go then.
  const bool keeps = phase == static_cast<long>(Phase::kProbe) ||
                     phase == static_cast<long>(Phase::kRepeat);
  const struct {
    const char* name;
    Eigen::VectorXd* vector;
    long size;
  } kept[] = {{"reference_outputs", &identification.reference_outputs_, keeps ? steps + 1 : 0},
              {"reference_input", &identification.reference_input_, keeps ? steps : 0},
              {"reference_error", &identification.reference_error_, keeps ? steps : 0}};
  for (const auto& item : kept) {
    *item.vector = file.Vector(item.name);
    if (item.vector->size() != item.size) {
      file.Fail(std::string(item.name) + " has " + std::to_string(item.vector->size()) +
                " entries, expected " + std::to_string(item.size));
    }
  }
  return identification;
}

bool operator==(const InputInfluenceIdentification& a, const InputInfluenceIdentification& b) {
  const auto same = [](double x, double y) { return DoubleBits(x) == DoubleBits(y); };
  return a.repetitions_ == b.repetitions_ && a.spent_ == b.spent_ && a.phase_ == b.phase_ &&
         a.estimate_.has_value() == b.estimate_.has_value() &&
         (!a.estimate_ || same(*a.estimate_, *b.estimate_)) &&
         same(a.uncertainty_, b.uncertainty_) && same(a.noise_, b.noise_) &&
         a.learning_updates_ == b.learning_updates_ &&
         same(a.reference_output_, b.reference_output_) &&
         same(a.reference_first_input_, b.reference_first_input_) &&
         same(a.probe_output_, b.probe_output_) && same(a.probe_step_, b.probe_step_) &&
         same(a.refining_probe_, b.refining_probe_) &&
         BitIdentical(a.reference_outputs_, b.reference_outputs_) &&
         BitIdentical(a.reference_input_, b.reference_input_) &&
         BitIdentical(a.reference_error_, b.reference_error_);
}

}  // namespace dlc
