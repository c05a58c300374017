#include "dlc/learning/agent_file.h"

#include <cerrno>
#include <cstdlib>
#include <utility>

#include "dlc/storage/durable_file.h"
#include "dlc/storage/slotted_file.h"

namespace dlc {
namespace {

std::string Shorten(const std::string& text) {
  return text.size() <= 40 ? text : text.substr(0, 40) + "...";
}

}  // namespace

AgentFileWriter::AgentFileWriter(const std::string& format, int version) {
  body_ << format << ' ' << version << '\n';
}

void AgentFileWriter::Integer(const std::string& key, long value) {
  body_ << key << ' ' << value << '\n';
}

void AgentFileWriter::Real(const std::string& key, double value) {
  std::array<char, 48> buffer;
  body_ << key << ' ' << FormatHexFloat(value, buffer) << '\n';
}

void AgentFileWriter::Vector(const std::string& name, const Eigen::VectorXd& values) {
  body_ << name << ' ' << static_cast<long>(values.size()) << '\n';
  body_.Reserve(body_.size() + 26 * static_cast<std::size_t>(values.size()));  // "-0x1.<13>p-1022\n"
  std::array<char, 48> buffer;
  for (const double value : values) body_ << FormatHexFloat(value, buffer) << '\n';
}

void AgentFileWriter::WriteTo(const std::string& path) const {
  std::string text = body_.str();  // a copy: WriteTo() is const and may be called again
  AppendChecksum(text);
  WriteFileAtomically(path, text);
}

void AgentFileWriter::WriteTo(SlottedFile& file) const { file.Write(body_.str()); }

std::string AgentFileReader::HeaderProblem(const std::string& first_line,
                                           const std::string& format, int version,
                                           const std::string& kind) {
  const std::string expected = format + " " + std::to_string(version);
  if (first_line == expected) return "";
  if (first_line.rfind(format + " ", 0) == 0) {
    return "unsupported format '" + first_line + "' (this build reads '" + expected + "')";
  }
  return "not an " + kind + " file (first line is not '" + expected + "')";
}

AgentFileReader::AgentFileReader(std::string lines, const std::string& format, int version,
                                 const std::string& kind, ErrorFactory error)
    : in_(std::move(lines)), error_(std::move(error)) {
  const std::string problem = HeaderProblem(Next("the header"), format, version, kind);
  if (!problem.empty()) throw error_(problem);
}

AgentFileReader AgentFileReader::FromCheckedLines(std::string lines, const std::string& format,
                                                  int version, const std::string& kind,
                                                  ErrorFactory error) {
  if (lines.empty()) throw error("empty record");
  return AgentFileReader(std::move(lines), format, version, kind, std::move(error));
}

std::optional<AgentFileReader> AgentFileReader::Open(const std::string& path,
                                                     const std::string& format, int version,
                                                     const std::string& kind,
                                                     ErrorFactory error) {
  std::optional<std::string> text;
  try {
    text = ReadFileIfExists(path);
  } catch (const DurableFileError& e) {
    throw error(e.problem());
  }
  if (!text) return std::nullopt;
  if (text->empty()) throw error("empty file (truncated?)");
  // The header first: an older format (without a checksum) is named as such.
  const std::string problem =
      HeaderProblem(text->substr(0, text->find('\n')), format, version, kind);
  if (!problem.empty()) throw error(problem);
  ChecksumVerdict verdict = VerifyChecksum(*text);
  if (!verdict.problem.empty()) throw error(verdict.problem);
  return AgentFileReader(std::move(verdict.body), format, version, kind, std::move(error));
}

std::string AgentFileReader::Next(const std::string& expecting) {
  std::string line;
  if (!std::getline(in_, line)) {
    throw error_("truncated: ends before " + expecting + " (line " + std::to_string(line_ + 1) +
                 ")");
  }
  ++line_;
  return line;
}

std::string AgentFileReader::ValueOf(const std::string& key, const std::string& kind) {
  const std::string line = Next(key);
  const std::string expected_start = key + " ";
  if (line.rfind(expected_start, 0) != 0) {
    throw Fail("expected '" + key + " " + kind + "', got '" + Shorten(line) + "'");
  }
  return line.substr(expected_start.size());
}

long AgentFileReader::Integer(const std::string& key) {
  const std::string number = ValueOf(key, "<n>");
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(number.c_str(), &end, 10);
  if (number.empty() || *end != '\0' || errno != 0 || value < 0 || value > 100000000) {
    throw Fail("bad " + key + " '" + Shorten(number) + "'");
  }
  return value;
}

double AgentFileReader::Real(const std::string& key) {
  const std::string text = ValueOf(key, "<number>");
  const std::optional<double> value = ParseHexFloat(text);
  if (!value) throw Fail("bad number '" + Shorten(key + " " + text) + "'");
  return *value;
}

Eigen::VectorXd AgentFileReader::Vector(const std::string& name) {
  return Values(name, Integer(name));
}

Eigen::VectorXd AgentFileReader::Values(const std::string& name, long size) {
  Eigen::VectorXd values(size);
  for (long k = 0; k < size; ++k) {
    const std::string line = Next(name);
    const std::optional<double> value = ParseHexFloat(line);
    if (!value) throw Fail("bad number '" + Shorten(line) + "'");
    values(k) = *value;
  }
  return values;
}

void AgentFileReader::ExpectEnd() {
  std::string line;
  if (std::getline(in_, line)) {
    ++line_;
    throw Fail("unexpected data after the last item");
  }
}

std::runtime_error AgentFileReader::Fail(const std::string& problem) const {
  return error_("line " + std::to_string(line_) + ": " + problem);
}

}  // namespace dlc
