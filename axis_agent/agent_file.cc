#include "axis_agent/agent_file.h"

#include <cerrno>
#include <cstdlib>
#include <utility>

#include "core/durable_file.h"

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

AgentFileReader::AgentFileReader(const std::string& text, ErrorFactory error)
    : in_(text), error_(std::move(error)) {}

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

  AgentFileReader reader(*text, std::move(error));
  const std::string header = reader.Next("the header");
  const std::string expected = format + " " + std::to_string(version);
  if (header != expected) {
    if (header.rfind(format + " ", 0) == 0) {
      throw reader.error_("unsupported format '" + header + "' (this build reads '" + expected +
                          "')");
    }
    throw reader.error_("not an " + kind + " file (first line is not '" + expected + "')");
  }
  const ChecksumVerdict verdict = VerifyChecksum(*text);
  if (!verdict.problem.empty()) throw reader.error_(verdict.problem);
  return reader;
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
  if (Next("checksum").rfind("checksum ", 0) != 0) {
    throw Fail("unexpected data before the checksum line");
  }
}

std::runtime_error AgentFileReader::Fail(const std::string& problem) const {
  return error_("line " + std::to_string(line_) + ": " + problem);
}

}  // namespace dlc
