// The coordinator's journal (dlc/records/run_journal.h): every recorded repetition read back bit
// for bit, a block cut off by a kill dropped, a damaged or foreign journal refused naming the
// file and the fix; and a coordinator resumed from it starting where the first one stopped.
#include "dlc/records/run_journal.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/repetition_coordinator.h"
#include "dlc/storage/durable_file.h"
#include "dlc/storage/record_format.h"
#include "dlc/common/tracking_error.h"
#include "tests/support/record_fixtures.h"
#include "tests/support/standard_number_text.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using test::Bits;
using Repetitions = RunJournal::Repetitions;

constexpr int kSteps = 4;

RunJournal::Run TheRun(int64_t session = 77) {
  RunJournal::Run run;
  run.session = session;
  run.num_axes = 2;
  run.steps = kSteps;
  run.repetitions = 5;
  run.tolerance = 1e-3;
  run.sample_time = 0.1;
  run.mode = ProtocolMode::kRealtime;
  run.limits.max_error = 1e3;
  return run;
}

// A report of numbers that only a lossless format keeps: thirds, a denormal, -0, held flags.
AxisRepetitionReport Report(int rep, int axis, bool held) {
  AxisRepetitionReport r;
  r.rep = rep;
  r.axis = axis;
  r.desired = Eigen::VectorXd::LinSpaced(kSteps + 1, 0.0, 1.0 / 3.0);
  r.output = r.desired * (1.0 - 1.0 / (7.0 * rep + axis + 1));
  r.output(0) = -0.0;
  r.input = Eigen::VectorXd::Constant(kSteps, 1.0 / (rep + axis + 3));
  r.input(1) = std::numeric_limits<double>::denorm_min();
  if (held) r.held = {0, 1, 0, 1};
  const ErrorNorms norms = ErrorNormsOf(TrackingError(r.desired, r.output));
  r.max_abs_error = norms.max_abs;
  r.rms_error = norms.rms;
  return r;
}

std::vector<AxisRepetitionReport> Repetition(int rep) {
  return {Report(rep, 0, rep % 2 == 0), Report(rep, 1, false)};
}

void ExpectSameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index k = 0; k < a.size(); ++k) EXPECT_EQ(Bits(a(k)), Bits(b(k))) << k;
}

void ExpectSameRepetitions(const Repetitions& got, const Repetitions& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t j = 0; j < want.size(); ++j) {
    ASSERT_EQ(got[j].size(), want[j].size());
    for (size_t i = 0; i < want[j].size(); ++i) {
      SCOPED_TRACE("rep " + std::to_string(j + 1) + " axis " + std::to_string(i));
      const AxisRepetitionReport& a = got[j][i];
      const AxisRepetitionReport& b = want[j][i];
      EXPECT_EQ(a.rep, b.rep);
      EXPECT_EQ(a.axis, b.axis);
      EXPECT_EQ(Bits(a.max_abs_error), Bits(b.max_abs_error));
      EXPECT_EQ(Bits(a.rms_error), Bits(b.rms_error));
      ExpectSameBits(a.desired, b.desired);
      ExpectSameBits(a.output, b.output);
      ExpectSameBits(a.input, b.input);
      EXPECT_EQ(a.held, b.held);
    }
  }
}

std::string ReadAll(const std::string& path) { return ReadFileIfExists(path).value(); }

void Overwrite(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// What opening `path` for `run` throws (RunJournalError), or "" when it opens.
std::string Refusal(const std::string& path, const RunJournal::Run& run) {
  try {
    RunJournal journal(path, run);
  } catch (const RunJournalError& e) {
    return e.what();
  }
  return "";
}

class RunJournalTest : public ::testing::Test {
 protected:
  // A journal of the first `n` repetitions.
  void Record(int n) {
    RunJournal journal(path_, TheRun());
    for (int j = 1; j <= n; ++j) journal.Append(Repetition(j));
  }
  Repetitions FirstRepetitions(int n) const {
    Repetitions want;
    for (int j = 1; j <= n; ++j) want.push_back(Repetition(j));
    return want;
  }

  const test::FreshDir dir_{test::CurrentTestName()};
  const std::string path_ = (dir_ / RunJournal::kFileName).string();
};

TEST_F(RunJournalTest, ANewJournalHoldsTheRunAndNothingRecorded) {
  RunJournal journal(path_, TheRun());
  EXPECT_EQ(journal.size(), 0);
  EXPECT_TRUE(journal.recorded().empty());
  EXPECT_TRUE(std::filesystem::exists(path_));
  EXPECT_EQ(journal.run().session, 77);
}

TEST_F(RunJournalTest, EveryRecordedRepetitionComesBackBitForBit) {
  Record(3);
  RunJournal again(path_, TheRun());
  EXPECT_EQ(again.size(), 3);
  ExpectSameRepetitions(again.recorded(), FirstRepetitions(3));
  again.Append(Repetition(4));  // and it goes on from there
  EXPECT_EQ(again.size(), 4);
  ExpectSameRepetitions(RunJournal(path_, TheRun()).recorded(), FirstRepetitions(4));
}

TEST_F(RunJournalTest, WithoutASessionTheJournalsIsAdoptedAndANewJournalDrawsOne) {
  Record(1);
  RunJournal adopted(path_, TheRun(/*session=*/0));
  EXPECT_EQ(adopted.run().session, 77);
  EXPECT_EQ(adopted.size(), 1);
  const std::string fresh = (dir_ / "fresh.journal").string();
  EXPECT_NE(RunJournal(fresh, TheRun(0)).run().session, 0);
}

TEST_F(RunJournalTest, ABlockCutOffByAKillIsDroppedAndTheFileMended) {
  Record(2);
  const std::string whole = ReadAll(path_);
  {
    RunJournal journal(path_, TheRun());
    journal.Append(Repetition(3));
  }
  const std::string with_third = ReadAll(path_);
  // Killed anywhere while the third block was written: every cut gives the first two back.
  for (size_t cut : {whole.size() + 1, (whole.size() + with_third.size()) / 2,
                     with_third.size() - 4, with_third.size() - 1}) {
    SCOPED_TRACE(cut);
    Overwrite(path_, with_third.substr(0, cut));
    RunJournal journal(path_, TheRun());
    EXPECT_EQ(journal.size(), 2);
    ExpectSameRepetitions(journal.recorded(), FirstRepetitions(2));
    EXPECT_EQ(ReadAll(path_), whole) << "the cut-off block is gone from the file";
    journal.Append(Repetition(3));
    EXPECT_EQ(ReadAll(path_), with_third);
  }
}

TEST_F(RunJournalTest, ADamagedJournalIsRefusedNamingTheFileAndTheFix) {
  Record(2);
  const std::string text = ReadAll(path_);
  // One bit changed in a value of repetition 2's block.
  std::string changed = text;
  const size_t at = changed.rfind("\noutput ");
  changed[changed.find('\n', at + 1) + 3] ^= 1;
  Overwrite(path_, changed);
  const std::string refusal = Refusal(path_, TheRun());
  EXPECT_NE(refusal.find(path_), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("damaged coordinator journal"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("repetition 2"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("corrupt"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("delete the file"), std::string::npos) << refusal;
  // Not a journal at all.
  Overwrite(path_, "rep,axis,max_abs_error,rms_error,misses\n");
  EXPECT_NE(Refusal(path_, TheRun()).find("not a coordinator journal"), std::string::npos);
  Overwrite(path_, "");
  EXPECT_NE(Refusal(path_, TheRun()).find("(empty)"), std::string::npos);
  Overwrite(path_, text.substr(0, text.find("checksum")));  // the run block cut off
  EXPECT_NE(Refusal(path_, TheRun()).find("no complete run block"), std::string::npos);
}

TEST_F(RunJournalTest, AJournalOfAnotherSessionOrAnotherRunIsRefused) {
  Record(1);
  const std::string session = Refusal(path_, TheRun(78));
  EXPECT_NE(session.find(path_), std::string::npos) << session;
  EXPECT_NE(session.find("session 77, not of this run's --session 78"), std::string::npos)
      << session;
  RunJournal::Run longer = TheRun();
  longer.steps = kSteps + 1;
  EXPECT_NE(Refusal(path_, longer).find("another run (p 4 there, 5 here)"), std::string::npos);
  RunJournal::Run lockstep = TheRun();
  lockstep.mode = ProtocolMode::kLockstep;
  EXPECT_NE(Refusal(path_, lockstep).find("mode realtime there, lockstep here"),
            std::string::npos);
  RunJournal::Run other_t = TheRun();
  other_t.sample_time = 0.1000000001;
  EXPECT_NE(Refusal(path_, other_t).find("T "), std::string::npos);
  EXPECT_EQ(Refusal(path_, TheRun()), "") << "the run itself still opens it";
}

TEST_F(RunJournalTest, AppendRefusesAReportOutOfTurn) {
  RunJournal journal(path_, TheRun());
  EXPECT_THROW(journal.Append(Repetition(2)), std::invalid_argument);
  EXPECT_THROW(journal.Append({Report(1, 0, false)}), std::invalid_argument);
  EXPECT_EQ(journal.size(), 0);
  EXPECT_EQ(RunJournal(path_, TheRun()).size(), 0) << "nothing was written";
}

TEST_F(RunJournalTest, RemoveDeletesTheFile) {
  RunJournal journal(path_, TheRun());
  journal.Remove();
  EXPECT_FALSE(std::filesystem::exists(path_));
  journal.Remove();  // already gone: fine
}

TEST_F(RunJournalTest, ACompletedRunLeavesARecordThatItsRunFindsAndAnotherIsRefused) {
  EXPECT_FALSE(RunJournal::FindCompleted(path_, TheRun()));
  {
    RunJournal journal(path_, TheRun());
    for (int j = 1; j <= 3; ++j) journal.Append(Repetition(j));
    journal.Complete(1);
  }
  EXPECT_FALSE(std::filesystem::exists(path_)) << "the journal gives way to the record";
  const std::string record = (dir_ / kRunCompletedFileName).string();
  const std::optional<RunJournal::Completed> completed = RunJournal::FindCompleted(path_, TheRun());
  ASSERT_TRUE(completed);
  EXPECT_EQ(completed->repetitions, 3);
  EXPECT_EQ(completed->exit_code, 1);
  EXPECT_EQ(completed->run.session, 77);
  EXPECT_EQ(completed->path, record);
  // Without --session it is still this run's (the record's session); another session or other
  // arguments are refused naming --force.
  EXPECT_EQ(RunJournal::FindCompleted(path_, TheRun(0))->run.session, 77);
  RunJournal::Run other = TheRun();
  other.repetitions = 9;
  try {
    RunJournal::FindCompleted(path_, other);
    ADD_FAILURE() << "another run's record was taken";
  } catch (const RunJournalError& e) {
    EXPECT_NE(std::string(e.what()).find(record + ": the record of a completed run of another run "
                                                  "(repetitions 5 there, 9 here)"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RunJournal::FindCompleted(path_, TheRun(78)), RunJournalError);
  // A damaged record is refused, not taken for "no completed run".
  std::string text = ReadAll(record);
  text[text.size() / 2] ^= 1;
  std::ofstream(record, std::ios::binary | std::ios::trunc) << text;
  EXPECT_THROW(RunJournal::FindCompleted(path_, TheRun()), RunJournalError);
}

TEST_F(RunJournalTest, RecordedRunReadsTheSessionForALauncherThatResumes) {
  Record(2);
  EXPECT_EQ(RunJournal::RecordedRun(path_).session, 77);
  EXPECT_EQ(RunJournal::RecordedRun(path_).repetitions, 5);
  EXPECT_THROW(RunJournal::RecordedRun((dir_ / "none").string()), RunJournalError);
}

// --- files of this format and the former ------------------------------------------------------

// The run and repetitions recorded in tests/records/data/ (coordinator.journal.v1 and
// .completed.v1 by dlc at cb256b0, before the shared record format; coordinator.journal and
// .completed by dlc when it began to keep a repetition's vectors as bytes): a session beyond a
// double's 53 bits, an infinite limit, NaNs with payloads (one as an rms, the reader of the
// oldest code could not read them back), held flags.
RunJournal::Run FormerRun() {
  RunJournal::Run run;
  run.session = 4611686018427387905;  // 2^62 + 1
  run.num_axes = 2;
  run.steps = 8;
  run.sample_time = 0.1;
  run.mode = ProtocolMode::kRealtime;
  run.repetitions = 5;
  run.tolerance = 1e-3;
  run.limits.max_error = 1e3;
  run.limits.max_input = std::numeric_limits<double>::infinity();
  return run;
}

std::vector<AxisRepetitionReport> FormerRepetition(int rep) {
  std::vector<AxisRepetitionReport> reports(2);
  for (int i = 0; i < 2; ++i) {
    AxisRepetitionReport& r = reports[i];
    r.rep = rep;
    r.axis = i;
    r.max_abs_error = 1.0 / (rep + i + 2);
    r.rms_error = i == 1 ? test::FromBits(0x7ff8000000000001ull) : 0.25 / (rep + 1);
    r.desired = test::AwkwardNumbers(9, rep + i);
    r.output = test::AwkwardNumbers(9, rep * 3.0 + i).reverse();
    r.input = test::AwkwardNumbers(8, 1.0 / (rep + i + 1));
    if (i == 0 && rep == 2) r.held = {0, 1, 0, 0, 1, 1, 0, 0};
  }
  return reports;
}

TEST_F(RunJournalTest, AJournalOfThisFormatIsResumedAndWrittenAgainByteForByte) {
  const std::string fixture = test::FixtureBytes("records/data/coordinator.journal");
  Overwrite(path_, fixture);
  {
    RunJournal resumed(path_, FormerRun());
    ExpectSameRepetitions(resumed.recorded(), {FormerRepetition(1), FormerRepetition(2)});
    EXPECT_EQ(resumed.run().session, FormerRun().session);
  }
  EXPECT_EQ(RunJournal::RecordedRun(path_).session, FormerRun().session);
  EXPECT_EQ(Bits(RunJournal::RecordedRun(path_).limits.max_input), Bits(FormerRun().limits.max_input));
  std::filesystem::remove(path_);
  RunJournal journal(path_, FormerRun());
  journal.Append(FormerRepetition(1));
  journal.Append(FormerRepetition(2));
  EXPECT_EQ(ReadAll(path_), fixture);
  journal.Complete(3);
  const std::string record = (dir_ / kRunCompletedFileName).string();
  EXPECT_EQ(ReadAll(record), test::FixtureBytes("records/data/coordinator.completed"));
  const std::optional<RunJournal::Completed> completed =
      RunJournal::FindCompleted(path_, FormerRun());
  ASSERT_TRUE(completed);
  EXPECT_EQ(completed->repetitions, 2);
  EXPECT_EQ(completed->exit_code, 3);
}

// A journal, and a completed record, of the format that kept vectors as text: refused naming its
// version and the ways on, and left as they were.
TEST_F(RunJournalTest, AJournalOfTheFormerFormatIsRefusedNamingItsVersion) {
  const std::string former = test::FixtureBytes("records/data/coordinator.journal.v1");
  Overwrite(path_, former);
  const std::string refusal = Refusal(path_, FormerRun());
  EXPECT_NE(refusal.find(path_ + ": line 1: unsupported format 'dlc-coordinator-journal 1' (this "
                         "build reads 'dlc-coordinator-journal 2')"),
            std::string::npos)
      << refusal;
  EXPECT_NE(refusal.find("delete the file"), std::string::npos) << refusal;
  EXPECT_EQ(ReadAll(path_), former);
  std::filesystem::remove(path_);
  const std::string record = (dir_ / kRunCompletedFileName).string();
  Overwrite(record, test::FixtureBytes("records/data/coordinator.completed.v1"));
  try {
    RunJournal::FindCompleted(path_, FormerRun());
    ADD_FAILURE() << "a completed record of the former format was taken";
  } catch (const RunJournalError& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported format 'dlc-coordinator-journal 1'"),
              std::string::npos)
        << e.what();
  }
}

// A repetition's block as the journal's documentation lays it out, each vector's values as the
// bytes of their bits (test::LittleEndianBytes): the bytes the journal must write.
std::string ExpectedBlock(const std::vector<AxisRepetitionReport>& reports) {
  std::string text = "rep " + std::to_string(reports.front().rep) + "\n";
  const auto vector = [&text](const char* name, const Eigen::VectorXd& values) {
    text += name + (" " + std::to_string(values.size())) + " binary64\n";
    text += test::LittleEndianBytes(values) + "\n";
  };
  for (const AxisRepetitionReport& r : reports) {
    text += "axis " + std::to_string(r.axis) + " " + test::StandardHexFloat(r.max_abs_error) +
            " " + test::StandardHexFloat(r.rms_error) + "\n";
    vector("desired", r.desired);
    vector("output", r.output);
    vector("input", r.input);
    Eigen::VectorXd held(static_cast<Eigen::Index>(r.held.size()));
    for (std::size_t k = 0; k < r.held.size(); ++k) held(static_cast<Eigen::Index>(k)) = r.held[k];
    vector("held", held);
  }
  return WithChecksum(text);
}

// Every block is the bytes its documentation lays out, also when y* changes by a sign (-0.0) or
// an ulp and the held flags come and go.
TEST_F(RunJournalTest, EveryBlockIsLaidOutAsDocumented) {
  RunJournal journal(path_, TheRun());
  const std::string run_block = ReadAll(path_);
  std::string expected = run_block;
  for (int j = 1; j <= 5; ++j) {
    std::vector<AxisRepetitionReport> reports = Repetition(j);  // y* alike, held on and off
    if (j == 4) reports[0].desired(0) = -0.0;
    if (j == 5) reports[1].desired(kSteps) = std::nextafter(reports[1].desired(kSteps), 1.0);
    journal.Append(reports);
    expected += ExpectedBlock(reports);
    ASSERT_EQ(ReadAll(path_), expected) << "after repetition " << j;
  }
}

TEST_F(RunJournalTest, ADamagedItemIsRefusedNamingItsLineInTheFile) {
  Record(2);
  std::string text = ReadAll(path_);
  // The second axis of repetition 2 written as axis 3, its checksum made right again.
  const size_t block = text.rfind("rep 2\n");
  std::string body = text.substr(block, text.rfind("checksum ") - block);
  body.replace(body.find("axis 1 "), 7, "axis 3 ");
  Overwrite(path_, text.substr(0, block) + WithChecksum(body));
  // The line of "axis 3": after the blocks before, "rep 2", and axis 0's line and its four
  // vectors (each its line and its values, one line).
  int line = 1 + 1 + 1 + 2 * 4;
  for (std::size_t at = 0; at < block;) {
    const std::optional<RecordExtent> before = FindRecordEnd(std::string_view(text).substr(at));
    ASSERT_TRUE(before);
    at += before->bytes;
    line += before->lines;
  }
  const std::string refusal = Refusal(path_, TheRun());
  EXPECT_NE(refusal.find("damaged coordinator journal (the block of repetition 2: line " +
                         std::to_string(line) + ": axes out of order)"),
            std::string::npos)
      << refusal;
}

// --- the coordinator resumed from what it recorded ------------------------------------------

struct SentRepetitions : RepetitionCoordinator::Outbox {
  std::vector<repetition_t> sent;
  void SendRepetition(const repetition_t& m) override { sent.push_back(m); }
};

std::unique_ptr<RepetitionCoordinator> Resumed(const RunJournal::Run& run, SentRepetitions& out,
                                               Repetitions recorded) {
  RepetitionCoordinator::Options options;
  options.stop_repeats = 2;
  return std::make_unique<RepetitionCoordinator>(run, out, options, nullptr,
                                                 RepetitionCoordinator::TimePoint{},
                                                 std::move(recorded));
}

TEST(CoordinatorResumeTest, ItStartsTheFirstRepetitionNotRecorded) {
  RunJournal::Run run = TheRun();
  run.tolerance = 0.0;
  SentRepetitions out;
  auto c = Resumed(run, out, {Repetition(1), Repetition(2)});
  EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStarting);
  EXPECT_EQ(c->rep(), 3);
  ASSERT_EQ(out.sent.size(), 1u);
  EXPECT_EQ(out.sent[0].phase, int8_t{repetition_t::START});
  EXPECT_EQ(out.sent[0].rep, 3);
  EXPECT_EQ(out.sent[0].session, run.session);
  ASSERT_EQ(c->repetitions().size(), 2u) << "the recorded ones are part of the run's record";
  EXPECT_EQ(c->repetitions()[1][0].output, Repetition(2)[0].output);
}

TEST(CoordinatorResumeTest, ARunWhoseLastRecordedRepetitionEndedItOnlyStops) {
  RunJournal::Run run = TheRun();
  run.tolerance = 0.0;
  run.repetitions = 2;
  {
    SentRepetitions out;  // all repetitions recorded
    auto c = Resumed(run, out, {Repetition(1), Repetition(2)});
    EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStopping);
    ASSERT_EQ(out.sent.size(), 1u);
    EXPECT_EQ(out.sent[0].phase, int8_t{repetition_t::STOP});
  }
  {
    SentRepetitions out;  // below the tolerance at rep 1
    run.repetitions = 5;
    run.tolerance = 1.0;
    auto c = Resumed(run, out, {Repetition(1)});
    EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStopping);
  }
  {
    SentRepetitions out;  // beyond a limit at rep 1: stopped, then the failure names it
    run.tolerance = 0.0;
    run.limits.max_error = 1e-6;
    auto c = Resumed(run, out, {Repetition(1)});
    EXPECT_EQ(c->phase(), RepetitionCoordinator::Phase::kStopping);
    for (int i = 1; i <= 2; ++i) c->OnTimer(RepetitionCoordinator::TimePoint{} + std::chrono::seconds(i));
    EXPECT_TRUE(c->finished());
    EXPECT_NE(c->failure().find("limits.max_error"), std::string::npos) << c->failure();
  }
}

TEST(CoordinatorResumeTest, RecordedRepetitionsThatAreNotTheRunsAreRefused) {
  const RunJournal::Run run = TheRun();
  SentRepetitions out;
  EXPECT_THROW(Resumed(run, out, {Repetition(2)}), std::invalid_argument);
  EXPECT_THROW(Resumed(run, out, {{Report(1, 1, false), Report(1, 0, false)}}),
               std::invalid_argument);
  Repetitions too_many;
  for (int j = 1; j <= run.repetitions + 1; ++j) too_many.push_back(Repetition(j));
  EXPECT_THROW(Resumed(run, out, too_many), std::invalid_argument);
}

}  // namespace
}  // namespace dlc
