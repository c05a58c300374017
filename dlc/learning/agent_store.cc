#include "dlc/learning/agent_store.h"

#include <filesystem>
#include <stdexcept>

#include "dlc/storage/record_format.h"

namespace dlc {

namespace {

// Outputs format 4: the record format (dlc/storage/record_format.h), checksummed (format 1
// had none), with the session (format 2 had none), its vector as bytes (format 3 as text). The
// learned file (format 3; format 1 had no session, format 2 its vectors as text): the session,
// the memory's lines, then the report's (with its held inputs).
constexpr const char* kOutputsFormat = "dlc-axis-outputs";
constexpr int kOutputsVersion = 4;
constexpr int kOutputsSessionSince = 3;
constexpr const char* kLearnedFormat = "dlc-axis-learned";
constexpr int kLearnedVersion = 3;
constexpr int kLearnedSessionSince = 2;

// What a record of an older version lacks: refused naming it (a run is not resumed across dlc
// versions), not as an unknown format.
std::string OlderLacks(int version, int session_since) {
  return version < session_since
             ? "without the session it was written in, by which this dlc tells another run's "
               "memory from this run's"
             : "its vectors as text, which this dlc keeps as bytes";
}

// The one way out of a damaged agent file: start afresh.
std::runtime_error Damaged(const std::string& path, const std::string& problem) {
  return std::runtime_error(path + ": corrupt agent file (" + problem +
                            "); delete the --memory folder to start afresh");
}

// The newest record of `file`, its header read: nullopt when there is none. Every problem names
// the slot file and the fix. `passed_over` (when given): the record's damaged other slot.
// `previous` (when given): the body of the record before, when the other slot holds it.
std::optional<RecordReader> OpenRecord(SlottedFile& file, const char* format, int version,
                                       const char* what, int session_since,
                                       AgentStore::DamagedSlot* passed_over = nullptr,
                                       std::optional<std::string>* previous = nullptr) {
  std::optional<SlottedFile::Record> record;
  try {
    record = file.Load();
  } catch (const DurableFileError& e) {
    throw Damaged(e.path(), e.problem());
  }
  if (!record) return std::nullopt;
  if (passed_over != nullptr) {
    *passed_over = {record->passed_over, record->passed_over_problem};
  }
  if (previous != nullptr) *previous = std::move(record->previous_body);
  const std::string path = record->path;
  if (record->body.empty()) throw Damaged(path, "empty record");
  for (int older_version = 1; older_version < version; ++older_version) {
    const std::string older = std::string(format) + " " + std::to_string(older_version);
    if (record->body.compare(0, older.size() + 1, older + "\n") == 0) {
      throw std::runtime_error(path + ": written by an older dlc ('" + older + "', " +
                               OlderLacks(older_version, session_since) +
                               "); delete the --memory folder to start afresh");
    }
  }
  std::optional<RecordReader> reader(std::in_place, std::move(record->body),
                                     [path](const std::string& problem) {
                                       throw Damaged(path, problem);
                                     },
                                     record->first_line);
  reader->Header(format, version, what);
  return reader;
}

}  // namespace

AgentStore::AgentStore(std::string dir, int axis, const SyncCalls& syncs)
    : dir_(std::move(dir)),
      axis_(axis),
      learned_(Path(".learned"), syncs),
      outputs_(Path(".outputs"), syncs) {
  std::error_code error;
  std::filesystem::create_directories(dir_, error);
  if (error || !std::filesystem::is_directory(dir_)) {
    throw std::runtime_error("--memory " + dir_ + ": cannot create the folder: " +
                             error.message());
  }
}

std::string AgentStore::Path(const std::string& suffix) const {
  return (std::filesystem::path(dir_) / ("axis" + std::to_string(axis_) + suffix)).string();
}

void AgentStore::RefuseOlderFiles(const std::vector<std::string>& suffixes) const {
  for (const std::string& suffix : suffixes) {
    if (std::filesystem::exists(Path(suffix))) {
      throw std::runtime_error(Path(suffix) + ": written by an older dlc (this one keeps " +
                               learned_.slot_paths()[0] + " and .b, " +
                               outputs_.slot_paths()[0] +
                               " and .b); delete the --memory folder to start afresh");
    }
  }
}

namespace {

// Reads a learned record's memory and report into `learned`. Throws as `file` refuses.
void ReadLearned(RecordReader& file, const std::string& path, AgentStore::Learned& learned) {
  learned.session = file.Integer("session");
  learned.memory = AxisMemory::ReadFrom(file);
  AxisRepetitionReport& report = learned.report;
  report.rep = static_cast<int>(file.Count("rep"));
  report.axis = static_cast<int>(file.Count("report_axis"));
  report.max_abs_error = file.Real("max_abs_error");
  report.rms_error = file.Real("rms_error");
  report.desired = file.Vector("desired");
  report.output = file.Vector("output");
  report.input = file.Vector("reported_input");
  report.held = file.Flags("held");
  file.ExpectEnd();
  if (report.rep != learned.memory.completed_repetitions) {
    throw Damaged(path, "its report is of repetition " + std::to_string(report.rep) +
                            ", its memory has learned " +
                            std::to_string(learned.memory.completed_repetitions));
  }
}

}  // namespace

std::optional<AgentStore::Learned> AgentStore::LoadLearned(
    DamagedSlot* passed_over, std::optional<AxisRepetitionReport>* previous) const {
  std::optional<std::string> previous_body;
  std::optional<RecordReader> file =
      OpenRecord(learned_, kLearnedFormat, kLearnedVersion, "an axis learned state",
                 kLearnedSessionSince, passed_over,
                 previous != nullptr ? &previous_body : nullptr);
  if (!file) {
    // Memory and report apart (.memory, .report), then in one file written whole (.learned).
    RefuseOlderFiles({".memory", ".report", ".learned"});
    return std::nullopt;
  }
  // Filled in place and returned as is: moving a whole Learned into the optional made GCC warn,
  // wrongly, that the memory's optional identification may be read uninitialized.
  std::optional<Learned> loaded(std::in_place);
  ReadLearned(*file, learned_.path(), *loaded);
  if (previous != nullptr) {
    previous->reset();
    if (previous_body) {
      // Only a use beside the newest record (a repetition to answer again): one that does not
      // read, or is not of the repetition before, is not used, and costs nothing.
      try {
        RecordReader reader(
            std::move(*previous_body), [](const std::string& problem) {
              throw std::runtime_error(problem);
            },
            3);
        reader.Header(kLearnedFormat, kLearnedVersion, "an axis learned state");
        Learned before;
        ReadLearned(reader, learned_.path(), before);
        if (before.report.rep + 1 == loaded->report.rep) *previous = std::move(before.report);
      } catch (const std::exception&) {
        previous->reset();
      }
    }
  }
  return loaded;
}

void AgentStore::SaveLearned(const Learned& learned) const {
  const AxisRepetitionReport& report = learned.report;
  if (report.rep != learned.memory.completed_repetitions) {
    throw std::invalid_argument("AgentStore::SaveLearned: report of repetition " +
                                std::to_string(report.rep) + " with a memory that learned " +
                                std::to_string(learned.memory.completed_repetitions));
  }
  RecordWriter file(kLearnedFormat, kLearnedVersion);
  file.Field("session", learned.session);
  learned.memory.AppendTo(file);
  file.Field("rep", report.rep);
  file.Field("report_axis", report.axis);
  file.Field("max_abs_error", report.max_abs_error);
  file.Field("rms_error", report.rms_error);
  file.Vector("desired", report.desired);
  file.Vector("output", report.output);
  file.Vector("reported_input", report.input);
  file.Flags("held", report.held);
  learned_.Write(file.text());
}

std::optional<AgentStore::Outputs> AgentStore::LoadOutputs() const {
  std::optional<RecordReader> file =
      OpenRecord(outputs_, kOutputsFormat, kOutputsVersion, "an axis outputs file",
                 kOutputsSessionSince);
  if (!file) {
    RefuseOlderFiles({".outputs"});  // written whole
    return std::nullopt;
  }
  Outputs outputs;
  outputs.session = file->Integer("session");
  outputs.rep = static_cast<int>(file->Count("rep"));
  outputs.y = file->Vector("y");
  file->ExpectEnd();
  return outputs;
}

void AgentStore::SaveOutputs(const Outputs& outputs) const {
  RecordWriter file(kOutputsFormat, kOutputsVersion);
  file.Field("session", outputs.session);
  file.Field("rep", outputs.rep);
  file.Vector("y", outputs.y);
  outputs_.Write(file.text());
}

}  // namespace dlc
