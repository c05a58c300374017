// The mujoco plant's cost against MuJoCo itself, on the shipped MJCF polar robot
// (scenarios/mujoco_polar_robot.yaml, RK4 at 1 ms, T = 0.1 s: 100 mj_step per sample): one
// sample of the plant (the servo at every integrator stage, the held input, the finiteness
// check) against the same 100 mj_step with a constant qfrc_applied and no servo. The issue's
// goal: at most 10 % overhead. And the six-joint UR5e-class arm
// (scenarios/mujoco_ur5e_class_arm.yaml): repetitions per second in one process, and samples
// per second in lock-step over real processes (dlc launch, six agents; enters a private
// network namespace itself).

#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "bench/bench_support.h"
#include "dlc/plants/mujoco/mujoco_plant.h"
#include "dlc/plants/plant.h"
#include "dlc/scenario/scenario.h"
#include "dlc/study/study.h"

namespace dlc {
namespace {

const std::string kScenario = std::string(DLC_SOURCE_DIR) + "/scenarios/mujoco_polar_robot.yaml";
const std::string kArm = std::string(DLC_SOURCE_DIR) + "/scenarios/mujoco_ur5e_class_arm.yaml";

void BM_MujocoPlantSample(benchmark::State& state) {
  const std::unique_ptr<Plant> plant = MakePlant(LoadScenario(kScenario));
  const Eigen::Vector2d input(1.0, 0.5);
  for (auto _ : state) {
    if (plant->step() == plant->steps()) plant->Reset();
    plant->Step(input);
    benchmark::DoNotOptimize(plant->Measure());
  }
  state.counters["mj_steps_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations()) *
          dynamic_cast<const MujocoPlant&>(*plant).substeps(),
      benchmark::Counter::kIsRate);
}

// The bare loop: the same model and steps, the force held in qfrc_applied (no servo). The
// plant built first installs dlc's mjcb_control, which returns at once here: no plant steps.
void BM_BareMjStepSample(benchmark::State& state) {
  const std::unique_ptr<Plant> plant = MakePlant(LoadScenario(kScenario));
  const auto& mujoco = dynamic_cast<const MujocoPlant&>(*plant);
  char error[1000] = "";
  mjModel* model = mj_loadXML(LoadScenario(kScenario).plant.mujoco.model_path.c_str(), nullptr,
                              error, sizeof(error));
  if (model == nullptr) {
    state.SkipWithError(error);
    return;
  }
  mjData* data = mj_makeData(model);
  data->qpos[1] = 0.4;  // r, as the plant starts
  data->qfrc_applied[0] = 0.5;
  data->qfrc_applied[1] = 1.0;
  int step = 0;
  for (auto _ : state) {
    if (step++ == plant->steps()) {
      mj_resetData(model, data);
      data->qpos[1] = 0.4;
      step = 1;
    }
    for (int s = 0; s < mujoco.substeps(); ++s) mj_step(model, data);
    benchmark::DoNotOptimize(data->qpos[0]);
  }
  state.counters["mj_steps_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * mujoco.substeps(), benchmark::Counter::kIsRate);
  mj_deleteData(data);
  mj_deleteModel(model);
}

BENCHMARK(BM_MujocoPlantSample)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareMjStepSample)->Unit(benchmark::kMicrosecond);

// The whole in-process study of the six-joint arm, 5 repetitions (p = 10) per iteration, plant
// construction and C_iB_i included: items_per_second is repetitions per second.
void BM_Ur5eClassArmInProcess(benchmark::State& state) {
  const Scenario scenario = LoadScenario(kArm, {"repetitions=5"});
  for (auto _ : state) {
    const RunRecord record = RunInProcessStudy(scenario);
    benchmark::DoNotOptimize(record.repetitions.back().back().max_abs_error);
  }
  state.SetItemsProcessed(state.iterations() * scenario.repetitions);
}
BENCHMARK(BM_Ur5eClassArmInProcess)->Unit(benchmark::kMillisecond);

// dlc launch of the six-joint arm (plant_server, six axis_agents, coordinator over udpm), 6
// repetitions of p = 10, timed between the coordinator's first and last progress lines.
void BM_Ur5eClassArmLockStep(benchmark::State& state) {
  long samples = 0;
  double seconds = 0;
  for (auto _ : state) {
    const bench::LaunchTiming r = bench::TimeLaunchOf(kArm, 6, 10);
    state.SetIterationTime(r.seconds);
    samples += r.samples;
    seconds += r.seconds;
  }
  state.counters["samples_per_s"] = samples / seconds;
}
BENCHMARK(BM_Ur5eClassArmLockStep)->Iterations(2)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  return dlc::bench::RunBenchmarksInPrivateNetwork(argc, argv, "mujoco_plant_bench");
}
