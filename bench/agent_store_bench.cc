// What an agent's durable state costs per repetition (AgentStore), at p = 50 and 1000, on the
// temporary directory's file system and on /dev/shm (tmpfs, where fsync is free), so that the
// share of fsync and of formatting can be read apart. Each file is written atomically: text,
// checksum, fsync, rename, fsync of the folder (core/durable_file.h). With the agent's allocator
// settings (KeepFreedMemory); `agent_store_bench --trimming-allocator` runs with glibc's.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "axis_agent/agent_store.h"
#include "cli/process_main.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

fs::path Folder(bool tmpfs) {
  return (tmpfs ? fs::path("/dev/shm") : fs::temp_directory_path()) / "dlc_agent_store_bench";
}

// One repetition's writes: a lock-step agent saves its outputs before the last acknowledgement,
// then what it learned (memory and report, one file) at END; a realtime or batch agent learns
// when the history comes and saves only what it learned.
void AgentWrites(benchmark::State& state, bool lockstep) {
  const int p = static_cast<int>(state.range(0));
  const bool tmpfs = state.range(1) != 0;
  const fs::path dir = Folder(tmpfs);
  if (tmpfs && !fs::is_directory("/dev/shm")) {
    state.SkipWithError("no /dev/shm");
    return;
  }
  const AgentStore store(dir.string(), 0);
  const AgentStore::Outputs outputs{1, Eigen::VectorXd::Random(p + 1)};
  AxisRepetitionReport report;
  report.rep = 1;
  report.desired = Eigen::VectorXd::Random(p + 1);
  report.output = Eigen::VectorXd::Random(p + 1);
  report.input = Eigen::VectorXd::Random(p);
  AxisMemory memory;
  memory.completed_repetitions = 1;  // = report.rep
  memory.input = Eigen::VectorXd::Random(p);
  memory.last_error = Eigen::VectorXd::Random(p);
  for (auto _ : state) {
    if (lockstep) store.SaveOutputs(outputs);
    store.SaveLearned({memory, report});
  }
  fs::remove_all(dir);
  state.SetLabel(tmpfs ? "/dev/shm" : fs::temp_directory_path().string());
}

void BM_LockStepAgentWritesPerRepetition(benchmark::State& state) { AgentWrites(state, true); }
void BM_HistoryAgentWritesPerRepetition(benchmark::State& state) { AgentWrites(state, false); }
BENCHMARK(BM_LockStepAgentWritesPerRepetition)
    ->Args({50, 0})->Args({50, 1})->Args({1000, 0})->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HistoryAgentWritesPerRepetition)
    ->Args({50, 0})->Args({50, 1})->Args({1000, 0})->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

// As in axis_agent's main(): freed memory stays in the process (cli/process_main.h).
int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--trimming-allocator") {
    --argc;
    ++argv;  // glibc's default, for comparison
  } else {
    dlc::KeepFreedMemory();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
