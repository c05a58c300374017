// dlc/storage/durable_file.h and the agent files built on it: lossless numbers, atomic writes, and
// every damaged agent file refused with the file's name and the fix.

#include "dlc/storage/durable_file.h"

#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dlc/learning/agent_store.h"
#include "dlc/storage/slotted_file.h"
#include "tests/support/record_fixtures.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using test::Bits;
using test::FromBits;

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void Write(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::vector<std::string> Listing(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

void ExpectRoundTrip(double value) {
  const std::string text = FormatHexFloat(value);
  const std::optional<double> parsed = ParseHexFloat(text);
  ASSERT_TRUE(parsed.has_value()) << text;
  EXPECT_EQ(Bits(*parsed), Bits(value)) << text;
}

TEST(HexFloatTest, SpecialValuesRoundTripBitForBit) {
  using limits = std::numeric_limits<double>;
  for (const double value :
       {0.0, -0.0, 0.1, 1.0 / 3.0, -2.0 / 7.0, 1e300, -1e-300, limits::max(), limits::lowest(),
        limits::min(), limits::denorm_min(), -limits::denorm_min(), -4.9e-320,
        std::nextafter(limits::min(), 0.0), std::nextafter(1.0, 2.0), limits::infinity(),
        -limits::infinity(), limits::quiet_NaN(), -limits::quiet_NaN(),
        FromBits(0x7ff0000000000001ull),    // signalling NaN, smallest payload
        FromBits(0xfff0000000000123ull),    // negative signalling NaN with a payload
        FromBits(0x7ff8dead0000beefull)}) {  // quiet NaN with a payload
    ExpectRoundTrip(value);
  }
  EXPECT_TRUE(std::signbit(*ParseHexFloat(FormatHexFloat(-0.0))));
}

TEST(HexFloatTest, RandomBitPatternsRoundTrip) {
  std::mt19937_64 random(20240601);
  for (int i = 0; i < 100000; ++i) ExpectRoundTrip(FromBits(random()));
}

TEST(HexFloatTest, RejectsAnythingButOneNumber) {
  for (const std::string text : {"", " 0x1p+0", "0x1p+0 ", "0x1p+0x", "one", "nan 12",
                                 "nan 7ff8000000000000 ", "nan 7ff800000000000g",
                                 "nan 0000000000000001" /* bits of a denormal, not a NaN */}) {
    EXPECT_FALSE(ParseHexFloat(text).has_value()) << "'" << text << "'";
  }
  EXPECT_EQ(*ParseHexFloat("0.25"), 0.25);  // decimal text still reads
}

TEST(ChecksumTest, MatchesFnv1a64) {
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(ChecksumTest, IntactTextGivesItsBody) {
  const std::string body = "some-format 1\nvalue 0x1p-3\n";
  const std::string text = WithChecksum(body);
  EXPECT_EQ(text.substr(0, body.size()), body);
  EXPECT_THAT(text.substr(body.size()), ::testing::MatchesRegex("checksum [0-9a-f]{16}\nend\n"));
  const ChecksumVerdict verdict = VerifyChecksum(text);
  EXPECT_EQ(verdict.problem, "");
  EXPECT_EQ(verdict.body, body);
}

TEST(ChecksumTest, EveryFlippedBitAndEveryTruncationIsDetected) {
  const std::string text = WithChecksum("some-format 1\nrep 3\ny 2\n0x1.8p+0\n-0x0p+0\n");
  for (size_t i = 0; i < text.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string damaged = text;
      damaged[i] = static_cast<char>(damaged[i] ^ (1 << bit));
      EXPECT_NE(VerifyChecksum(damaged).problem, "") << "byte " << i << " bit " << bit;
    }
  }
  for (size_t length = 0; length < text.size(); ++length) {
    EXPECT_NE(VerifyChecksum(text.substr(0, length)).problem, "") << "length " << length;
  }
  EXPECT_THAT(VerifyChecksum(text.substr(0, text.size() - 1)).problem, HasSubstr("truncated"));
  std::string corrupt = text;
  corrupt[text.find("rep 3") + 4] = '4';
  EXPECT_THAT(VerifyChecksum(corrupt).problem, HasSubstr("corrupt: checksum"));
}

class WriteFileAtomicallyTest : public ::testing::Test {
 protected:
  const test::FreshDir dir_{test::CurrentTestName()};
};

TEST_F(WriteFileAtomicallyTest, WritesReplacesAndLeavesNoTemporary) {
  const std::string path = (dir_ / "file").string();
  WriteFileAtomically(path, "first\n");
  EXPECT_EQ(Read(path), "first\n");
  WriteFileAtomically(path, std::string(100000, 'x'));
  EXPECT_EQ(Read(path), std::string(100000, 'x'));
  EXPECT_EQ(Listing(dir_), std::vector<std::string>{"file"});
  struct stat info;
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
  EXPECT_EQ(ReadFileIfExists(path), std::string(100000, 'x'));
}

// A write that fails half way (the file size limit, which binds root as well) must leave the
// old file as it was and no temporary behind, and say which file it was.
TEST_F(WriteFileAtomicallyTest, FailedWriteLeavesTheOldFileIntact) {
  const std::string path = (dir_ / "file").string();
  WriteFileAtomically(path, "old contents\n");

  rlimit saved;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto saved_handler = std::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message = "(no error)";
  try {
    WriteFileAtomically(path, std::string(10000, 'n'));
  } catch (const DurableFileError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, saved_handler);

  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("cannot write"));
  EXPECT_EQ(Read(path), "old contents\n");
  EXPECT_EQ(Listing(dir_), std::vector<std::string>{"file"});
}

TEST_F(WriteFileAtomicallyTest, MissingFolderIsNamed) {
  const std::string path = (dir_ / "no_such_dir" / "file").string();
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "expected DurableFileError";
  } catch (const DurableFileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}

TEST_F(WriteFileAtomicallyTest, ReadFileIfExists) {
  EXPECT_FALSE(ReadFileIfExists((dir_ / "absent").string()).has_value());
  EXPECT_THROW(ReadFileIfExists(dir_.string()), DurableFileError);  // a folder is not a file
}

// Each of an agent's two records, saved once by AgentStore (so in its slot .a alone), then
// damaged on disk.
class AgentFilesTest : public ::testing::Test {
 protected:
  struct AgentFile {
    std::string suffix;
    std::function<void()> load;
  };

  void SaveAll() {
    AxisMemory memory;
    memory.axis = kAxis;
    memory.completed_repetitions = 4;
    memory.input = Eigen::VectorXd::LinSpaced(6, -1.0, 1.0);
    memory.last_error = Eigen::VectorXd::Constant(6, 1.0 / 3.0);
    store_.SaveOutputs({4, Eigen::VectorXd::LinSpaced(7, 0.125, 7.0 / 9.0)});
    AxisRepetitionReport report;
    report.rep = 4;
    report.axis = kAxis;
    report.max_abs_error = 0.1 + 0.2;
    report.rms_error = 1.0 / 7.0;
    report.desired = Eigen::VectorXd::LinSpaced(7, 0.0, 1.0);
    report.output = Eigen::VectorXd::LinSpaced(7, 0.1, 0.9);
    report.input = Eigen::VectorXd::LinSpaced(6, 3.0, 4.0);
    store_.SaveLearned({memory, report});
  }

  std::vector<AgentFile> Files() const {
    return {{".learned.a", [this] { store_.LoadLearned(); }},
            {".outputs.a", [this] { store_.LoadOutputs(); }}};
  }

  std::string Path(const std::string& suffix) const {
    return (dir_ / ("axis" + std::to_string(kAxis) + suffix)).string();
  }

  // Loading must fail naming the file and the fix; returns the message.
  static std::string LoadError(const AgentFile& file) {
    try {
      file.load();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  }

  static constexpr int kAxis = 1;
  const test::FreshDir dir_{test::CurrentTestName()};
  const AgentStore store_{dir_.string(), kAxis};
};

TEST_F(AgentFilesTest, OutputsRoundTripBitForBit) {
  const Eigen::VectorXd y = (Eigen::VectorXd(6) << -0.0, std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::infinity(),
                             FromBits(0xfff0000000000123ull), 0.1, -1e300)
                                .finished();
  store_.SaveOutputs({9, y});
  const std::optional<AgentStore::Outputs> loaded = store_.LoadOutputs();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->rep, 9);
  ASSERT_EQ(loaded->y.size(), y.size());
  for (Eigen::Index k = 0; k < y.size(); ++k) EXPECT_EQ(Bits(loaded->y(k)), Bits(y(k))) << k;
}

TEST_F(AgentFilesTest, AReportsHeldInputsRoundTrip) {
  AxisRepetitionReport report;
  report.rep = 2;
  report.desired = Eigen::VectorXd::LinSpaced(4, 0.1, 0.7);
  report.output = report.desired / 3.0;
  report.input = (Eigen::VectorXd(3) << 1.0 / 3.0, 1.0 / 3.0, -2e-310).finished();
  report.held = {0, 1, 0};
  AxisMemory memory;
  memory.completed_repetitions = 2;
  memory.input = Eigen::VectorXd::Zero(3);
  store_.SaveLearned({memory, report});
  const std::optional<AgentStore::Learned> loaded = store_.LoadLearned();
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->report.held, report.held);
  for (Eigen::Index k = 0; k < 3; ++k) {
    EXPECT_EQ(Bits(loaded->report.input(k)), Bits(report.input(k)));
  }
  report.held.clear();  // none held: none come back
  store_.SaveLearned({memory, report});
  EXPECT_TRUE(store_.LoadLearned()->report.held.empty());
}

TEST_F(AgentFilesTest, EveryFileIsChecksummed) {
  SaveAll();
  for (const AgentFile& file : Files()) {
    const std::string text = Read(Path(file.suffix));
    // The tail only: a regex stops at the first NUL byte of a vector's values.
    const std::size_t checksum = text.rfind("\nchecksum ");
    ASSERT_NE(checksum, std::string::npos) << file.suffix;
    EXPECT_THAT(text.substr(checksum), ::testing::MatchesRegex("\nchecksum [0-9a-f]{16}\nend\n"))
        << file.suffix;
  }
}

TEST_F(AgentFilesTest, AChangedValueIsDetected) {
  SaveAll();
  for (const AgentFile& file : Files()) {
    const std::string path = Path(file.suffix);
    const std::string text = Read(path);
    // The lowest bit of the first vector's first value (its first byte after the line).
    const size_t line = text.find(" binary64\n");
    ASSERT_NE(line, std::string::npos) << file.suffix;
    std::string corrupt = text;
    corrupt[line + std::strlen(" binary64\n")] ^= 0x01;
    Write(path, corrupt);
    const std::string message = LoadError(file);
    EXPECT_THAT(message, HasSubstr(path)) << file.suffix;
    EXPECT_THAT(message, HasSubstr("checksum")) << file.suffix;
    EXPECT_THAT(message, HasSubstr("delete the --memory folder")) << file.suffix;
  }
}

TEST_F(AgentFilesTest, EveryFlippedByteIsDetected) {
  SaveAll();
  for (const AgentFile& file : Files()) {
    const std::string path = Path(file.suffix);
    const std::string text = Read(path);
    for (size_t i = 0; i < text.size(); ++i) {
      std::string damaged = text;
      damaged[i] = static_cast<char>(damaged[i] ^ 0x01);
      Write(path, damaged);
      const std::string message = LoadError(file);
      ASSERT_THAT(message, HasSubstr(path)) << file.suffix << " byte " << i;
      ASSERT_THAT(message, HasSubstr("delete the --memory folder")) << file.suffix << " byte " << i;
    }
  }
}

TEST_F(AgentFilesTest, EveryTruncationIsDetected) {
  SaveAll();
  for (const AgentFile& file : Files()) {
    const std::string path = Path(file.suffix);
    const std::string text = Read(path);
    for (size_t length = 0; length < text.size(); ++length) {
      Write(path, text.substr(0, length));
      const std::string message = LoadError(file);
      ASSERT_THAT(message, HasSubstr(path)) << file.suffix << " length " << length;
      ASSERT_THAT(message, HasSubstr("delete the --memory folder"))
          << file.suffix << " length " << length;
    }
  }
}

TEST_F(AgentFilesTest, AnOlderFormatIsRefused) {
  Write(Path(".outputs.a"),
        WithChecksum("dlc-slot 1\nsequence 1\ndlc-axis-outputs 1\nrep 1\ny 1\n0x1p+0\n"));
  const std::string message = LoadError(Files()[1]);
  EXPECT_THAT(message, HasSubstr(Path(".outputs.a")));
  EXPECT_THAT(message, HasSubstr("written by an older dlc ('dlc-axis-outputs 1'"));
  EXPECT_THAT(message, HasSubstr("delete the --memory folder"));
}

// The dlc before slots wrote each record whole, atomically: refused, not taken for a fresh
// folder (and not migrated: a run is not resumed across dlc versions).
TEST_F(AgentFilesTest, RecordsWrittenWholeByTheDlcBeforeSlotsAreRefused) {
  for (const char* suffix : {".learned", ".outputs"}) {
    const test::FreshDir dir(std::string("older_") + (suffix + 1));
    const AgentStore store(dir.string(), kAxis);
    const std::string path = (dir / ("axis1" + std::string(suffix))).string();
    Write(path, WithChecksum(std::string("dlc-axis-") + (suffix + 1) + " 1\n"));
    std::string message;
    try {
      if (std::string(suffix) == ".learned") {
        store.LoadLearned();
      } else {
        store.LoadOutputs();
      }
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    EXPECT_THAT(message, HasSubstr(path + ": written by an older dlc")) << suffix;
    EXPECT_THAT(message, HasSubstr(path + ".a")) << suffix;  // what this one keeps
    EXPECT_THAT(message, HasSubstr("delete the --memory folder")) << suffix;
  }
}

// A crash while the agent wrote what it learned from repetition 5: it resumes from 4, whose
// END the coordinator repeats (repetition 5 was never acknowledged).
TEST_F(AgentFilesTest, ATornNewestRecordResumesFromTheOneBefore) {
  SaveAll();  // repetition 4: slot .a
  AgentStore::Learned five = *store_.LoadLearned();
  five.memory.completed_repetitions = 5;
  five.report.rep = 5;
  five.memory.input *= 2.0;
  store_.SaveLearned(five);  // slot .b
  EXPECT_EQ(store_.LoadLearned()->memory, five.memory);
  const std::string text = Read(Path(".learned.b"));
  Write(Path(".learned.b"), text.substr(0, text.size() - 10));
  const std::optional<AgentStore::Learned> resumed =
      AgentStore(dir_.string(), kAxis).LoadLearned();
  ASSERT_TRUE(resumed.has_value());
  EXPECT_EQ(resumed->memory.completed_repetitions, 4);
  EXPECT_EQ(resumed->report.rep, 4);
  EXPECT_EQ(resumed->memory.input, Eigen::VectorXd::LinSpaced(6, -1.0, 1.0));
}

// What a lock-step repetition costs once the slots exist: outputs and learned state, one
// fdatasync each, nothing else synced.
TEST_F(AgentFilesTest, ALockStepRepetitionSyncsTwiceOnceTheSlotsExist) {
  int file = 0, data = 0, folder = 0;
  const SyncCalls& system = SystemSyncCalls();
  const SyncCalls counting{[&](int fd) { ++file; return system.file(fd); },
                           [&](int fd) { ++data; return system.data(fd); },
                           [&](int fd) { ++folder; return system.folder(fd); }};
  const test::FreshDir dir("counted_store");
  const AgentStore store(dir.string(), kAxis, counting);
  AgentStore::Learned learned;
  learned.memory.input = Eigen::VectorXd::Zero(3);
  for (int rep = 1; rep <= 6; ++rep) {
    const int before = file + data + folder, data_before = data;
    store.SaveOutputs({rep, Eigen::VectorXd::Constant(4, rep)});
    learned.memory.completed_repetitions = rep;
    learned.report.rep = rep;
    store.SaveLearned(learned);
    if (rep <= 2) {
      EXPECT_EQ(file + data + folder - before, 4) << rep;  // two slots created
    } else {
      EXPECT_EQ(data - data_before, 2) << rep;
      EXPECT_EQ(file + data + folder - before, 2) << rep;
    }
  }
  EXPECT_EQ(store.LoadOutputs()->rep, 6);
  EXPECT_EQ(store.LoadLearned()->report.rep, 6);
}

TEST_F(AgentFilesTest, MissingFilesAreNothingToResume) {
  EXPECT_FALSE(store_.LoadLearned().has_value());
  EXPECT_FALSE(store_.LoadOutputs().has_value());
}

TEST_F(AgentFilesTest, AFolderOfAnOlderDlcIsRefusedNotTakenForAFreshOne) {
  AxisMemory memory;
  memory.axis = kAxis;
  memory.completed_repetitions = 7;
  memory.input = Eigen::VectorXd::Zero(3);
  memory.Save(Path(".memory"));  // what dlc wrote before the .learned file
  const std::string message = LoadError(Files()[0]);
  EXPECT_THAT(message, HasSubstr(Path(".memory")));
  EXPECT_THAT(message, HasSubstr("older dlc"));
  EXPECT_THAT(message, HasSubstr("delete the --memory folder"));
}

// An agent's two records of this format (tests/learning/data/axis1.learned.a and .outputs.a,
// written from these values by dlc when it began to keep vectors as bytes): read back bit for
// bit, and written again byte for byte. The formats before (from the same values) are refused
// by RecordsOfAnOlderFormatAreRefusedNamingWhatTheyLack below.
TEST_F(AgentFilesTest, RecordsOfThisFormatAreReadAndWrittenAgainByteForByte) {
  constexpr std::int64_t kLargestSession = std::numeric_limits<std::int64_t>::max();
  AgentStore::Learned learned;
  learned.session = kLargestSession;
  learned.memory.axis = 1;
  learned.memory.completed_repetitions = 3;
  learned.memory.input = test::AwkwardNumbers(8, 1.0);
  learned.memory.last_error = test::AwkwardNumbers(8, 1.0).reverse();
  AxisRepetitionReport& report = learned.report;
  report.rep = 3;
  report.axis = 1;
  report.max_abs_error = 0.1 + 0.2;
  report.rms_error = FromBits(0x7ff8000000000001ull);
  report.desired = test::AwkwardNumbers(9, 2.0);
  report.output = test::AwkwardNumbers(9, 3.0).reverse();
  report.input = test::AwkwardNumbers(8, 5.0);
  report.held = {0, 1, 0, 0, 1, 1, 0, 0};
  const AgentStore::Outputs outputs{3, test::AwkwardNumbers(9, 7.0), kLargestSession};

  const test::FreshDir fixtures("fixture_records");
  for (const char* slot : {"axis1.learned.a", "axis1.outputs.a"}) {
    std::filesystem::copy_file(test::FixturePath(std::string("learning/data/") + slot),
                               fixtures / slot);
  }
  const AgentStore reader(fixtures.string(), 1);
  const std::optional<AgentStore::Learned> read = reader.LoadLearned();
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->session, kLargestSession);
  EXPECT_EQ(read->memory, learned.memory);
  EXPECT_EQ(read->report.rep, report.rep);
  EXPECT_EQ(read->report.axis, report.axis);
  EXPECT_EQ(Bits(read->report.max_abs_error), Bits(report.max_abs_error));
  EXPECT_EQ(Bits(read->report.rms_error), Bits(report.rms_error));
  EXPECT_TRUE(BitIdentical(read->report.desired, report.desired));
  EXPECT_TRUE(BitIdentical(read->report.output, report.output));
  EXPECT_TRUE(BitIdentical(read->report.input, report.input));
  EXPECT_EQ(read->report.held, report.held);
  const std::optional<AgentStore::Outputs> read_outputs = reader.LoadOutputs();
  ASSERT_TRUE(read_outputs.has_value());
  EXPECT_EQ(read_outputs->rep, 3);
  EXPECT_EQ(read_outputs->session, kLargestSession);
  EXPECT_TRUE(BitIdentical(read_outputs->y, outputs.y));

  store_.SaveLearned(learned);
  store_.SaveOutputs(outputs);
  EXPECT_EQ(Read(Path(".learned.a")), test::FixtureBytes("learning/data/axis1.learned.a"));
  EXPECT_EQ(Read(Path(".outputs.a")), test::FixtureBytes("learning/data/axis1.outputs.a"));
}

// The records of the dlc before the session was kept (axis1.learned.v1.a and .outputs.v2.a,
// written from the values above by dlc at cb256b0) and of the dlc that kept vectors as text
// (axis1.learned.v2.a and .outputs.v3.a, those given the session by hand: the header's version
// one more, the line "session 9223372036854775807" after it, the slot's checksum computed
// again): refused naming what they lack and the fix, not taken for this run's memory nor called
// corrupt.
TEST_F(AgentFilesTest, RecordsOfAnOlderFormatAreRefusedNamingWhatTheyLack) {
  const std::string without_session =
      "without the session it was written in, by which this dlc tells another run's memory "
      "from this run's";
  const std::string as_text = "its vectors as text, which this dlc keeps as bytes";
  const struct {
    const char* slot;
    const char* header;
    const std::string& lacks;
  } older[] = {{"axis1.learned.v1.a", "dlc-axis-learned 1", without_session},
               {"axis1.outputs.v2.a", "dlc-axis-outputs 2", without_session},
               {"axis1.learned.v2.a", "dlc-axis-learned 2", as_text},
               {"axis1.outputs.v3.a", "dlc-axis-outputs 3", as_text}};
  for (const auto& [slot, header, lacks] : older) {
    const std::string name(slot);
    const std::string record = name.substr(0, name.find(".v"));  // axis1.learned, axis1.outputs
    const test::FreshDir dir("older_" + name.substr(6, name.find(".a") - 6));
    const std::string path = (dir / (record + ".a")).string();
    std::filesystem::copy_file(test::FixturePath("learning/data/" + name), path);
    const std::string bytes = Read(path);
    const AgentStore store(dir.string(), 1);
    std::string message;
    try {
      if (record == "axis1.learned") {
        store.LoadLearned();
      } else {
        store.LoadOutputs();
      }
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    EXPECT_EQ(message, path + ": written by an older dlc ('" + header + "', " + lacks +
                           "); delete the --memory folder to start afresh")
        << slot;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    EXPECT_EQ(Read(path), bytes) << "the refused file is left as it was";
  }
}

}  // namespace
}  // namespace dlc
