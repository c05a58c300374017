#pragma once

// Helpers the tests share: a scratch folder per test and reading back the text files the code
// under test writes. Header-only, so that every tests/*_test.cc program can include it as is.

#include <cstdint>
#include <cstring>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

namespace dlc {
namespace test {

/// An empty folder of its own under the system's temp directory, removed with everything in it
/// when this object goes. The folder's name holds `name` and the process id, so tests running
/// at the same time (ctest -j runs each test in its own process) never share one.
/// The bits of a double, and back: for bit-for-bit comparisons (-0.0, NaN payloads).
inline uint64_t Bits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

inline double FromBits(uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

class FreshDir {
 public:
  /// An empty folder `name` (made unique to this process) in `parent`, removed at the end.
  explicit FreshDir(const std::string& name,
                    const std::filesystem::path& parent = std::filesystem::temp_directory_path())
      : path_(parent / ("dlc_test_" + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~FreshDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  FreshDir(const FreshDir&) = delete;
  FreshDir& operator=(const FreshDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  std::string string() const { return path_.string(); }
  const char* c_str() const { return path_.c_str(); }

 private:
  std::filesystem::path path_;
};

/// The name of the running gtest test, e.g. to name its FreshDir.
/// Precondition: called while a test runs (in a fixture's constructor, SetUp or body).
inline std::string CurrentTestName() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

/// The lines of a text file, without their '\n'; none when it cannot be read.
inline std::vector<std::string> Lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The whole text of a file, byte for byte; empty when it cannot be read.
inline std::string Text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every file directly in `folder`, by name, with its bytes (Text()): compared before and after,
/// it shows that nothing in the folder was lost, added or overwritten.
inline std::map<std::string, std::string> FolderBytes(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  for (const std::filesystem::directory_entry& entry :
       std::filesystem::directory_iterator(folder)) {
    files[entry.path().filename().string()] = Text(entry.path());
  }
  return files;
}

/// How often `needle` occurs in `text` (overlapping occurrences too).
inline size_t Count(const std::string& text, const std::string& needle) {
  size_t count = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

/// The comma-separated fields of one CSV line; a trailing comma gives a last, empty field.
inline std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

/// True when the file starts with the 8-byte PNG signature.
inline bool IsPng(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char signature[8] = {};
  in.read(signature, sizeof(signature));
  return in && std::string(signature, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

/// True when the file looks like a whole SVG document: the XML declaration, an <svg> root, and
/// its end (a truncated file fails).
inline bool IsSvg(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string end = "</svg>\n";
  return text.rfind("<?xml ", 0) == 0 && text.find("<svg xmlns=\"http://www.w3.org/2000/svg\"") !=
         std::string::npos && text.size() > end.size() &&
         text.compare(text.size() - end.size(), end.size(), end) == 0;
}

}  // namespace test
}  // namespace dlc
