#include "dlc/learning/axis_memory.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "dlc/common/bit_identical.h"
#include "dlc/storage/durable_file.h"
#include "dlc/storage/record_format.h"

namespace dlc {
namespace {

// File format (the record format, dlc/storage/record_format.h):
//   dlc-axis-memory 2             (1: its vectors as text, a number a line)
//   axis <i>
//   completed_repetitions <j>
//   steps <p>
//   input <p> binary64            followed by the p values' bytes
//   last_error <0 or p> binary64  followed by that many values' bytes
//   identification_...   only when identifying (InputInfluenceIdentification::AppendTo)
//   checksum <16 hex digits: FNV-1a 64 of every byte above this line>
//   end
constexpr const char* kFormat = "dlc-axis-memory";
constexpr int kVersion = 2;

std::runtime_error Error(const std::string& path, const std::string& problem) {
  return std::runtime_error("axis memory " + path + ": " + problem);
}

// The file is its own record: its header names it.
constexpr const char* kWhat = "an axis memory file";

}  // namespace

void AxisMemory::AppendTo(RecordWriter& file) const {
  if (last_error.size() != 0 && last_error.size() != input.size()) {
    throw std::invalid_argument("cannot save: last_error has " +
                                std::to_string(last_error.size()) + " entries, expected 0 or p = " +
                                std::to_string(input.size()));
  }
  file.Field("axis", axis);
  file.Field("completed_repetitions", completed_repetitions);
  file.Field("steps", static_cast<long>(input.size()));
  file.Vector("input", input);
  file.Vector("last_error", last_error);
  if (identification) identification->AppendTo(file);
}

AxisMemory AxisMemory::ReadFrom(RecordReader& file) {
  AxisMemory memory;
  memory.axis = static_cast<int>(file.Count("axis"));
  memory.completed_repetitions = static_cast<int>(file.Count("completed_repetitions"));
  const long steps = file.Count("steps");
  memory.input = file.Vector("input");
  if (memory.input.size() != steps) file.Fail("input size differs from steps");
  memory.last_error = file.Vector("last_error");
  if (memory.last_error.size() != 0 && memory.last_error.size() != steps) {
    file.Fail("last_error has " + std::to_string(memory.last_error.size()) +
              " entries, expected 0 or " + std::to_string(steps));
  }
  if (file.NextIs(InputInfluenceIdentification::kFirstItem)) {
    memory.identification = InputInfluenceIdentification::ReadFrom(file, steps);
  }
  return memory;
}

void AxisMemory::Save(const std::string& path) const {
  RecordWriter file(kFormat, kVersion);
  try {
    AppendTo(file);
    WriteFileAtomically(path, file.Checksummed());
  } catch (const std::invalid_argument& e) {
    throw Error(path, e.what());
  } catch (const DurableFileError& e) {
    throw Error(path, e.problem());
  }
}

std::optional<AxisMemory> AxisMemory::Load(const std::string& path) {
  std::optional<RecordReader> file = RecordReader::OpenChecksummed(
      path, kFormat, kVersion, kWhat,
      [&path](const std::string& problem) { throw Error(path, problem); });
  if (!file) return std::nullopt;
  AxisMemory memory = ReadFrom(*file);
  file->ExpectEnd();
  return memory;
}

// Bit-for-bit equality, so a memory equals what Load() returns for it (also for -0.0 and NaN).
bool operator==(const AxisMemory& a, const AxisMemory& b) {
  return a.axis == b.axis && a.completed_repetitions == b.completed_repetitions &&
         BitIdentical(a.input, b.input) && BitIdentical(a.last_error, b.last_error) &&
         a.identification == b.identification;
}

}  // namespace dlc
