#include "dlc/learning/axis_learner.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "dlc/common/input_saturation.h"
#include "dlc/common/tracking_error.h"

namespace dlc {
namespace {

std::string Count(Eigen::Index n) { return std::to_string(n); }

}  // namespace

AxisLearner::AxisLearner(int axis, Eigen::VectorXd desired, LearningLaw law,
                         Eigen::VectorXd initial_input, std::optional<ZeroPhaseFilter> q_filter,
                         double input_limit)
    : desired_(std::move(desired)),
      steps_(law.steps()),
      law_(std::move(law)),
      q_filter_(std::move(q_filter)),
      input_limit_(input_limit) {
  Initialize(axis, std::move(initial_input));
}

AxisLearner::AxisLearner(int axis, Eigen::VectorXd desired, Identifying identifying,
                         Eigen::VectorXd initial_input, std::optional<ZeroPhaseFilter> q_filter,
                         double input_limit)
    : desired_(std::move(desired)),
      steps_(static_cast<int>(initial_input.size())),
      identifying_(std::move(identifying)),
      q_filter_(std::move(q_filter)),
      input_limit_(input_limit) {
  if (!identifying_->law || identifying_->probe == 0.0 || !std::isfinite(identifying_->probe)) {
    throw std::invalid_argument("axis learner " + std::to_string(axis) +
                                ": identifying needs a law and a finite non-zero probe");
  }
  if (steps_ <= 0) {
    throw std::invalid_argument("axis learner " + std::to_string(axis) + ": p must be > 0");
  }
  Initialize(axis, std::move(initial_input));
  memory_.identification.emplace();
}

void AxisLearner::Initialize(int axis, Eigen::VectorXd initial_input) {
  const int p = steps_;
  if (axis < 0) throw std::invalid_argument("axis learner: axis must be >= 0");
  if (desired_.size() != p + 1) {
    throw std::invalid_argument("axis learner " + std::to_string(axis) + ": desired has " +
                                Count(desired_.size()) + " samples, expected p + 1 = " +
                                Count(p + 1) + " (y*(k), k = 0..p)");
  }
  if (initial_input.size() != p) {
    throw std::invalid_argument("axis learner " + std::to_string(axis) + ": initial input has " +
                                Count(initial_input.size()) + " samples, expected p = " +
                                Count(p) + " (u(k), k = 0..p-1)");
  }
  if (q_filter_ && p < q_filter_->min_length()) {
    throw std::invalid_argument("axis learner " + std::to_string(axis) +
                                ": the Q-filter needs p >= " +
                                std::to_string(q_filter_->min_length()) +
                                " (longer than its padlen), p = " + Count(p));
  }
  memory_.axis = axis;
  memory_.completed_repetitions = 0;
  memory_.input = std::move(initial_input);
  outputs_ = Eigen::VectorXd::Zero(p + 1);
  recorded_ = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(p + 1, false);
}

void AxisLearner::RecordOutput(int k, double y) {
  if (k < 0 || k > steps()) {
    throw std::out_of_range("axis learner " + std::to_string(axis()) + ": output step " +
                            std::to_string(k) + " outside 0.." + std::to_string(steps()));
  }
  outputs_(k) = y;
  recorded_(k) = true;
}

bool AxisLearner::has_all_outputs() const { return recorded_.all(); }

void AxisLearner::RecordAppliedInput(const Eigen::VectorXd& applied) {
  if (applied.size() != steps()) {
    throw std::invalid_argument("axis learner " + std::to_string(axis()) + ": applied input has " +
                                Count(applied.size()) + " samples, expected p = " +
                                Count(steps()));
  }
  applied_ = applied;
}

AxisRepetitionReport AxisLearner::FinishRepetition() {
  if (!has_all_outputs()) {
    Eigen::Index first_missing = 0;
    while (recorded_(first_missing)) ++first_missing;
    throw std::logic_error("axis learner " + std::to_string(axis()) + ": repetition " +
                           std::to_string(next_repetition()) + " cannot finish: output y(" +
                           Count(first_missing) + ") not recorded (" +
                           Count(recorded_.size() - recorded_.count()) + " of " +
                           Count(recorded_.size()) + " missing)");
  }
  const Eigen::VectorXd error = TrackingError(desired_, outputs_);
  const ErrorNorms norms = ErrorNormsOf(error);  // what the coordinator checks the report by

  AxisRepetitionReport report;
  report.rep = next_repetition();
  report.axis = axis();
  report.max_abs_error = norms.max_abs;
  report.rms_error = norms.rms;
  report.desired = desired_;
  report.output = outputs_;
  if (applied_) {
    memory_.input = std::move(*applied_);
  } else if (input_limit_ > 0.0) {
    for (Eigen::Index k = 0; k < memory_.input.size(); ++k) {
      memory_.input(k) = SaturateInput(memory_.input(k), input_limit_);
    }
  }
  applied_.reset();
  report.input = memory_.input;

  identified_last_ = false;
  if (memory_.identification && !memory_.identification->done()) {
    InputInfluenceIdentification& identification = *memory_.identification;
    InputInfluenceIdentification::Next next = identification.Observe(
        memory_.input, error, outputs_, identifying_->probe, identifying_->keys);
    if (next.estimate_changed) {
      law_ = identifying_->law(identification.estimate());
      identified_last_ = true;
    }
    if (next.replay_input.size() != 0) {
      memory_.input = std::move(next.replay_input);  // a probe, not an update: not filtered
    } else if (next.learn_input.size() != 0) {
      // Learn from the reference: the probe leaves no trace in what is learned.
      memory_.input = std::move(next.learn_input);
      Learn(next.learn_error);
    } else {
      Learn(error);
    }
    // The refining probe takes the place of u(0)'s learning step (after the filter, exactly).
    if (next.first_input) memory_.input(0) = *next.first_input;
  } else {
    Learn(error);
  }
  memory_.last_error = error;
  ++memory_.completed_repetitions;
  recorded_.setConstant(false);
  return report;
}

void AxisLearner::Learn(const Eigen::VectorXd& error) {
  memory_.input += law_->Correction(error);
  // Without a filter the update stays the bare sum above, bit for bit.
  if (q_filter_) memory_.input = q_filter_->Apply(memory_.input);
}

void AxisLearner::Restore(const AxisMemory& memory) {
  if (memory.axis != axis()) {
    throw std::invalid_argument("axis learner " + std::to_string(axis()) +
                                ": cannot restore the memory of axis " +
                                std::to_string(memory.axis));
  }
  if (memory.input.size() != steps()) {
    throw std::invalid_argument("axis learner " + std::to_string(axis()) +
                                ": saved memory has p = " + Count(memory.input.size()) +
                                ", this learner p = " + Count(steps()) +
                                " (was the sample time or duration changed? delete the memory "
                                "file to start over)");
  }
  if (memory.last_error.size() != 0 && memory.last_error.size() != steps()) {
    throw std::invalid_argument("axis learner " + std::to_string(axis()) +
                                ": saved last_error has " + Count(memory.last_error.size()) +
                                " entries, expected 0 or " + Count(steps()));
  }
  if (memory.completed_repetitions < 0) {
    throw std::invalid_argument("axis learner " + std::to_string(axis()) +
                                ": saved completed_repetitions is negative");
  }
  if (memory.identification.has_value() != identifying_.has_value()) {
    throw std::invalid_argument(
        "axis learner " + std::to_string(axis()) + ": saved memory " +
        (memory.identification ? "identifies C_iB_i, this learner is given it"
                               : "was given C_iB_i, this learner identifies it") +
        " (was input_influence changed? delete the memory file to start over)");
  }
  if (identifying_) {
    law_.reset();
    if (memory.identification->identified()) {
      law_ = identifying_->law(memory.identification->estimate());
    }
  }
  memory_ = memory;
  recorded_.setConstant(false);
}

std::string AxisLearner::IdentificationLine() const {
  if (!memory_.identification || !memory_.identification->identified()) return "";
  const Eigen::VectorXd gains = law_->diagonal();
  std::optional<double> odd_gain;
  if (gains.size() > 1 && gains(1) != gains(0)) odd_gain = gains(1);
  return memory_.identification->Line(axis(), identifying_->probe, gains(0), odd_gain,
                                      identifying_->rule);
}

Eigen::VectorXd DesiredSamples(const AxisConfig& config) {
  const Trajectory& trajectory = config.spec.trajectory;
  const double T = config.sample_time;
  const int p = config.steps();
  return config.learning.output == OutputKind::kPosition ? trajectory.SamplePositions(T, p)
                                                         : trajectory.SampleVelocities(T, p);
}

Eigen::VectorXd DesiredSamples(const Scenario& scenario, int axis) {
  return DesiredSamples(AxisConfigOf(scenario, axis));
}

AxisLearner MakeAxisLearner(const AxisConfig& config) {
  // The law of an identified C_iB_i: the config's, given the estimate.
  const auto law_of = [config](double input_influence) {
    AxisConfig identified = config;
    identified.spec.input_influence = input_influence;
    return MakeLearningLaw(identified, BuiltinLearningLawFactories());
  };
  // Validates p first (and, identifying, the rest of the law now rather than after the
  // identification: its C_iB_i only scales the gain).
  LearningLaw law = config.spec.identify_input_influence
                        ? law_of(1.0)
                        : MakeLearningLaw(config, BuiltinLearningLawFactories());
  Eigen::VectorXd desired = DesiredSamples(config);
  const int p = law.steps();
  // u^1(k) = y*(k+1): "simply commanding the desired trajectory in the learning control input".
  Eigen::VectorXd initial = config.learning.initial_input == InitialInput::kDesired
                                ? Eigen::VectorXd(desired.tail(p))
                                : Eigen::VectorXd::Zero(p);
  std::optional<ZeroPhaseFilter> q_filter;
  if (config.spec.q_filter) q_filter.emplace(config.spec.q_filter->Filter());
  if (config.spec.identify_input_influence) {
    AxisLearner::Identifying identifying;
    identifying.law = law_of;
    identifying.probe = config.spec.probe.value_or(AxisSpec::kDefaultProbe);
    const std::string axis_key = (config.source.empty() ? "" : config.source + ": ") +
                                 "axes." + std::to_string(config.axis);
    identifying.keys.input_influence = axis_key + ".input_influence";
    identifying.keys.probe = axis_key + ".probe";
    identifying.rule = ToString(AxisRule(config.learning, config.spec));
    return AxisLearner(config.axis, std::move(desired), std::move(identifying),
                       std::move(initial), std::move(q_filter), config.saturate_input);
  }
  return AxisLearner(config.axis, std::move(desired), std::move(law), std::move(initial),
                     std::move(q_filter), config.saturate_input);
}

AxisLearner MakeAxisLearner(const Scenario& scenario, int axis) {
  return MakeAxisLearner(AxisConfigOf(scenario, axis));  // validates the axis
}

}  // namespace dlc
