// Noise, disturbances, loads and saturation (PlantImperfections), applied by Plant for every
// plant type: each type's noisy plant equals its exact plant given the clipped input plus the
// load and the documented disturbance, measured plus the documented noise, bit for bit; the
// noise has the statistics its std says; a plant made again (a restarted process) draws the
// same numbers for the same repetition; and without imperfections nothing changes.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/common/input_saturation.h"
#include "dlc/plants/plant.h"
#include "dlc/plants/plant_noise.h"
#include "dlc/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

const std::string kScenarios = std::string(DLC_SOURCE_DIR) + "/scenarios/";

std::unique_ptr<Plant> PlantOf(const std::string& file, std::vector<std::string> overrides) {
  return MakePlant(LoadScenario(kScenarios + file, overrides));
}

// Every imperfection at once, per axis where that matters.
std::vector<std::string> Imperfect(std::vector<std::string> overrides, const std::string& std_dev,
                                   const std::string& limit) {
  const std::vector<std::string> keys = {
      "plant.noise.seed=99",    "plant.noise.output_std=" + std_dev,
      "plant.noise.disturbance_std=0.25", "plant.load.offset=0.5",
      "plant.load.amplitude=2", "plant.load.frequency=1.5",
      "plant.load.phase=0.3",   "limits.saturate_input=" + limit};
  overrides.insert(overrides.end(), keys.begin(), keys.end());
  return overrides;
}

// The input of axis i at sample k: large enough to saturate now and then.
double Input(int i, int k) { return 3.0 * std::sin(0.2 * k + i); }

// `noisy` against `exact` of the same type, over `steps` samples of repetition `rep`: the
// noisy one measures the exact one's output plus std·N(seed, 0, rep, k, i), and its dynamics
// get clip(u) + load + std·N(seed, 1, rep, k, i), as plant.h documents.
void ExpectDocumentedImperfections(Plant& noisy, Plant& exact, int rep, int steps,
                                   OutputKind noisy_output) {
  const PlantImperfections& spec = noisy.imperfections();
  const int m = noisy.num_axes();
  steps = std::min(steps, noisy.steps());
  noisy.Reset(rep);
  exact.Reset(rep);
  for (int k = 0;; ++k) {
    const std::vector<JointMeasurement> measured = noisy.Measure();
    const std::vector<JointMeasurement> truth = exact.Measure();
    for (int i = 0; i < m; ++i) {
      const double noise = spec.output_std[i] * StandardNormal(spec.seed, NoiseStream::kMeasurement,
                                                              rep, k, i);
      JointMeasurement expected = truth[i];
      (noisy_output == OutputKind::kPosition ? expected.position : expected.velocity) += noise;
      EXPECT_EQ(test::Bits(measured[i].position), test::Bits(expected.position))
          << "axis " << i << " sample " << k;
      if (noisy.has_velocity()) {
        EXPECT_EQ(test::Bits(measured[i].velocity), test::Bits(expected.velocity))
            << "axis " << i << " sample " << k;
      }
    }
    if (k == steps) break;
    Eigen::VectorXd u(m), total(m);
    for (int i = 0; i < m; ++i) {
      u(i) = Input(i, k);
      total(i) = SaturateInput(u(i), spec.saturate_input[i]);
      total(i) += spec.load[i].At(k * noisy.sample_time());
      total(i) += spec.disturbance_std[i] *
                  StandardNormal(spec.seed, NoiseStream::kDisturbance, rep, k, i);
    }
    noisy.Step(u);
    exact.Step(total);
    for (int i = 0; i < m; ++i) {
      EXPECT_LE(std::abs(noisy.applied_input()(i)), spec.saturate_input[i]);
      EXPECT_EQ(noisy.applied_input()(i), SaturateInput(u(i), spec.saturate_input[i]));
    }
  }
}

TEST(PlantImperfectionsTest, EveryPlantTypeAppliesThemAsDocumented) {
  struct Case {
    std::string file;
    std::vector<std::string> overrides;
    OutputKind output;
  };
  const std::vector<Case> cases = {
      {"example1.yaml", {"plant.coupling=5"}, OutputKind::kPosition},
      {"example2.yaml", {}, OutputKind::kPosition},
      {"example2.yaml", {"learning.output=velocity"}, OutputKind::kVelocity},
      {"mujoco_polar_robot.yaml", {}, OutputKind::kPosition},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::unique_ptr<Plant> exact = PlantOf(c.file, c.overrides);
    const std::unique_ptr<Plant> noisy = PlantOf(c.file, Imperfect(c.overrides, "[0.01, 0.02]", "[1.5, 2]"));
    ASSERT_TRUE(noisy->imperfections().any());
    ASSERT_FALSE(exact->imperfections().any());
    EXPECT_EQ(noisy->imperfections().noisy_output, c.output);
    ExpectDocumentedImperfections(*noisy, *exact, 3, 12, c.output);
  }
}

TEST(PlantImperfectionsTest, MeasurementNoiseHasItsStandardDeviationAndLeavesTheStateAlone) {
  // Example 1 at rest (u = 0, x(0) = 0) measures 0 exactly: what a noisy one measures is noise.
  const double std_dev[] = {0.01, 0.003};
  const std::unique_ptr<Plant> plant = PlantOf(
      "example1.yaml", {"plant.coupling=5", "plant.noise.seed=5", "plant.noise.output_std=[0.01, 0.003]"});
  const int reps = 300, p = plant->steps(), m = plant->num_axes();
  const double n = static_cast<double>(reps) * (p + 1);
  for (int i = 0; i < m; ++i) {
    double sum = 0.0, sum2 = 0.0;
    for (int rep = 1; rep <= reps; ++rep) {
      plant->Reset(rep);
      for (int k = 0; k <= p; ++k) {
        const double y = plant->Measure()[i].position;
        sum += y;
        sum2 += y * y;
        if (k < p) plant->Step(Eigen::VectorXd::Zero(m));
      }
    }
    const double mean = sum / n, variance = sum2 / n - mean * mean;
    // Within 5 standard errors: σ/√n for the mean, σ²√(2/n) for the variance.
    EXPECT_LT(std::abs(mean), 5.0 * std_dev[i] / std::sqrt(n)) << "axis " << i;
    EXPECT_LT(std::abs(variance - std_dev[i] * std_dev[i]),
              5.0 * std_dev[i] * std_dev[i] * std::sqrt(2.0 / n))
        << "axis " << i;
  }
}

TEST(PlantImperfectionsTest, ARestartedPlantDrawsTheSameNumbersAnotherSeedOthers) {
  const std::vector<std::string> noisy = Imperfect({"plant.coupling=5"}, "0.01", "1.5");
  auto run = [](Plant& plant, int rep) {
    plant.Reset(rep);
    std::vector<double> y;
    for (int k = 0; k <= plant.steps(); ++k) {
      for (const JointMeasurement& joint : plant.Measure()) y.push_back(joint.position);
      if (k < plant.steps()) plant.Step(Eigen::Vector2d(Input(0, k), Input(1, k)));
    }
    return y;
  };
  const std::unique_ptr<Plant> running = PlantOf("example1.yaml", noisy);
  std::vector<double> seventh;
  for (int rep = 1; rep <= 7; ++rep) seventh = run(*running, rep);
  // A plant made anew (a plant_server killed and started again) running repetition 7 at once.
  const std::unique_ptr<Plant> restarted = PlantOf("example1.yaml", noisy);
  EXPECT_EQ(run(*restarted, 7), seventh);
  EXPECT_EQ(run(*running, 7), seventh);  // the repetition run again from step 0
  EXPECT_NE(run(*restarted, 8), seventh);
  std::vector<std::string> other_seed = noisy;
  other_seed.push_back("plant.noise.seed=100");
  EXPECT_NE(run(*PlantOf("example1.yaml", other_seed), 7), seventh);
}

TEST(PlantImperfectionsTest, WithoutThemThePlantIsExactlyTheTypes) {
  // Zero stds, zero load and no limit are no imperfection: the same bits as no key at all.
  const std::unique_ptr<Plant> plain = PlantOf("example2.yaml", {});
  const std::unique_ptr<Plant> zeros =
      PlantOf("example2.yaml", {"plant.noise.output_std=0", "plant.noise.disturbance_std=0",
                                "plant.load.offset=0", "limits.saturate_input=0"});
  EXPECT_FALSE(zeros->imperfections().any());
  plain->Reset(4);
  zeros->Reset(4);
  for (int k = 0; k < plain->steps(); ++k) {
    const Eigen::Vector2d u(Input(0, k), Input(1, k));
    plain->Step(u);
    zeros->Step(u);
    EXPECT_EQ(test::Bits(plain->Measure()[0].position), test::Bits(zeros->Measure()[0].position));
    EXPECT_EQ(test::Bits(plain->Measure()[1].velocity), test::Bits(zeros->Measure()[1].velocity));
    EXPECT_EQ(zeros->applied_input(), u);
  }
}

}  // namespace
}  // namespace dlc
