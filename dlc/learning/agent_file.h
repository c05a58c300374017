#pragma once

#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "dlc/common/text_buffer.h"

namespace dlc {

class SlottedFile;

/// The layout shared by every file an agent keeps (its learned state, its outputs; an
/// AxisMemory on its own): text, one item per line, so that a human can read it and a diff shows
/// what changed:
///   <format> <version>      the header, e.g. "dlc-axis-memory 1"
///   <key> <value>           fields: a non-negative integer, or a number (FormatHexFloat)
///   <name> <n>              a vector: followed by n lines of one number each (FormatHexFloat)
///   checksum <16 hex>       WithChecksum(): FNV-1a 64 of every byte above
///   end
/// Every double round-trips bit for bit; the file is written atomically (a file of its own) or
/// as the newest record of a SlottedFile (whose slot adds two lines above and does the checksum).
class AgentFileWriter {
 public:
  AgentFileWriter(const std::string& format, int version);

  void Integer(const std::string& key, long value);
  void Real(const std::string& key, double value);
  void Vector(const std::string& name, const Eigen::VectorXd& values);

  /// Writes the file with its checksum to `path` (WriteFileAtomically; throws DurableFileError).
  void WriteTo(const std::string& path) const;
  /// Writes the lines (no checksum: the slot has its own) as `file`'s newest record
  /// (SlottedFile::Write; throws DurableFileError).
  void WriteTo(SlottedFile& file) const;

 private:
  TextBuffer body_;
};

/// Reads a file written by AgentFileWriter, item by item in the order written. Every problem is
/// thrown as `error(problem)`, the problem naming the line, so the caller decides how a damaged
/// file is reported (which file it is, how to fix it).
class AgentFileReader {
 public:
  using ErrorFactory = std::function<std::runtime_error(const std::string& problem)>;

  /// Reads `path`: nullopt when it does not exist. Otherwise checks, before anything else is
  /// read, that its header is "<format> <version>" (`kind`, e.g. "axis memory", names the file
  /// in that error) and that its checksum matches; throws `error(problem)` when not.
  static std::optional<AgentFileReader> Open(const std::string& path, const std::string& format,
                                             int version, const std::string& kind,
                                             ErrorFactory error);
  /// Reads `lines`, a record whose integrity is already checked (SlottedFile::Load's body):
  /// what Open() reads, without the checksum and end lines. Checks the header as Open() does.
  static AgentFileReader FromCheckedLines(std::string lines, const std::string& format,
                                          int version, const std::string& kind,
                                          ErrorFactory error);

  /// A line "<key> <non-negative integer>".
  long Integer(const std::string& key);
  /// A line "<key> <number>".
  double Real(const std::string& key);
  /// A line "<name> <n>", then n numbers.
  Eigen::VectorXd Vector(const std::string& name);
  /// The n numbers of a vector whose line "<name> <n>" was read with Integer().
  Eigen::VectorXd Values(const std::string& name, long size);
  /// Checks that nothing follows (but the checksum, which Open() has checked).
  void ExpectEnd();

  /// `problem` at the current line, as `error` makes it.
  std::runtime_error Fail(const std::string& problem) const;

 private:
  // The reader of `lines` (checksum verified and cut off) after checking its header line.
  AgentFileReader(std::string lines, const std::string& format, int version,
                  const std::string& kind, ErrorFactory error);
  // The header check's problem, empty when `first_line` is "<format> <version>".
  static std::string HeaderProblem(const std::string& first_line, const std::string& format,
                                   int version, const std::string& kind);
  std::string Next(const std::string& expecting);
  // The text after "<key> " on the next line; `kind` ("<n>") words the error when it is not there.
  std::string ValueOf(const std::string& key, const std::string& kind);

  std::istringstream in_;
  ErrorFactory error_;
  int line_ = 0;
};

}  // namespace dlc
