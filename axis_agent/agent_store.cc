#include "axis_agent/agent_store.h"

#include <filesystem>
#include <stdexcept>

#include "axis_agent/agent_file.h"
#include "core/durable_file.h"

namespace dlc {

namespace {

// Formats 2 (AgentFileWriter's layout, checksummed); format 1 had no checksum.
constexpr const char* kOutputsFormat = "dlc-axis-outputs";
constexpr const char* kReportFormat = "dlc-axis-report";
constexpr int kVersion = 2;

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
  file.WriteTo(Path(".report"));
}

}  // namespace dlc
