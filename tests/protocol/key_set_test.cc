// A key set's files (dlc/protocol/key_set.h) in the shared record format: the files dlc wrote
// before it are read and written again byte for byte, a damaged line is named, and a folder is
// refused as what it is.
#include "dlc/protocol/key_set.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// What dlc at cb256b0 (before the shared record format) wrote to tests/protocol/data/: axis 1's
// file and the coordinator's (the one with the signing secret) of a two-axis set, of fixed bytes.
KeyFile FormerAxisFile() {
  KeyFile file;
  file.key_set = static_cast<std::int64_t>(0x8123456789abcdefull);  // negative as an int64
  file.num_axes = 2;
  file.role = Role::Axis(1);
  for (int b = 0; b < 32; ++b) {
    file.coordinator_public[b] = static_cast<std::uint8_t>(7 * b + 1);
    file.links[Role::Coordinator()][b] = static_cast<std::uint8_t>(255 - 3 * b);
    file.links[Role::Plant()][b] = static_cast<std::uint8_t>(b * b);
  }
  return file;
}

KeyFile FormerCoordinatorFile() {
  KeyFile file = FormerAxisFile();
  file.role = Role::Coordinator();
  file.links = {{Role::Axis(1), FormerAxisFile().links.at(Role::Coordinator())}};
  file.has_coordinator_secret = true;
  for (int b = 0; b < 64; ++b) file.coordinator_secret[b] = static_cast<std::uint8_t>(5 * b + 3);
  return file;
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void ExpectSameFile(const KeyFile& got, const KeyFile& want) {
  EXPECT_EQ(got.key_set, want.key_set);
  EXPECT_EQ(got.role, want.role);
  EXPECT_EQ(got.num_axes, want.num_axes);
  EXPECT_EQ(got.links, want.links);
  EXPECT_EQ(got.coordinator_public, want.coordinator_public);
  EXPECT_EQ(got.has_coordinator_secret, want.has_coordinator_secret);
  EXPECT_EQ(got.coordinator_secret, want.coordinator_secret);
}

// What ReadKeyFile(path) throws, or "" when it reads.
std::string ReadError(const std::string& path) {
  try {
    ReadKeyFile(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(KeyFileTest, FilesOfTheFormerFormatCodeAreReadAndWrittenAgainByteForByte) {
  const test::FreshDir dir(test::CurrentTestName());
  for (const auto& [name, file] : {std::pair<const char*, KeyFile>{"axis1.key", FormerAxisFile()},
                                   {"coordinator.key", FormerCoordinatorFile()}}) {
    SCOPED_TRACE(name);
    const std::string fixture = std::string(DLC_SOURCE_DIR) + "/tests/protocol/data/" + name;
    const std::string former = (dir / (std::string("former_") + name)).string();
    std::filesystem::copy_file(fixture, former);
    ::chmod(former.c_str(), 0600);  // git keeps no mode 0600
    ExpectSameFile(ReadKeyFile(former), file);
    const std::string written = (dir / name).string();
    WriteKeyFile(written, file);
    EXPECT_EQ(Bytes(written), Bytes(fixture));
    struct stat st {};
    ASSERT_EQ(::stat(written.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u);
  }
}

TEST(KeyFileTest, ADamagedLineIsNamedWithTheFix) {
  const test::FreshDir dir(test::CurrentTestName());
  const std::string path = (dir / "axis1.key").string();
  WriteKeyFile((dir / "good.key").string(), FormerAxisFile());
  std::string text = Bytes((dir / "good.key").string());
  text.erase(text.find("link plant ") + 11, 1);  // line 7: one hex digit too few
  std::ofstream(path) << text;
  ::chmod(path.c_str(), 0600);
  EXPECT_EQ(ReadError(path), "key file " + path +
                                 " line 7: a link key must be 64 hex digits (make a new key set "
                                 "with dlc keys)");
  std::ofstream(path, std::ios::trunc) << "# a note\n\ndlc-keys 2\n";
  EXPECT_THAT(ReadError(path),
              HasSubstr(path + " line 3: unsupported format 'dlc-keys 2' (this build reads "
                               "'dlc-keys 1')"));
  std::ofstream(path, std::ios::trunc) << "dlc-keys 1\nrole axis1 axis2\n";
  EXPECT_THAT(ReadError(path), HasSubstr(path + " line 2: too many fields"));
  std::ofstream(path, std::ios::trunc) << "dlc-keys 1\nrole axis1\n";
  EXPECT_THAT(ReadError(path), HasSubstr(path + " is incomplete"));
}

// The folder check is LoadAuthPolicy's, which knows the role and so the file to give;
// ReadKeyFile refuses a folder as no regular file, not as a secret readable by others.
TEST(KeyFileTest, AFolderIsRefusedAsAFolder) {
  const test::FreshDir dir(test::CurrentTestName());
  EXPECT_THAT(ReadError(dir.string()), HasSubstr(dir.string() + ": not a regular file"));
  EXPECT_THAT(ReadError(dir.string()), Not(HasSubstr("chmod")));
  try {
    LoadAuthPolicy(dir.string(), Role::Axis(1), 2);
    ADD_FAILURE() << "a folder was taken for a key file";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a folder"));
    EXPECT_THAT(e.what(), HasSubstr("--keys " + dir.string() + "/axis1.key"));
  }
}

}  // namespace
}  // namespace dlc
