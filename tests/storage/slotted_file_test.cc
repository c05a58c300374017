// dlc/storage/slotted_file.h: a record in two slots written in turn; a crash mid-write (a torn, cut
// off or stale slot, simulated on disk) gives the record before; one fdatasync a write once both
// slots exist (counted through the SyncCalls seam, which every sync of a write goes through).

#include "dlc/storage/slotted_file.h"

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dlc/storage/durable_file.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// What a slot holding record `body` as sequence `sequence` must contain, byte for byte.
std::string SlotText(int sequence, const std::string& body) {
  return WithChecksum("dlc-slot 1\nsequence " + std::to_string(sequence) + "\n" + body);
}

std::string Body(int n) {
  return "record " + std::to_string(n) + "\nvalue 0x1p-" + std::to_string(n) + "\n";
}

// Every sync a write asks for, by kind.
struct SyncCount {
  int file = 0;
  int data = 0;
  int folder = 0;
  int total() const { return file + data + folder; }
};

SyncCalls Counting(SyncCount& count) {
  const SyncCalls& system = SystemSyncCalls();
  return {[&count, &system](int fd) { ++count.file; return system.file(fd); },
          [&count, &system](int fd) { ++count.data; return system.data(fd); },
          [&count, &system](int fd) { ++count.folder; return system.folder(fd); }};
}

class SlottedFileTest : public ::testing::Test {
 protected:
  std::string path() const { return (dir_ / "record").string(); }
  std::string a() const { return path() + ".a"; }
  std::string b() const { return path() + ".b"; }

  // What a reader that has seen nothing before (a restarted process) loads.
  std::optional<SlottedFile::Record> LoadAfresh() const { return SlottedFile(path()).Load(); }

  std::string LoadError() const {
    try {
      LoadAfresh();
    } catch (const DurableFileError& e) {
      return e.what();
    }
    return "(no error)";
  }

  const test::FreshDir dir_{test::CurrentTestName()};
};

TEST_F(SlottedFileTest, NothingWrittenIsNothingToLoad) {
  EXPECT_FALSE(LoadAfresh().has_value());
  EXPECT_FALSE(std::filesystem::exists(a()));
  EXPECT_FALSE(std::filesystem::exists(b()));
}

TEST_F(SlottedFileTest, RoundTripsTheNewestRecord) {
  SlottedFile file(path());
  for (int n = 1; n <= 3; ++n) {
    file.Write(Body(n));
    const std::optional<SlottedFile::Record> loaded = LoadAfresh();
    ASSERT_TRUE(loaded.has_value());
    EXPECT_EQ(loaded->body, Body(n));
    EXPECT_EQ(loaded->sequence, static_cast<std::uint64_t>(n));
    EXPECT_EQ(file.Load()->body, Body(n));  // the writer reads the same
  }
  file.Write("");  // an empty record is a record
  EXPECT_EQ(LoadAfresh()->body, "");
}

TEST_F(SlottedFileTest, WritesAlternateAndLeaveTheRecordBefore) {
  SlottedFile file(path());
  for (int n = 1; n <= 6; ++n) {
    file.Write(Body(n));
    const std::string& written = n % 2 == 1 ? a() : b();
    const std::string& other = n % 2 == 1 ? b() : a();
    EXPECT_EQ(Read(written), SlotText(n, Body(n))) << n;
    if (n > 1) {
      EXPECT_EQ(Read(other), SlotText(n - 1, Body(n - 1))) << n;
    }
    EXPECT_EQ(LoadAfresh()->path, written);
  }
  // A writer that starts on existing slots (a restarted process) goes on in turn too.
  SlottedFile restarted(path());
  restarted.Write(Body(7));
  EXPECT_EQ(Read(a()), SlotText(7, Body(7)));
  EXPECT_EQ(Read(b()), SlotText(6, Body(6)));
}

// A crash while record 3 was written into slot a: a holds part of it, b holds record 2.
TEST_F(SlottedFileTest, ATornNewestSlotGivesTheRecordBefore) {
  SlottedFile file(path());
  file.Write(Body(1) + std::string(200, '#') + "\n");  // slot a, longer than record 3
  file.Write(Body(2));                                 // slot b
  const std::string old_a = Read(a());
  const std::string new_a = SlotText(3, Body(3));
  std::vector<std::pair<std::string, std::string>> torn;
  for (size_t length = 0; length < new_a.size(); ++length) {
    torn.push_back({"cut at " + std::to_string(length), new_a.substr(0, length)});
    // Written up to `length` over the old record, which still shows behind it.
    torn.push_back({"over the old record up to " + std::to_string(length),
                    new_a.substr(0, length) + old_a.substr(length)});
  }
  // Everything written but not yet truncated to its length: the old record's tail stays.
  torn.push_back({"stale tail", new_a + old_a.substr(new_a.size())});
  std::string flipped = new_a;
  flipped[new_a.find("record 3") + 7] = '4';
  torn.push_back({"changed digit", flipped});
  for (const auto& [what, text] : torn) {
    Write(a(), text);
    const std::optional<SlottedFile::Record> loaded = LoadAfresh();
    ASSERT_TRUE(loaded.has_value()) << what;
    EXPECT_EQ(loaded->body, Body(2)) << what;
    EXPECT_EQ(loaded->sequence, 2u) << what;
    // A damaged slot is named, for the caller to say it resumed from the other record; one
    // still intact (cut before the new record's first differing byte) is not damaged.
    const bool intact = VerifyChecksum(text).problem.empty();
    EXPECT_EQ(loaded->passed_over, intact ? "" : a()) << what;
    EXPECT_EQ(loaded->passed_over_problem.empty(), intact) << what;
  }
  // The next write goes over the torn slot, never over b (the only complete record).
  SlottedFile restarted(path());
  ASSERT_EQ(restarted.Load()->body, Body(2));
  restarted.Write(Body(3));
  EXPECT_EQ(Read(a()), new_a);
  EXPECT_EQ(Read(b()), SlotText(2, Body(2)));
}

TEST_F(SlottedFileTest, ADamagedOlderSlotIsPassedOver) {
  SlottedFile file(path());
  file.Write(Body(1));
  file.Write(Body(2));
  EXPECT_EQ(LoadAfresh()->passed_over, "") << "both slots intact: nothing passed over";
  Write(a(), "garbage\n");
  EXPECT_EQ(LoadAfresh()->body, Body(2));
  EXPECT_EQ(LoadAfresh()->passed_over, a());
  EXPECT_THAT(LoadAfresh()->passed_over_problem, HasSubstr("truncated"));
  Write(a(), WithChecksum("dlc-axis-learned 1\n"));  // complete, but not a slot
  EXPECT_EQ(LoadAfresh()->body, Body(2));
  EXPECT_EQ(LoadAfresh()->passed_over_problem, "not a slot file (first line is not 'dlc-slot 1')");
  std::filesystem::remove(a());
  EXPECT_EQ(LoadAfresh()->passed_over, "") << "an absent slot is not a damaged one";
}

TEST_F(SlottedFileTest, NoCompleteSlotIsAnErrorNamingEachSlot) {
  SlottedFile file(path());
  file.Write(Body(1));
  const std::string text = Read(a());
  Write(a(), text.substr(0, text.size() / 2));
  std::string message = LoadError();  // only slot a exists: created whole, so this is damage
  EXPECT_THAT(message, HasSubstr(a() + ": truncated"));
  EXPECT_THAT(message, HasSubstr(b() + ": absent"));
  EXPECT_THAT(message, HasSubstr("neither slot holds a complete record"));

  EXPECT_THROW(file.Load(), DurableFileError);  // the writer learns of the damage
  file.Write(Body(2));  // over the damaged slot a (no complete record to keep)
  EXPECT_EQ(Read(a()), SlotText(1, Body(2)));
  file.Write(Body(3));  // slot b
  EXPECT_EQ(LoadAfresh()->body, Body(3));
  std::string corrupt = Read(b());
  corrupt[corrupt.find("record 3") + 7] = '9';
  Write(b(), corrupt);
  Write(a(), "dlc-slot 2\n");
  message = LoadError();
  EXPECT_THAT(message, HasSubstr(a() + ": truncated"));
  EXPECT_THAT(message, HasSubstr(b() + ": corrupt: checksum"));
}

TEST_F(SlottedFileTest, SlotsOfAnotherFormatAreNamed) {
  Write(a(), WithChecksum("dlc-slot 2\nsequence 1\n"));
  EXPECT_THAT(LoadError(), HasSubstr("unsupported slot format 'dlc-slot 2'"));
  Write(a(), WithChecksum("dlc-slot 1\nsequence one\n"));
  EXPECT_THAT(LoadError(), HasSubstr("expected 'sequence <n>'"));
  Write(a(), WithChecksum("dlc-axis-learned 1\n"));
  EXPECT_THAT(LoadError(), HasSubstr("not a slot file"));
}

TEST_F(SlottedFileTest, TwoCompleteSlotsOfOneSequenceHaveNoNewest) {
  Write(a(), SlotText(4, Body(1)));
  Write(b(), SlotText(4, Body(2)));
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr("both slots"));
  EXPECT_THAT(message, HasSubstr("sequence 4"));
  // The newest of two is the one of the higher sequence, whichever slot it is in.
  Write(a(), SlotText(5, Body(1)));
  EXPECT_EQ(LoadAfresh()->body, Body(1));
}

TEST_F(SlottedFileTest, AShorterRecordOverALongerOneReadsBackExactly) {
  SlottedFile file(path());
  const std::string longer = Body(1) + std::string(10000, 'x') + "\n";
  file.Write(longer);      // a
  file.Write(longer);      // b
  file.Write(Body(3));     // a, in place
  EXPECT_EQ(Read(a()), SlotText(3, Body(3)));
  EXPECT_EQ(std::filesystem::file_size(a()), SlotText(3, Body(3)).size());
  EXPECT_EQ(LoadAfresh()->body, Body(3));
}

TEST_F(SlottedFileTest, OneDataSyncAWriteOnceBothSlotsExist) {
  SyncCount count;
  SlottedFile file(path(), Counting(count));
  // Creating a slot: a temporary file (fsync), renamed into place (folder fsync).
  for (int n = 1; n <= 2; ++n) {
    const SyncCount before = count;
    file.Write(Body(n));
    EXPECT_EQ(count.file - before.file, 1) << n;
    EXPECT_EQ(count.folder - before.folder, 1) << n;
    EXPECT_EQ(count.data - before.data, 0) << n;
  }
  for (int n = 3; n <= 10; ++n) {
    const SyncCount before = count;
    file.Write(Body(n) + std::string(static_cast<size_t>(n) * 100, 'y') + "\n");  // size changes
    EXPECT_EQ(count.data - before.data, 1) << n;
    EXPECT_EQ(count.total() - before.total(), 1) << n;
  }
  // A restarted writer pays the same: its slots exist.
  SyncCount restarted_count;
  SlottedFile restarted(path(), Counting(restarted_count));
  restarted.Write(Body(11));
  EXPECT_EQ(restarted_count.total(), 1);
  EXPECT_EQ(restarted_count.data, 1);
}

TEST_F(SlottedFileTest, AFailedSyncKeepsTheNewestSlotOutOfReach) {
  bool fail = false;
  const SyncCalls& system = SystemSyncCalls();
  SyncCalls failing = system;
  failing.data = [&fail, &system](int fd) {
    if (!fail) return system.data(fd);
    errno = EIO;
    return -1;
  };
  SlottedFile file(path(), failing);
  file.Write(Body(1));  // a
  file.Write(Body(2));  // b
  fail = true;
  try {
    file.Write(Body(3));  // into a: its sync fails
    FAIL() << "no error";
  } catch (const DurableFileError& e) {
    EXPECT_EQ(e.path(), a());
    EXPECT_THAT(e.problem(), HasSubstr("fdatasync"));
  }
  fail = false;
  file.Write(Body(4));  // a again: b is still the newest record known durable
  EXPECT_EQ(Read(b()), SlotText(2, Body(2)));
  EXPECT_EQ(Read(a()), SlotText(3, Body(4)));
  EXPECT_EQ(LoadAfresh()->body, Body(4));
}

TEST_F(SlottedFileTest, ARecordEndsWithANewline) {
  SlottedFile file(path());
  EXPECT_THROW(file.Write("no newline"), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(a()));
}

}  // namespace
}  // namespace dlc
