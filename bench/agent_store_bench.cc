// What an agent's durable state costs per repetition (AgentStore), at p = 50 and 1000, on the
// temporary directory's file system and on /dev/shm (tmpfs, where fsync is free), so that the
// share of the syncs and of formatting can be read apart. Each record is a SlottedFile: text,
// checksum, written in place into the older of two slots, one fdatasync (dlc/storage/slotted_file.h).
// The counter syncs_per_repetition counts every fsync and fdatasync (SyncCalls), the two slots'
// creation included (four syncs a record, once).
// BM_DurableWrite compares the mechanisms alone on the very bytes of the learned record:
// in place into a slot against the whole file written atomically (WriteFileAtomically: temporary,
// fsync, rename, folder fsync), as every record was before slots.
// With the agent's allocator settings (KeepFreedMemory); `agent_store_bench
// --trimming-allocator` runs with glibc's.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/learned_record.h"
#include "dlc/learning/agent_store.h"
#include "dlc/app/process_main.h"
#include "dlc/storage/durable_file.h"
#include "dlc/storage/slotted_file.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

fs::path Folder(bool tmpfs) {
  return (tmpfs ? fs::path("/dev/shm") : fs::temp_directory_path()) / "dlc_agent_store_bench";
}

// The benchmark's folder for its second argument (0: the temporary folder, else /dev/shm),
// emptied and labelled; nothing (the benchmark skipped) when there is no /dev/shm.
std::optional<fs::path> FreshFolder(benchmark::State& state) {
  const bool tmpfs = state.range(1) != 0;
  if (tmpfs && !fs::is_directory("/dev/shm")) {
    state.SkipWithError("no /dev/shm");
    return std::nullopt;
  }
  const fs::path dir = Folder(tmpfs);
  fs::remove_all(dir);
  state.SetLabel(tmpfs ? "/dev/shm" : fs::temp_directory_path().string());
  return dir;
}

// The system's syncs, counted.
SyncCalls Counting(long& count) {
  const SyncCalls& system = SystemSyncCalls();
  return {[&count, &system](int fd) { ++count; return system.file(fd); },
          [&count, &system](int fd) { ++count; return system.data(fd); },
          [&count, &system](int fd) { ++count; return system.folder(fd); }};
}

// One repetition's writes: a lock-step agent saves its outputs before the last acknowledgement,
// then what it learned (memory and report, one file) at END; a realtime or batch agent learns
// when the history comes and saves only what it learned.
void AgentWrites(benchmark::State& state, bool lockstep) {
  const int p = static_cast<int>(state.range(0));
  const std::optional<fs::path> folder = FreshFolder(state);
  if (!folder) return;
  const fs::path& dir = *folder;
  long syncs = 0;
  const AgentStore store(dir.string(), 0, Counting(syncs));
  const AgentStore::Outputs outputs{1, Eigen::VectorXd::Random(p + 1)};
  // A run's records (y* the same, each input reported the repetition after it is learned), as
  // an agent writes them: what its store formats once and reuses is what a run lets it.
  const std::vector<AgentStore::Learned> run = bench::LearnedInARun(p, 64);
  std::size_t j = 0;
  for (auto _ : state) {
    if (lockstep) store.SaveOutputs(outputs);
    store.SaveLearned(run[j]);
    if (++j == run.size()) j = 0;
  }
  state.counters["syncs_per_repetition"] =
      benchmark::Counter(static_cast<double>(syncs), benchmark::Counter::kAvgIterations);
  fs::remove_all(dir);
}

// The learned record's bytes at p written durably, over and over: in place into a slot
// (slotted) or as a whole file, atomically (the way before slots).
void DurableWrite(benchmark::State& state, bool slotted) {
  const int p = static_cast<int>(state.range(0));
  const std::optional<fs::path> folder = FreshFolder(state);
  if (!folder) return;
  const fs::path& dir = *folder;
  std::string body;
  {
    AgentStore store(dir.string(), 0);
    store.SaveLearned(bench::LearnedAt(p));
    body = SlottedFile((dir / "axis0.learned").string()).Load()->body;
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  long syncs = 0;
  const SyncCalls counting = Counting(syncs);
  SlottedFile file((dir / "record").string(), counting);
  const std::string path = (dir / "record").string();
  for (auto _ : state) {
    if (slotted) {
      file.Write(body);
    } else {
      // As AgentFileWriter::WriteTo(path) did: the lines, their checksum, the file.
      WriteFileAtomically(path, WithChecksum(body), counting);
    }
  }
  state.counters["syncs_per_write"] =
      benchmark::Counter(static_cast<double>(syncs), benchmark::Counter::kAvgIterations);
  state.counters["bytes"] = static_cast<double>(fs::file_size(
      slotted ? file.slot_paths()[0] : path));
  fs::remove_all(dir);
}

void BM_LockStepAgentWritesPerRepetition(benchmark::State& state) { AgentWrites(state, true); }
void BM_HistoryAgentWritesPerRepetition(benchmark::State& state) { AgentWrites(state, false); }
BENCHMARK(BM_LockStepAgentWritesPerRepetition)
    ->Args({50, 0})->Args({50, 1})->Args({1000, 0})->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HistoryAgentWritesPerRepetition)
    ->Args({50, 0})->Args({50, 1})->Args({1000, 0})->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);

void BM_DurableWriteInPlaceSlot(benchmark::State& state) { DurableWrite(state, true); }
void BM_DurableWriteWholeFileAtomically(benchmark::State& state) { DurableWrite(state, false); }
BENCHMARK(BM_DurableWriteInPlaceSlot)
    ->Args({1000, 0})->Args({1000, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DurableWriteWholeFileAtomically)
    ->Args({1000, 0})->Args({1000, 1})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dlc

// As in axis_agent's main(): freed memory stays in the process (dlc/app/process_main.h).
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
