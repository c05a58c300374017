// Every axis identifying its C_iB_i at once (axes.N.input_influence: identify), in the study:
// each refined estimate against the model's C_iB_i (what dlc analyze prints), the cross-talk
// against its documented bound, the repetitions it spends, and the final error against the run
// given the model's values.

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/common/text_format.h"
#include "dlc/learning/input_influence_identification.h"
#include "dlc/plants/plant.h"
#include "dlc/study/study.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";

std::vector<std::string> Identifying(std::vector<std::string> overrides, int axes) {
  for (int i = 0; i < axes; ++i) {
    overrides.push_back("axes." + std::to_string(i) + ".input_influence=identify");
  }
  return overrides;
}

struct IdentifiedRun {
  RunRecord record;
  std::vector<std::string> notes;
  std::vector<int> notes_after;  // the repetitions done when each note came
  std::vector<double> estimates;  // ĉ_i recomputed from the record's refining repetitions
};

// The refinement's base repetition (1-based) without noise: the first estimate after repetition
// 2, kUpdatesBeforeRefining updates; the next two play its u(0) + δ₂ and − δ₂.
constexpr int kRefiningBase = 2 + InputInfluenceIdentification::kUpdatesBeforeRefining;

// ĉ_i from what the record holds of the two refining repetitions after `base` alone: their
// y(1) and applied u(0).
double RefinedEstimate(const RunRecord& record, int base, int axis) {
  const AxisRepetitionReport& up = record.repetitions.at(base)[axis];        // repetition base + 1
  const AxisRepetitionReport& down = record.repetitions.at(base + 1)[axis];  // base + 2
  return (up.output(1) - down.output(1)) / (up.input(0) - down.input(0));
}

IdentifiedRun RunIdentifying(const std::string& path, const std::vector<std::string>& overrides,
                             int axes) {
  IdentifiedRun run;
  int done = 0;
  run.record = RunInProcessStudy(
      LoadScenario(path, Identifying(overrides, axes)),
      [&](const std::vector<AxisRepetitionReport>&) { ++done; },
      [&](const std::string& note) {
        run.notes.push_back(note);
        run.notes_after.push_back(done);
      });
  for (int i = 0; i < axes; ++i) {
    run.estimates.push_back(RefinedEstimate(run.record, kRefiningBase, i));
  }
  return run;
}

// The model's C_iB_i, all of C·B(0) (the cross terms bound the cross-talk), the probes.
struct Model {
  Eigen::MatrixXd first_step;
  Eigen::VectorXd input_influence;
};

Model ModelOf(const std::string& path, const std::vector<std::string>& overrides) {
  const PreparedStudy study = PrepareStudy(LoadScenario(path, overrides));
  Model model;
  model.first_step = study.plant->FirstStepInfluence(study.scenario.learning.output);
  model.input_influence.resize(study.scenario.num_axes());
  for (int i = 0; i < study.scenario.num_axes(); ++i) {
    model.input_influence(i) = *study.scenario.axes[i].input_influence;
  }
  return model;
}

// Final max|e| of each axis, identifying, over that of the run given the model's C_iB_i.
std::vector<double> FinalErrorRatios(const RunRecord& identified, const std::string& path,
                                     const std::vector<std::string>& overrides) {
  const RunRecord modelled = RunInProcessStudy(LoadScenario(path, overrides));
  EXPECT_EQ(identified.repetitions.size(), modelled.repetitions.size());
  std::vector<double> ratios;
  for (std::size_t i = 0; i < modelled.repetitions.back().size(); ++i) {
    ratios.push_back(identified.repetitions.back()[i].max_abs_error /
                     modelled.repetitions.back()[i].max_abs_error);
  }
  return ratios;
}

// `linear`: y(1) is linear in u(0), so the estimate is off by the cross-talk alone.
void ExpectIdentifiedLikeTheModel(const std::string& path,
                                  const std::vector<std::string>& overrides, bool linear = true) {
  const int m = 2;
  const IdentifiedRun run = RunIdentifying(path, overrides, m);
  const Model model = ModelOf(path, overrides);
  // The first estimate after repetition 2, the refined one after kRefiningBase + 2.
  ASSERT_EQ(run.notes.size(), static_cast<std::size_t>(2 * m));
  for (int i = 0; i < m; ++i) {
    const double relative = std::abs(run.estimates[i] / model.input_influence(i) - 1.0);
    std::cout << "axis " << i << ": estimate " << run.estimates[i] << ", model "
              << model.input_influence(i) << ", relative error " << relative << "\n";
    EXPECT_LT(relative, 0.01) << "axis " << i;
    if (linear) {
      // The cross-talk of the other axis's probe (both δ₂ = 1/1024) stays within its bound, the
      // cross term of C·B(0), plus the learner's resolution (ε |y(1)| / δ₂ < 1e-12 here).
      const double bound = std::abs(model.first_step(i, 1 - i)) + 1e-12;
      EXPECT_LE(std::abs(run.estimates[i] - model.input_influence(i)), bound) << "axis " << i;
    }
    const std::string& first = run.notes[i];
    const std::string& refined = run.notes[m + i];
    EXPECT_EQ(run.notes_after[i], 1) << first;  // during repetition 2, before its report
    EXPECT_EQ(run.notes_after[m + i], kRefiningBase + 1) << refined;
    EXPECT_NE(first.find("estimated C_"), std::string::npos) << first;
    // One repetition spent (the probe; the reference and the refining repetition are learned
    // from), and the printed line holds the estimate the record gives.
    EXPECT_NE(refined.find("identified C_"), std::string::npos) << refined;
    EXPECT_NE(refined.find(" in 7 repetitions, 1 spent (probe 1 on u(0)), refined in "
                           "repetitions 6-7 by probes ±0.000977"),
              std::string::npos)
        << refined;
    EXPECT_NE(refined.find("= " + FormatNumber(run.estimates[i], 9) + " ±"), std::string::npos)
        << refined;
  }
  for (double ratio : FinalErrorRatios(run.record, path, overrides)) {
    std::cout << "final max|e| identifying / modelled: " << ratio << "\n";
    EXPECT_LT(ratio, 2.0);
  }
}

TEST(IdentificationStudy, Example1WithoutCoupling) {
  ExpectIdentifiedLikeTheModel(kExample1, {"plant.coupling=0"});
}

TEST(IdentificationStudy, Example1Coupled) {
  ExpectIdentifiedLikeTheModel(kExample1, {"plant.coupling=0.5"});
}

TEST(IdentificationStudy, Example1StronglyCoupled) {
  ExpectIdentifiedLikeTheModel(kExample1, {"plant.coupling=5"});
}

TEST(IdentificationStudy, Example2Linearized) {
  ExpectIdentifiedLikeTheModel(kExample2, {"plant.model=linearized"});
}

// The nonlinear robot: the first estimate, along repetition 1 (feedback only, lagging the
// desired path), is not the linearization along the desired path that dlc analyze prints; the
// refined one, measured once learning has brought the run near that path, is.
TEST(IdentificationStudy, Example2Nonlinear) {
  ExpectIdentifiedLikeTheModel(kExample2, {}, false);
  // The first estimate, from repetitions 1 and 2, is θ's 2.4 % off: what the refinement is for.
  const RunRecord run = RunInProcessStudy(LoadScenario(kExample2, Identifying({}, 2)));
  const Model model = ModelOf(kExample2, {});
  const AxisRepetitionReport& reference = run.repetitions.at(0)[1];
  const AxisRepetitionReport& probe = run.repetitions.at(1)[1];
  const double first =
      (probe.output(1) - reference.output(1)) / (probe.input(0) - reference.input(0));
  EXPECT_GT(std::abs(first / model.input_influence(1) - 1.0), 0.02);
}

// The noise of scripts/noise_study (Example 2 at T = 0.05 s, σ = 1e-4 on both positions): the
// default probe (1) moves y(1) far less than the noise, and the run stops naming axes.0.probe;
// with probes that do, every axis identifies and learns down to the modelled run's noise floor.
std::vector<std::string> Noisy(std::vector<std::string> more = {}) {
  std::vector<std::string> overrides = {"sample_time=0.05", "repetitions=300",
                                        "plots.repetitions=[1,300]", "plant.noise.seed=1",
                                        "plant.noise.output_std=1e-4"};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return overrides;
}

// The mean max|e| of each axis over the last 50 repetitions (the noise floor).
std::vector<double> NoiseFloor(const RunRecord& record) {
  std::vector<double> floor(record.repetitions.back().size(), 0.0);
  for (std::size_t j = record.repetitions.size() - 50; j < record.repetitions.size(); ++j) {
    for (std::size_t i = 0; i < floor.size(); ++i) {
      floor[i] += record.repetitions[j][i].max_abs_error / 50.0;
    }
  }
  return floor;
}

TEST(IdentificationStudy, Example2UnderNoiseRefusesATooSmallProbe) {
  try {
    RunInProcessStudy(LoadScenario(kExample2, Identifying(Noisy(), 2)));
    FAIL() << "expected the run to stop";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "axes.0.probe: identify cannot tell C_iB_i from the measurement noise"),
              std::string::npos)
        << e.what();
  }
}

TEST(IdentificationStudy, Example2UnderNoiseLearnsToTheModelledNoiseFloor) {
  const std::vector<std::string> probes = {"axes.0.probe=200", "axes.1.probe=80"};
  const IdentifiedRun run = RunIdentifying(kExample2, Noisy(probes), 2);
  const Model model = ModelOf(kExample2, Noisy());
  ASSERT_EQ(run.notes.size(), 4u);
  for (int i = 0; i < 2; ++i) {
    // The reference played again (2 spent), the noise in the uncertainty; the refined estimate
    // within 5 % (the refining probe's nonlinear term beside 3σ of 2 %).
    EXPECT_NE(run.notes[2 + i].find(" in 8 repetitions, 2 spent"), std::string::npos)
        << run.notes[2 + i];
    EXPECT_NE(run.notes[2 + i].find("measurement noise σ = "), std::string::npos);
    std::cout << run.notes[2 + i] << "\n";
    const double estimate = RefinedEstimate(run.record, kRefiningBase + 1, i);
    EXPECT_NE(run.notes[2 + i].find("= " + FormatNumber(estimate, 9) + " ±"), std::string::npos);
    EXPECT_LT(std::abs(estimate / model.input_influence(i) - 1.0), 0.05) << "axis " << i;
  }
  const RunRecord modelled = RunInProcessStudy(LoadScenario(kExample2, Noisy()));
  const std::vector<double> identified_floor = NoiseFloor(run.record);
  const std::vector<double> modelled_floor = NoiseFloor(modelled);
  for (int i = 0; i < 2; ++i) {
    std::cout << "axis " << i << ": noise floor identified " << identified_floor[i]
              << ", modelled " << modelled_floor[i] << "\n";
    EXPECT_LT(identified_floor[i], 1.5 * modelled_floor[i]) << "axis " << i;
    EXPECT_LT(std::abs(run.record.repetitions.back()[i].max_abs_error), 0.1) << "axis " << i;
  }
}

}  // namespace
}  // namespace dlc
