#include "dlc/records/run_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <utility>

#include "dlc/storage/durable_file.h"
#include "dlc/common/protocol_mode.h"
#include "dlc/common/session.h"

namespace dlc {
namespace {

constexpr const char* kFormat = "dlc-coordinator-journal 1";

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

void AppendNumber(std::string& text, double value) {
  std::array<char, 48> buffer;
  text += FormatHexFloat(value, buffer);
}

// "<name> <n> <v0> ... <vn-1>\n": a vector on one line.
template <typename Values>
void AppendVector(std::string& text, const char* name, const Values& values, long size) {
  text += name;
  text += ' ';
  text += std::to_string(size);
  for (long k = 0; k < size; ++k) {
    text += ' ';
    AppendNumber(text, static_cast<double>(values[k]));
  }
  text += '\n';
}

std::string RunBlock(const RunJournal::Run& run) {
  std::string body = std::string(kFormat) + "\n";
  body += "session " + std::to_string(run.session) + "\n";
  body += "num_axes " + std::to_string(run.num_axes) + "\n";
  body += "steps " + std::to_string(run.steps) + "\n";
  body += "sample_time ";
  AppendNumber(body, run.sample_time);
  body += "\nmode " + ToString(run.mode) + "\n";
  body += "repetitions " + std::to_string(run.repetitions) + "\n";
  body += "tolerance ";
  AppendNumber(body, run.tolerance);
  body += "\nmax_error ";
  AppendNumber(body, run.limits.max_error);
  body += "\nmax_input ";
  AppendNumber(body, run.limits.max_input);
  body += "\n";
  return WithChecksum(body);
}

// Reads one block's body word by word; every problem names the block.
class BlockReader {
 public:
  BlockReader(const std::string& body, std::string block, const std::string& path)
      : in_(body), block_(std::move(block)), path_(path) {}

  void Expect(const std::string& word) {
    if (Word() != word) throw Damaged("expected '" + word + "'");
  }
  std::string Word() {
    std::string word;
    if (!(in_ >> word)) throw Damaged("ends early");
    return word;
  }
  long Integer() {
    const std::string word = Word();
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(word.c_str(), &end, 10);
    if (word.empty() || *end != '\0' || errno != 0) throw Damaged("'" + word + "' is no integer");
    return value;
  }
  double Number() {
    const std::string word = Word();
    const std::optional<double> value = ParseHexFloat(word);
    if (!value) throw Damaged("'" + word + "' is no number");
    return *value;
  }
  Eigen::VectorXd Vector(const std::string& name, long size) {
    Expect(name);
    if (Integer() != size) throw Damaged(name + " has not " + std::to_string(size) + " values");
    Eigen::VectorXd values(size);
    for (long k = 0; k < size; ++k) values(k) = Number();
    return values;
  }
  void ExpectEnd() {
    std::string extra;
    if (in_ >> extra) throw Damaged("unexpected '" + extra + "'");
  }
  RunJournalError Damaged(const std::string& problem) const {
    return Refused(path_, "damaged coordinator journal (" + block_ + ": " + problem + ")");
  }

 private:
  std::istringstream in_;
  std::string block_;
  const std::string& path_;
};

RunJournal::Run ReadRun(const std::string& body, const std::string& path) {
  // Precondition: the body begins with the format line (checked on the whole file first).
  BlockReader in(body.substr(std::strlen(kFormat)), "run block", path);
  RunJournal::Run run;
  in.Expect("session");
  run.session = in.Integer();
  in.Expect("num_axes");
  run.num_axes = static_cast<int>(in.Integer());
  in.Expect("steps");
  run.steps = static_cast<int>(in.Integer());
  in.Expect("sample_time");
  run.sample_time = in.Number();
  in.Expect("mode");
  const std::string mode = in.Word();
  try {
    run.mode = ParseProtocolMode(mode);
  } catch (const std::invalid_argument&) {
    throw in.Damaged("mode '" + mode + "'");
  }
  in.Expect("repetitions");
  run.repetitions = static_cast<int>(in.Integer());
  in.Expect("tolerance");
  run.tolerance = in.Number();
  in.Expect("max_error");
  run.limits.max_error = in.Number();
  in.Expect("max_input");
  run.limits.max_input = in.Number();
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

std::vector<AxisRepetitionReport> ReadRepetition(const std::string& body, int rep,
                                                 const RunJournal::Run& run,
                                                 const std::string& path) {
  BlockReader in(body, "the block of repetition " + std::to_string(rep), path);
  in.Expect("rep");
  if (in.Integer() != rep) {
    throw in.Damaged("not of repetition " + std::to_string(rep) + ", the next one");
  }
  std::vector<AxisRepetitionReport> reports(run.num_axes);
  for (int i = 0; i < run.num_axes; ++i) {
    AxisRepetitionReport& r = reports[i];
    r.rep = rep;
    in.Expect("axis");
    if (in.Integer() != i) throw in.Damaged("axes out of order");
    r.axis = i;
    r.max_abs_error = in.Number();
    r.rms_error = in.Number();
    r.desired = in.Vector("desired", run.steps + 1);
    r.output = in.Vector("output", run.steps + 1);
    r.input = in.Vector("input", run.steps);
    in.Expect("held");
    const long held = in.Integer();
    if (held != 0 && held != run.steps) throw in.Damaged("held has neither 0 nor p values");
    for (long k = 0; k < held; ++k) {
      const double flag = in.Number();
      if (flag != 0.0 && flag != 1.0) throw in.Damaged("held flags are 0 or 1");
      r.held.push_back(static_cast<std::int8_t>(flag));
    }
  }
  in.ExpectEnd();
  return reports;
}

DurableFileError SystemError(const std::string& path, const std::string& what) {
  return DurableFileError(path, what + ": " + std::strerror(errno));
}

// Appends `bytes` to `path` and makes them durable (fdatasync) before returning; `truncate_to`
// >= 0 first cuts the file to that length (a cut-off block).
void AppendDurably(const std::string& path, const std::string& bytes, long truncate_to = -1) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw SystemError(path, "cannot open for appending");
  const auto fail = [&](const std::string& what) {
    const DurableFileError error = SystemError(path, what);
    ::close(fd);
    return error;
  };
  if (truncate_to >= 0 && ::ftruncate(fd, truncate_to) != 0) throw fail("cannot truncate");
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd) != 0) throw fail("fdatasync failed");
  if (::close(fd) != 0) throw SystemError(path, "close failed");
}

// Refuses a file that does not begin with this format's line.
void CheckFormat(const std::string& text, const std::string& path) {
  if (text.empty()) throw Refused(path, "damaged coordinator journal (empty)");
  if (text.compare(0, std::strlen(kFormat) + 1, std::string(kFormat) + "\n") != 0) {
    throw Refused(path, "not a coordinator journal of this dlc (its first line is not '" +
                            std::string(kFormat) + "')");
  }
}

// Calls on_block(i, body) for each complete block of `text` (one ending with a line "end") in
// order, once its checksum is checked (a wrong one is refused naming name(i)). Returns the
// length of the complete blocks: what follows them is a block cut off by a kill.
template <typename Name, typename OnBlock>
std::size_t ForEachBlock(const std::string& text, const std::string& path, const Name& name,
                         const OnBlock& on_block) {
  std::size_t start = 0;
  std::size_t good = 0;
  int block = 0;
  for (std::size_t line = 0; line < text.size();) {
    const std::size_t newline = text.find('\n', line);
    if (newline == std::string::npos) break;
    if (text.compare(line, newline - line, "end") == 0) {
      const ChecksumVerdict verdict = VerifyChecksum(text.substr(start, newline + 1 - start));
      if (!verdict.problem.empty()) {
        throw Refused(path,
                      "damaged coordinator journal (" + name(block) + ": " + verdict.problem + ")");
      }
      on_block(block, verdict.body);
      ++block;
      start = good = newline + 1;
    }
    line = newline + 1;
  }
  return good;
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
  return WithChecksum("completed " + std::to_string(repetitions) + " exit " +
                      std::to_string(exit_code) + "\n");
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
  const std::size_t good = ForEachBlock(*text, path_, name, [&](int block, const std::string& body) {
    if (block == 0) {
      const Run there = ReadRun(body, path_);
      if (const std::string mismatch = Mismatch(there, run_); !mismatch.empty()) {
        throw Foreign(path_, "a journal " + mismatch);
      }
      run_.session = there.session;
    } else {
      recorded_.push_back(ReadRepetition(body, block, run_, path_));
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
               [&](int block, const std::string& body) {
                 if (block == 0) run = ReadRun(body, path);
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
    bytes += 64 + 24 * (r.desired.size() + r.output.size() + r.input.size()) + 4 * r.held.size();
  }
  std::string body;
  body.reserve(bytes);
  body += "rep " + std::to_string(rep) + "\n";
  for (const AxisRepetitionReport& r : reports) {
    body += "axis " + std::to_string(r.axis) + " ";
    AppendNumber(body, r.max_abs_error);
    body += ' ';
    AppendNumber(body, r.rms_error);
    body += '\n';
    AppendVector(body, "desired", r.desired, r.desired.size());
    AppendVector(body, "output", r.output, r.output.size());
    AppendVector(body, "input", r.input, r.input.size());
    AppendVector(body, "held", r.held, static_cast<long>(r.held.size()));
  }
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
      [&](int block, const std::string& body) {
        if (block == 0) {
          completed.run = ReadRun(body, path);
          if (const std::string mismatch = Mismatch(completed.run, run); !mismatch.empty()) {
            throw refused("the record of a completed run " + mismatch);
          }
        } else if (block == 1) {
          BlockReader in(body, "completion block", path);
          in.Expect("completed");
          completed.repetitions = static_cast<int>(in.Integer());
          in.Expect("exit");
          completed.exit_code = static_cast<int>(in.Integer());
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
