// The mujoco plant's cost against MuJoCo itself, on the shipped MJCF polar robot
// (scenarios/mujoco_polar_robot.yaml, RK4 at 1 ms, T = 0.1 s: 100 mj_step per sample): one
// sample of the plant (the servo at every integrator stage, the held input, the finiteness
// check) against the same 100 mj_step with a constant qfrc_applied and no servo. The issue's
// goal: at most 10 % overhead.

#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "dlc/plants/mujoco/mujoco_plant.h"
#include "dlc/plants/plant.h"
#include "dlc/scenario/scenario.h"

namespace dlc {
namespace {

const std::string kScenario = std::string(DLC_SOURCE_DIR) + "/scenarios/mujoco_polar_robot.yaml";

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

}  // namespace
}  // namespace dlc

BENCHMARK_MAIN();
