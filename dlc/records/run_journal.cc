#include "dlc/records/run_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <utility>

#include "dlc/storage/durable_file.h"
#include "dlc/storage/record_format.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/common/session.h"

namespace dlc {
namespace {

// The header of the journal and of the completed record (their first block's first line).
// Version 2 keeps a repetition's vectors as bytes (1: as text, each on its line).
constexpr const char* kFormat = "dlc-coordinator-journal";
constexpr int kVersion = 2;
constexpr const char* kWhat = "a coordinator journal";

// The ways on, said at the end of every refusal: from another run's journal, and from a
// damaged one (which cannot be resumed).
constexpr const char* kRunAfresh =
    "to run afresh, delete the file (and the agents' --memory folders) or give another --out";

RunJournalError Foreign(const std::string& path, const std::string& problem) {
  return RunJournalError(path + ": " + problem +
                         "; to resume that run, start the coordinator with its arguments; " +
                         kRunAfresh);
}

RunJournalError Refused(const std::string& path, const std::string& problem) {
  return RunJournalError(path + ": " + problem + "; the run cannot be resumed from it: " +
                         kRunAfresh);
}

// The run's block: the header, then the run item by item.
std::string RunBlock(const RunJournal::Run& run) {
  RecordWriter block(kFormat, kVersion);
  block.Field("session", run.session);
  block.Field("num_axes", run.num_axes);
  block.Field("steps", run.steps);
  block.Field("sample_time", run.sample_time);
  block.Field("mode", ToString(run.mode));
  block.Field("repetitions", run.repetitions);
  block.Field("tolerance", run.tolerance);
  block.Field("max_error", run.limits.max_error);
  block.Field("max_input", run.limits.max_input);
  return block.Checksummed();
}

// A reader of one block's body whose every refusal names `block` and the file, e.g.
// "damaged coordinator journal (the block of repetition 2: line 14: bad number ...)".
RecordReader BlockReader(const std::string& body, int first_line, const std::string& block,
                         const std::string& path) {
  return RecordReader(body, [block, path](const std::string& problem) {
    throw Refused(path, "damaged coordinator journal (" + block + ": " + problem + ")");
  }, first_line);
}

RunJournal::Run ReadRun(const std::string& body, int first_line, const std::string& path) {
  RecordReader in = BlockReader(body, first_line, "run block", path);
  in.Header(kFormat, kVersion, kWhat);
  RunJournal::Run run;
  run.session = in.Integer("session");
  run.num_axes = static_cast<int>(in.Integer("num_axes"));
  run.steps = static_cast<int>(in.Integer("steps"));
  run.sample_time = in.Real("sample_time");
  RecordLine mode = in.Item("mode");
  const std::string name(mode.Word("the mode"));
  try {
    run.mode = ParseProtocolMode(name);
  } catch (const std::invalid_argument&) {
    mode.Fail("mode '" + name + "'");
  }
  mode.ExpectEnd();
  run.repetitions = static_cast<int>(in.Integer("repetitions"));
  run.tolerance = in.Real("tolerance");
  run.limits.max_error = in.Real("max_error");
  run.limits.max_input = in.Real("max_input");
  in.ExpectEnd();
  return run;
}

// The first difference between the journal's run and this one, e.g. "p = 100 there, 250 here",
// or "" when they are the same run (sessions aside).
std::string Difference(const RunJournal::Run& there, const RunJournal::Run& here) {
  const auto differs = [](const std::string& what, const std::string& a, const std::string& b) {
    return what + " " + a + " there, " + b + " here";
  };
  const auto number = [](double value) {
    std::array<char, 48> buffer;
    return std::string(FormatHexFloat(value, buffer));
  };
  if (there.num_axes != here.num_axes) {
    return differs("axes", std::to_string(there.num_axes), std::to_string(here.num_axes));
  }
  if (there.steps != here.steps) {
    return differs("p", std::to_string(there.steps), std::to_string(here.steps));
  }
  if (number(there.sample_time) != number(here.sample_time)) {
    return differs("T", number(there.sample_time), number(here.sample_time));
  }
  if (there.mode != here.mode) return differs("mode", ToString(there.mode), ToString(here.mode));
  if (there.repetitions != here.repetitions) {
    return differs("repetitions", std::to_string(there.repetitions),
                   std::to_string(here.repetitions));
  }
  if (number(there.tolerance) != number(here.tolerance)) {
    return differs("tolerance", number(there.tolerance), number(here.tolerance));
  }
  if (number(there.limits.max_error) != number(here.limits.max_error) ||
      number(there.limits.max_input) != number(here.limits.max_input)) {
    return differs("limits.max_error, max_input",
                   number(there.limits.max_error) + ", " + number(there.limits.max_input),
                   number(here.limits.max_error) + ", " + number(here.limits.max_input));
  }
  return "";
}

// A vector of `size` values (RecordWriter::Vector()).
Eigen::VectorXd ReadVector(RecordReader& in, const char* name, long size) {
  Eigen::VectorXd values = in.Vector(name);
  if (values.size() != size) in.Fail(std::string(name) + " has not " + std::to_string(size) + " values");
  return values;
}

std::vector<AxisRepetitionReport> ReadRepetition(const std::string& body, int first_line, int rep,
                                                 const RunJournal::Run& run,
                                                 const std::string& path) {
  RecordReader in =
      BlockReader(body, first_line, "the block of repetition " + std::to_string(rep), path);
  RecordLine first = in.Item("rep");
  if (first.Integer() != rep) {
    first.Fail("not of repetition " + std::to_string(rep) + ", the next one");
  }
  first.ExpectEnd();
  std::vector<AxisRepetitionReport> reports(run.num_axes);
  for (int i = 0; i < run.num_axes; ++i) {
    AxisRepetitionReport& r = reports[i];
    r.rep = rep;
    RecordLine axis = in.Item("axis");
    if (axis.Integer() != i) axis.Fail("axes out of order");
    r.axis = i;
    r.max_abs_error = axis.Real();
    r.rms_error = axis.Real();
    axis.ExpectEnd();
    r.desired = ReadVector(in, "desired", run.steps + 1);
    r.output = ReadVector(in, "output", run.steps + 1);
    r.input = ReadVector(in, "input", run.steps);
    r.held = in.Flags("held");
    if (!r.held.empty() && static_cast<long>(r.held.size()) != run.steps) {
      in.Fail("held has neither 0 nor p values");
    }
  }
  in.ExpectEnd();
  return reports;
}

DurableFileError SystemError(const std::string& path, const std::string& what) {
  return DurableFileError(path, what + ": " + std::strerror(errno));
}

// Appends `bytes` to `path` and makes them durable (fdatasync) before returning;
// `truncate_to` >= 0 first cuts the file to that length (a cut-off block).
void AppendDurably(const std::string& path, const std::string& bytes, long truncate_to = -1) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw SystemError(path, "cannot open for appending");
  const auto fail = [&](const std::string& what) {
    const DurableFileError error = SystemError(path, what);
    ::close(fd);
    return error;
  };
  if (truncate_to >= 0 && ::ftruncate(fd, truncate_to) != 0) throw fail("cannot truncate");
  if (!WriteAll(fd, bytes)) throw fail("write failed");
  if (::fdatasync(fd) != 0) throw fail("fdatasync failed");
  if (::close(fd) != 0) throw SystemError(path, "close failed");
}

// Refuses a file that does not begin with this format's header.
void CheckFormat(const std::string& text, const std::string& path) {
  if (text.empty()) throw Refused(path, "damaged coordinator journal (empty)");
  const std::string problem = RecordReader::HeaderProblem(
      std::string_view(text).substr(0, text.find('\n')), kFormat, kVersion, kWhat);
  if (!problem.empty()) throw Refused(path, "line 1: " + problem);
}

// Calls on_block(i, body, first_line) for each complete block of `text` (one ending with a line
// "end": FindRecordEnd) in order, once its checksum is checked (a wrong one is refused naming
// name(i)); first_line: the file's line on which the block begins. Returns the length of the
// complete blocks: what follows them is a block cut off by a kill.
template <typename Name, typename OnBlock>
std::size_t ForEachBlock(const std::string& text, const std::string& path, const Name& name,
                         const OnBlock& on_block) {
  std::size_t start = 0;
  int first_line = 1;  // of the block at `start`
  for (int block = 0; start < text.size(); ++block) {
    const std::optional<RecordExtent> extent =
        FindRecordEnd(std::string_view(text).substr(start));
    if (!extent) break;
    const ChecksumVerdict verdict = VerifyChecksum(text.substr(start, extent->bytes));
    if (!verdict.problem.empty()) {
      throw Refused(path,
                    "damaged coordinator journal (" + name(block) + ": " + verdict.problem + ")");
    }
    on_block(block, verdict.body, first_line);
    start += extent->bytes;
    first_line += extent->lines;
  }
  return start;
}

// "" when `there` (a recorded run) is the run `here` (sessions aside when here has none); else
// what differs, e.g. "of session 5, not of this run's --session 6".
std::string Mismatch(const RunJournal::Run& there, const RunJournal::Run& here) {
  if (here.session != 0 && there.session != here.session) {
    return "of session " + std::to_string(there.session) + ", not of this run's --session " +
           std::to_string(here.session);
  }
  if (const std::string difference = Difference(there, here); !difference.empty()) {
    return "of another run (" + difference + ")";
  }
  return "";
}

// The completed record's second block: "completed <repetitions> exit <code>".
std::string CompletionBlock(int repetitions, int exit_code) {
  RecordWriter block;
  block.Field("completed", repetitions, "exit", exit_code);
  return block.Checksummed();
}

std::string CompletedPath(const std::string& journal_path) {
  return (std::filesystem::path(journal_path).parent_path() / kRunCompletedFileName).string();
}

}  // namespace

RunJournal::RunJournal(std::string path, Run run) : path_(std::move(path)), run_(run) {
  const std::optional<std::string> text = ReadFileIfExists(path_);
  if (!text) {
    if (run_.session == 0) run_.session = NewSessionId();
    WriteFileAtomically(path_, RunBlock(run_));
    return;
  }
  CheckFormat(*text, path_);
  const auto name = [](int block) {
    return block == 0 ? std::string("run block")
                      : "the block of repetition " + std::to_string(block);
  };
  int blocks = 0;
  const std::size_t good = ForEachBlock(*text, path_, name, [&](int block, const std::string& body,
                                                                 int first_line) {
    if (block == 0) {
      const Run there = ReadRun(body, first_line, path_);
      if (const std::string mismatch = Mismatch(there, run_); !mismatch.empty()) {
        throw Foreign(path_, "a journal " + mismatch);
      }
      run_.session = there.session;
    } else {
      recorded_.push_back(ReadRepetition(body, first_line, block, run_, path_));
      if (block > run_.repetitions) {
        throw Refused(path_, "damaged coordinator journal (more repetitions than the run's " +
                                 std::to_string(run_.repetitions) + ")");
      }
    }
    blocks = block + 1;
  });
  if (blocks == 0) {
    throw Refused(path_, "damaged coordinator journal (no complete run block)");
  }
  size_ = static_cast<int>(recorded_.size());
  if (good < text->size()) AppendDurably(path_, "", static_cast<long>(good));
}

RunJournal::Run RunJournal::RecordedRun(const std::string& path) {
  const std::optional<std::string> text = ReadFileIfExists(path);
  if (!text) throw RunJournalError(path + ": no such coordinator journal");
  CheckFormat(*text, path);
  std::optional<Run> run;
  ForEachBlock(*text, path, [](int) { return std::string("run block"); },
               [&](int block, const std::string& body, int first_line) {
                 if (block == 0) run = ReadRun(body, first_line, path);
               });
  if (!run) throw Refused(path, "damaged coordinator journal (no complete run block)");
  return *run;
}

void RunJournal::Append(const std::vector<AxisRepetitionReport>& reports) {
  const int rep = size_ + 1;
  if (static_cast<int>(reports.size()) != run_.num_axes) {
    throw std::invalid_argument("RunJournal::Append: " + std::to_string(reports.size()) +
                                " reports for " + std::to_string(run_.num_axes) + " axes");
  }
  std::size_t bytes = 16;
  for (int i = 0; i < run_.num_axes; ++i) {
    const AxisRepetitionReport& r = reports[i];
    if (r.rep != rep || r.axis != i) {
      throw std::invalid_argument("RunJournal::Append: report of rep " + std::to_string(r.rep) +
                                  " axis " + std::to_string(r.axis) + " where rep " +
                                  std::to_string(rep) + " axis " + std::to_string(i) +
                                  " is next");
    }
    bytes += 160 + 8 * (r.desired.size() + r.output.size() + r.input.size() + r.held.size());
  }
  RecordWriter block;
  block.Reserve(bytes);
  block.Field("rep", rep);
  for (const AxisRepetitionReport& r : reports) {
    block.Field("axis", r.axis, r.max_abs_error, r.rms_error);
    block.Vector("desired", r.desired);
    block.Vector("output", r.output);
    block.Vector("input", r.input);
    block.Flags("held", r.held);
  }
  std::string body = block.Release();
  AppendChecksum(body);
  AppendDurably(path_, body);
  ++size_;
}

void RunJournal::Complete(int exit_code) {
  // The record first: killed between the two, the folder holds both and reads as completed.
  WriteFileAtomically(CompletedPath(path_), RunBlock(run_) + CompletionBlock(size_, exit_code));
  Remove();
}

std::optional<RunJournal::Completed> RunJournal::FindCompleted(const std::string& journal_path,
                                                               const Run& run) {
  const std::string path = CompletedPath(journal_path);
  const std::optional<std::string> text = ReadFileIfExists(path);
  if (!text) return std::nullopt;
  const auto refused = [&](const std::string& problem) {
    return RunJournalError(path + ": " + problem +
                           "; its results are in this folder: give another --out, or --force "
                           "to delete them and run again");
  };
  CheckFormat(*text, path);
  Completed completed;
  completed.path = path;
  int blocks = 0;
  const std::size_t good = ForEachBlock(
      *text, path, [](int block) { return std::string(block == 0 ? "run block" : "completion block"); },
      [&](int block, const std::string& body, int first_line) {
        if (block == 0) {
          completed.run = ReadRun(body, first_line, path);
          if (const std::string mismatch = Mismatch(completed.run, run); !mismatch.empty()) {
            throw refused("the record of a completed run " + mismatch);
          }
        } else if (block == 1) {
          RecordReader in = BlockReader(body, first_line, "completion block", path);
          RecordLine line = in.Item("completed", "<repetitions> exit <code>");
          completed.repetitions = static_cast<int>(line.Integer());
          line.ExpectWord("exit");
          completed.exit_code = static_cast<int>(line.Integer());
          line.ExpectEnd();
          in.ExpectEnd();
        }
        blocks = block + 1;
      });
  if (blocks != 2 || good != text->size()) {
    throw Refused(path, "damaged record of a completed run (not a run block and a completion "
                        "block)");
  }
  return completed;
}

void RunJournal::Remove() {
  if (::unlink(path_.c_str()) != 0 && errno != ENOENT) throw SystemError(path_, "cannot delete");
}

}  // namespace dlc
