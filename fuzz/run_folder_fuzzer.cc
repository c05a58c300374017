// libFuzzer harness: a run's folder as `dlc plot` reads it (dlc/records/run_record_reader.h),
// then drawn (WritePlots). The input is errors.csv, a NUL byte, and history.csv. Bad files must
// end in an exception that derives from std::exception and says what is wrong (dlc reports
// e.what() and exits); a crash, a hang, a leak, undefined behaviour or a record that breaks its
// own invariants is a finding. Seeds: fuzz/corpus/run_folder/.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "dlc/records/run_record.h"
#include "dlc/records/run_record_reader.h"

namespace {

namespace fs = std::filesystem;

// One folder per fuzzing process, rewritten for every input.
const fs::path& Scratch() {
  static const fs::path dir =
      fs::temp_directory_path() / ("dlc_run_folder_fuzzer_" + std::to_string(::getpid()));
  return dir;
}

void RemoveScratch() {
  std::error_code ignored;
  fs::remove_all(Scratch(), ignored);
}

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "run_folder_fuzzer: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fs::create_directories(Scratch());
  std::atexit(RemoveScratch);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dlc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t split = text.find('\0');
  std::ofstream(Scratch() / "errors.csv", std::ios::binary | std::ios::trunc)
      << text.substr(0, split);
  std::ofstream(Scratch() / "history.csv", std::ios::binary | std::ios::trunc)
      << (split == std::string::npos ? std::string() : text.substr(split + 1));
  try {
    const int total = CountRepetitions(Scratch().string());
    if (total < 1) Finding("CountRepetitions accepted a run without repetitions");
    const std::vector<int> whole = {1, total};
    const RunRecord record = ReadRunRecord(Scratch().string(), whole);
    if (record.num_axes < 1 || static_cast<int>(record.repetitions.size()) != total) {
      Finding("ReadRunRecord returned a record without axes or of another length");
    }
    for (int rep : whole) {
      for (const AxisRepetitionReport& report : record.repetitions[rep - 1]) {
        if (report.input.size() < 1 || report.desired.size() != report.input.size() + 1 ||
            report.output.size() != report.desired.size()) {
          Finding("a whole repetition whose histories disagree in length");
        }
      }
    }
    WritePlots(record, whole, (Scratch() / "plots").string(), "fuzz");
  } catch (const std::exception& e) {
    if (std::string(e.what()).empty()) Finding("an error without a message");
  }
  return 0;
}
