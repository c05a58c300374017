// The in-process study's speed: repetitions per second for both examples, the cost of one
// learning update and of the lifted analysis as the number of steps p grows.

#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "dlc/learning/learning_law.h"
#include "dlc/study/study.h"
#include "dlc/analysis/lifted_analysis.h"
#include "dlc/analysis/matrix_free_lifted.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";

// A whole study per iteration (plant construction, C_iB_i resolution, 51 repetitions);
// items are repetitions, so items_per_second is repetitions per second.
void RunStudy(benchmark::State& state, const std::string& path,
              const std::vector<std::string>& overrides) {
  const Scenario scenario = LoadScenario(path, overrides);
  for (auto _ : state) {
    const RunRecord record = RunInProcessStudy(scenario);
    benchmark::DoNotOptimize(record.repetitions.back().back().max_abs_error);
  }
  state.SetItemsProcessed(state.iterations() * scenario.repetitions);
  state.counters["steps_p"] = scenario.steps();
  state.counters["samples_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * scenario.repetitions * scenario.steps(),
      benchmark::Counter::kIsRate);
}

void BM_StudyExample1(benchmark::State& state) {
  RunStudy(state, kExample1, {"plant.coupling=5"});
}
void BM_StudyRobotLinearized(benchmark::State& state) {
  RunStudy(state, kExample2, {"plant.model=linearized"});
}
void BM_StudyRobotNonlinear(benchmark::State& state) {
  RunStudy(state, kExample2, {"plant.model=nonlinear"});
}
BENCHMARK(BM_StudyExample1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StudyRobotLinearized)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StudyRobotNonlinear)->Unit(benchmark::kMillisecond);

// Example 1 (a = 5) over its 1 s maneuver at T = 1/p, 3 repetitions: how the study itself,
// without dlc simulate's CSVs and plots, scales with p. scripts/bench_simulate_scale runs each p
// in a process of its own to read its peak memory.
void BM_StudyExample1Scale(benchmark::State& state) {
  std::ostringstream sample_time;
  sample_time.precision(17);
  sample_time << "sample_time=" << 1.0 / static_cast<double>(state.range(0));
  RunStudy(state, kExample1, {"plant.coupling=5", sample_time.str(), "repetitions=3"});
}
BENCHMARK(BM_StudyExample1Scale)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// One learning update δu = L e of one axis (the work an agent does at a repetition's end).
void BM_LearningCorrectionAlternating(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  const LearningLaw law = LearningLaw::Alternating(3.4, p);
  const Eigen::VectorXd error = Eigen::VectorXd::LinSpaced(p, -1.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(law.Correction(error).data());
  state.SetItemsProcessed(state.iterations());
}
void BM_LearningCorrectionGeneralMatrix(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  // A full lower-triangular L, the `matrix` rule's worst case (O(p²)).
  const LearningLaw law = LearningLaw::FromMatrix(
      Eigen::MatrixXd::Constant(p, p, 0.01).triangularView<Eigen::Lower>());
  const Eigen::VectorXd error = Eigen::VectorXd::LinSpaced(p, -1.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(law.Correction(error).data());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LearningCorrectionAlternating)->Arg(50)->Arg(200)->Arg(1000);
BENCHMARK(BM_LearningCorrectionGeneralMatrix)->Arg(50)->Arg(200)->Arg(1000);

// Example 1's plant (a = 5) over p steps: a synthetic LTI model of any length.
SampledLinearModel Example1Model(int p) {
  Eigen::MatrixXd A(2, 2);
  A << 0.905, 5.0, 0.0, 0.923;
  Eigen::MatrixXd C = Eigen::Vector2d(0.099, 0.077).asDiagonal();
  SampledLinearModel model;
  model.A.assign(p, A);
  model.B.assign(p, Eigen::MatrixXd::Identity(2, 2));
  model.C = C;
  return model;
}

// The full analysis of spec §5: P, L, E (2p × 2p), spectra and the largest singular values of
// the coupled and both decoupled systems. O(p³): p = 1000 runs once.
void BM_AnalyzeLifted(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  const SampledLinearModel model = Example1Model(p);
  const std::vector<Eigen::MatrixXd> learning = {
      LearningLaw::Alternating(0.34 / 0.099, p).matrix(),
      LearningLaw::Alternating(0.34 / 0.077, p).matrix()};
  for (auto _ : state) {
    const LiftedAnalysis analysis = AnalyzeLifted(model, learning);
    benchmark::DoNotOptimize(analysis.spectral_radius);
  }
  state.counters["lifted_size"] = 2 * p;
}
BENCHMARK(BM_AnalyzeLifted)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeLifted)->Arg(1000)->Iterations(1)->Unit(benchmark::kMillisecond);

// The same analysis matrix-free (AnalyzeLiftedMatrixFree): products by the recursions, σ_max
// by Lanczos to 1e-10; O(p) memory. Dense and matrix-free agree (matrix_free_lifted_test).
void BM_AnalyzeLiftedMatrixFree(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  const SampledLinearModel model = Example1Model(p);
  const std::vector<AxisLearningOperator> learning = {
      LearningOperatorOf(LearningLaw::Alternating(0.34 / 0.099, p)),
      LearningOperatorOf(LearningLaw::Alternating(0.34 / 0.077, p))};
  for (auto _ : state) {
    const LiftedAnalysis analysis = AnalyzeLiftedMatrixFree(model, learning);
    benchmark::DoNotOptimize(analysis.max_singular_value);
  }
  state.counters["lifted_size"] = 2 * p;
}
BENCHMARK(BM_AnalyzeLiftedMatrixFree)->Arg(50)->Arg(200)->Arg(1000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

BENCHMARK_MAIN();
