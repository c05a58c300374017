#include "dlc/learning/axis_memory.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/record_fixtures.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using test::Bits;
using test::FromBits;

void ExpectBitIdentical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    EXPECT_EQ(Bits(a(k)), Bits(b(k))) << "entry " << k << ": " << a(k) << " vs " << b(k);
  }
}

class AxisMemoryTest : public ::testing::Test {
 protected:
  std::vector<std::string> Listing() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
  }
  static void Write(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }

  // Load() must fail with a std::runtime_error naming the path; returns its message.
  static std::string LoadError(const std::string& path) {
    try {
      AxisMemory::Load(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  }

  static AxisMemory Sample() {
    AxisMemory memory;
    memory.axis = 1;
    memory.completed_repetitions = 17;
    memory.input.resize(12);
    memory.input << 0.1, 1.0 / 3.0, -0.0, 0.0, std::numeric_limits<double>::denorm_min(),
        -4.9e-320, std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
        std::numeric_limits<double>::min(), std::nextafter(1.0, 2.0), -2.0 / 7.0, 1e300;
    memory.last_error.resize(12);
    for (int k = 0; k < 12; ++k) memory.last_error(k) = std::sin(1.0 + k) * std::pow(10.0, -k);
    return memory;
  }

  const test::FreshDir dir_{test::CurrentTestName()};
};

TEST_F(AxisMemoryTest, RoundTripIsBitExact) {
  const AxisMemory memory = Sample();
  const std::string path = Path("axis1.mem");
  memory.Save(path);
  const std::optional<AxisMemory> loaded = AxisMemory::Load(path);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->axis, 1);
  EXPECT_EQ(loaded->completed_repetitions, 17);
  ExpectBitIdentical(loaded->input, memory.input);
  ExpectBitIdentical(loaded->last_error, memory.last_error);
  EXPECT_TRUE(*loaded == memory);
  EXPECT_TRUE(std::signbit(loaded->input(2)));  // -0.0 stays negative
}

TEST_F(AxisMemoryTest, NonFiniteValuesRoundTrip) {
  AxisMemory memory;
  memory.input.resize(4);
  memory.input << std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
      FromBits(0xfff0000000000123ull);  // a negative signalling NaN with a payload
  memory.Save(Path("m"));
  const std::optional<AxisMemory> loaded = AxisMemory::Load(Path("m"));
  ASSERT_TRUE(loaded.has_value());
  ExpectBitIdentical(loaded->input, memory.input);
}

TEST_F(AxisMemoryTest, EmptyLastErrorRoundTrips) {
  AxisMemory memory;
  memory.axis = 0;
  memory.input = Eigen::VectorXd::LinSpaced(50, -1.0, 1.0);
  memory.Save(Path("fresh"));
  const std::optional<AxisMemory> loaded = AxisMemory::Load(Path("fresh"));
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->last_error.size(), 0);
  EXPECT_TRUE(*loaded == memory);
}

TEST_F(AxisMemoryTest, EqualityIsBitwise) {
  AxisMemory a = Sample(), b = Sample();
  EXPECT_TRUE(a == b);
  b.input(3) = -0.0;  // == 0.0 numerically, but not the same memory
  EXPECT_FALSE(a == b);
  b = Sample();
  b.completed_repetitions = 18;
  EXPECT_FALSE(a == b);
}

TEST_F(AxisMemoryTest, MissingFileIsNullopt) {
  EXPECT_FALSE(AxisMemory::Load(Path("never_saved")).has_value());
}

TEST_F(AxisMemoryTest, SaveReplacesAndLeavesNoTemporaryFiles) {
  const std::string path = Path("axis0.mem");
  AxisMemory memory = Sample();
  for (int j = 0; j < 5; ++j) {
    memory.completed_repetitions = j;
    memory.input(0) = j * 0.1;
    memory.Save(path);
  }
  EXPECT_EQ(Listing(), std::vector<std::string>{"axis0.mem"});
  const std::optional<AxisMemory> loaded = AxisMemory::Load(path);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_TRUE(*loaded == memory);
  struct stat info;
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
}

TEST_F(AxisMemoryTest, EveryTruncationIsDetected) {
  const std::string path = Path("axis1.mem");
  Sample().Save(path);
  const std::string bytes = Read(path);
  ASSERT_GT(bytes.size(), 100u);
  const std::string cut = Path("cut.mem");
  for (size_t length = 0; length < bytes.size(); ++length) {
    Write(cut, bytes.substr(0, length));
    const std::string message = LoadError(cut);
    ASSERT_THAT(message, HasSubstr(cut)) << "length " << length;
  }
}

TEST_F(AxisMemoryTest, CorruptionIsDetected) {
  const std::string path = Path("axis1.mem");
  Sample().Save(path);
  const std::string bytes = Read(path);
  // Change one bit of the first input value.
  std::string corrupt = bytes;
  const size_t line = corrupt.find("\ninput 12 binary64\n");
  ASSERT_NE(line, std::string::npos);
  corrupt[line + std::strlen("\ninput 12 binary64\n") + 4] ^= 0x10;
  Write(path, corrupt);
  EXPECT_THAT(LoadError(path), HasSubstr(path));
  EXPECT_THAT(LoadError(path), HasSubstr("checksum"));
}

TEST_F(AxisMemoryTest, ForeignFilesAreRejected) {
  const std::string garbage = Path("garbage");
  Write(garbage, std::string("\x7f" "ELF\x02\x01\x01\0\0\0 binary junk\n", 24));
  EXPECT_THAT(LoadError(garbage), HasSubstr(garbage));

  const std::string other = Path("other");
  Write(other, "some-other-format 1\naxis 0\n");
  EXPECT_THAT(LoadError(other), HasSubstr(other));
  EXPECT_THAT(LoadError(other), HasSubstr("not an axis memory file"));

  const std::string future = Path("future");
  Sample().Save(future);
  std::string bytes = Read(future);
  bytes.replace(0, bytes.find('\n'), "dlc-axis-memory 3");
  Write(future, bytes);
  EXPECT_THAT(LoadError(future), HasSubstr("unsupported"));

  const std::string empty = Path("empty");
  Write(empty, "");
  EXPECT_THAT(LoadError(empty), HasSubstr(empty));

  EXPECT_THAT(LoadError(dir_.string()), HasSubstr(dir_.string()));  // a directory is not a memory
}

TEST_F(AxisMemoryTest, SaveFailuresNameThePath) {
  const std::string path = Path("no_such_dir/axis0.mem");
  try {
    Sample().Save(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  AxisMemory inconsistent = Sample();
  inconsistent.last_error.resize(3);
  EXPECT_THROW(inconsistent.Save(Path("bad")), std::runtime_error);
  EXPECT_TRUE(Listing().empty());
}

// A memory file of this format (tests/learning/data/axis1.memory, written from this memory by
// dlc when it began to keep vectors as bytes): read back bit for bit, and written again byte for
// byte. The former format's file (axis1.memory.v1, written from it by dlc at cb256b0, its
// vectors as text) is refused naming its version.
TEST_F(AxisMemoryTest, AFileOfThisFormatIsReadAndWrittenAgainByteForByteAndTheFormerRefused) {
  AxisMemory memory;
  memory.axis = 1;
  memory.completed_repetitions = 3;
  memory.input = test::AwkwardNumbers(8, 1.0);
  memory.last_error = test::AwkwardNumbers(8, 1.0).reverse();
  const std::optional<AxisMemory> loaded =
      AxisMemory::Load(test::FixturePath("learning/data/axis1.memory"));
  ASSERT_TRUE(loaded.has_value());
  EXPECT_TRUE(*loaded == memory);
  memory.Save(Path("axis1.memory"));
  EXPECT_EQ(Read(Path("axis1.memory")), test::FixtureBytes("learning/data/axis1.memory"));
  EXPECT_THAT(LoadError(test::FixturePath("learning/data/axis1.memory.v1")),
              HasSubstr("line 1: unsupported format 'dlc-axis-memory 1' (this build reads "
                        "'dlc-axis-memory 2')"));
}

}  // namespace
}  // namespace dlc
