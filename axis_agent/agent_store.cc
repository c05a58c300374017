#include "axis_agent/agent_store.h"

#include <filesystem>
#include <stdexcept>

#include "axis_agent/agent_file.h"
#include "core/durable_file.h"

namespace dlc {

namespace {

// Format 3: the report's held inputs (protocol.mode realtime); 2 was AgentFileWriter's layout,
// checksummed; format 1 had no checksum.
constexpr const char* kOutputsFormat = "dlc-axis-outputs";
constexpr const char* kReportFormat = "dlc-axis-report";
constexpr int kVersion = 3;

// Held flags as a vector of 0/1 numbers (the file layout's one array type).
Eigen::VectorXd HeldVector(const std::vector<std::int8_t>& held) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(held.size()));
  for (std::size_t k = 0; k < held.size(); ++k) v(static_cast<Eigen::Index>(k)) = held[k];
  return v;
}

std::vector<std::int8_t> HeldFlags(const Eigen::VectorXd& v, const AgentFileReader& file) {
  std::vector<std::int8_t> held;
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (v(k) != 0.0 && v(k) != 1.0) throw file.Fail("held flags are 0 or 1");
    held.push_back(static_cast<std::int8_t>(v(k)));
  }
  return held;
}

// The one way out of a damaged agent file: start afresh.
std::runtime_error Damaged(const std::string& path, const std::string& problem) {
  return std::runtime_error(path + ": corrupt agent file (" + problem +
                            "); delete the --memory folder to start afresh");
}

AgentFileReader::ErrorFactory DamagedFile(const std::string& path) {
  return [path](const std::string& problem) { return Damaged(path, problem); };
}

}  // namespace

AgentStore::AgentStore(std::string dir, int axis) : dir_(std::move(dir)), axis_(axis) {
  std::error_code error;
  std::filesystem::create_directories(dir_, error);
  if (error || !std::filesystem::is_directory(dir_)) {
    throw std::runtime_error("--memory " + dir_ + ": cannot create the folder: " +
                             error.message());
  }
}

std::string AgentStore::Path(const std::string& suffix) const {
  return (std::filesystem::path(dir_) / ("axis" + std::to_string(axis_) + suffix)).string();
}

std::string AgentStore::memory_path() const { return Path(".memory"); }

std::optional<AxisMemory> AgentStore::LoadMemory() const {
  try {
    return AxisMemory::Load(memory_path());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) +
                             "; delete the --memory folder to start afresh");
  }
}

void AgentStore::SaveMemory(const AxisMemory& memory) const { memory.Save(memory_path()); }

std::optional<AgentStore::Outputs> AgentStore::LoadOutputs() const {
  const std::string path = Path(".outputs");
  std::optional<AgentFileReader> file =
      AgentFileReader::Open(path, kOutputsFormat, kVersion, "axis outputs", DamagedFile(path));
  if (!file) return std::nullopt;
  Outputs outputs;
  outputs.rep = static_cast<int>(file->Integer("rep"));
  outputs.y = file->Vector("y");
  file->ExpectEnd();
  return outputs;
}

void AgentStore::SaveOutputs(const Outputs& outputs) const {
  AgentFileWriter file(kOutputsFormat, kVersion);
  file.Integer("rep", outputs.rep);
  file.Vector("y", outputs.y);
  file.WriteTo(Path(".outputs"));
}

std::optional<AxisRepetitionReport> AgentStore::LoadReport() const {
  const std::string path = Path(".report");
  std::optional<AgentFileReader> file =
      AgentFileReader::Open(path, kReportFormat, kVersion, "axis report", DamagedFile(path));
  if (!file) return std::nullopt;
  AxisRepetitionReport report;
  report.rep = static_cast<int>(file->Integer("rep"));
  report.axis = static_cast<int>(file->Integer("axis"));
  report.max_abs_error = file->Real("max_abs_error");
  report.rms_error = file->Real("rms_error");
  report.desired = file->Vector("desired");
  report.output = file->Vector("output");
  report.input = file->Vector("input");
  report.held = HeldFlags(file->Vector("held"), *file);
  file->ExpectEnd();
  return report;
}

void AgentStore::SaveReport(const AxisRepetitionReport& report) const {
  AgentFileWriter file(kReportFormat, kVersion);
  file.Integer("rep", report.rep);
  file.Integer("axis", report.axis);
  file.Real("max_abs_error", report.max_abs_error);
  file.Real("rms_error", report.rms_error);
  file.Vector("desired", report.desired);
  file.Vector("output", report.output);
  file.Vector("input", report.input);
  file.Vector("held", HeldVector(report.held));
  file.WriteTo(Path(".report"));
}

}  // namespace dlc
