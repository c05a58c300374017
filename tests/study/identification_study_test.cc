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

// The refining probe's reference and probe repetitions (1-based): the first estimate after
// repetition 2, kUpdatesBeforeRefining updates, then one more.
constexpr int kRefiningReference = 2 + InputInfluenceIdentification::kUpdatesBeforeRefining;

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
  const std::vector<AxisRepetitionReport>& first =
      run.record.repetitions.at(kRefiningReference - 1);
  const std::vector<AxisRepetitionReport>& second = run.record.repetitions.at(kRefiningReference);
  for (int i = 0; i < axes; ++i) {
    // From what the record holds of the two repetitions alone: y(1) and the applied u(0).
    run.estimates.push_back((second[i].output(1) - first[i].output(1)) /
                            (second[i].input(0) - first[i].input(0)));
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
  // The first estimate after repetition 2, the refined one after kRefiningReference + 1.
  ASSERT_EQ(run.notes.size(), static_cast<std::size_t>(2 * m));
  for (int i = 0; i < m; ++i) {
    const double relative = std::abs(run.estimates[i] / model.input_influence(i) - 1.0);
    std::cout << "axis " << i << ": estimate " << run.estimates[i] << ", model "
              << model.input_influence(i) << ", relative error " << relative << "\n";
    EXPECT_LT(relative, 0.01) << "axis " << i;
    if (linear) {
      // The cross-talk of the other axis's probe (both δ = 1) stays within its bound, the cross
      // term of C·B(0), plus the learner's resolution.
      const double bound = std::abs(model.first_step(i, 1 - i)) + 1e-15;
      EXPECT_LE(std::abs(run.estimates[i] - model.input_influence(i)), bound) << "axis " << i;
    }
    const std::string& first = run.notes[i];
    const std::string& refined = run.notes[m + i];
    EXPECT_EQ(run.notes_after[i], 1) << first;  // during repetition 2, before its report
    EXPECT_EQ(run.notes_after[m + i], kRefiningReference) << refined;
    EXPECT_NE(first.find("estimated C_"), std::string::npos) << first;
    // One repetition spent (the probe; the reference and the refining repetition are learned
    // from), and the printed line holds the estimate the record gives.
    EXPECT_NE(refined.find("identified C_"), std::string::npos) << refined;
    EXPECT_NE(refined.find(" in 6 repetitions, 1 spent (probe 1 on u(0)), refined in repetition 6 by a probe 0.000977"), std::string::npos)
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
}

}  // namespace
}  // namespace dlc
