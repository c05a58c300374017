#include "axis_agent/agent_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dlc {

namespace {

std::string Hex(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", value);
  return buffer;
}

void WriteVector(std::ostream& out, const char* name, const Eigen::VectorXd& v) {
  out << name << ' ' << v.size();
  for (Eigen::Index k = 0; k < v.size(); ++k) out << ' ' << Hex(v(k));
  out << '\n';
}

/// Reads whitespace-separated tokens of one of our files; throws naming the path on any defect.
class Reader {
 public:
  Reader(const std::string& path, std::istream& in) : path_(path), in_(in) {}
  void Expect(const std::string& word) {
    std::string got;
    if (!(in_ >> got) || got != word) Fail("expected '" + word + "'");
  }
  long Integer() {
    long v;
    if (!(in_ >> v)) Fail("expected an integer");
    return v;
  }
  double Real() {
    std::string token;
    if (!(in_ >> token)) Fail("expected a number");
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') Fail("bad number '" + token + "'");
    return v;
  }
  Eigen::VectorXd Vector(const std::string& name) {
    Expect(name);
    const long n = Integer();
    if (n < 0 || n > 100000000) Fail("bad length");
    Eigen::VectorXd v(n);
    for (long k = 0; k < n; ++k) v(k) = Real();
    return v;
  }
  [[noreturn]] void Fail(const std::string& what) {
    throw std::runtime_error(path_ + ": corrupt agent file (" + what +
                             "); delete the --memory folder to start afresh");
  }

 private:
  std::string path_;
  std::istream& in_;
};

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw std::runtime_error(path + ": cannot flush: " + std::strerror(errno));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot rename into place: " + std::strerror(errno));
  }
  const std::string folder = std::filesystem::path(path).parent_path().string();
  const int dir_fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);  // makes the rename durable
    ::close(dir_fd);
  }
}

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

std::optional<AxisMemory> AgentStore::LoadMemory() const { return AxisMemory::Load(memory_path()); }

void AgentStore::SaveMemory(const AxisMemory& memory) const { memory.Save(memory_path()); }

std::optional<AgentStore::Outputs> AgentStore::LoadOutputs() const {
  const std::string path = Path(".outputs");
  std::ifstream in(path);
  if (!in) return std::nullopt;
  Reader reader(path, in);
  reader.Expect("dlc-axis-outputs");
  reader.Expect("1");
  Outputs outputs;
  reader.Expect("rep");
  outputs.rep = static_cast<int>(reader.Integer());
  outputs.y = reader.Vector("y");
  reader.Expect("end");
  return outputs;
}

void AgentStore::SaveOutputs(const Outputs& outputs) const {
  std::ostringstream out;
  out << "dlc-axis-outputs 1\nrep " << outputs.rep << '\n';
  WriteVector(out, "y", outputs.y);
  out << "end\n";
  WriteFileAtomically(Path(".outputs"), out.str());
}

std::optional<AxisRepetitionReport> AgentStore::LoadReport() const {
  const std::string path = Path(".report");
  std::ifstream in(path);
  if (!in) return std::nullopt;
  Reader reader(path, in);
  reader.Expect("dlc-axis-report");
  reader.Expect("1");
  AxisRepetitionReport report;
  reader.Expect("rep");
  report.rep = static_cast<int>(reader.Integer());
  reader.Expect("axis");
  report.axis = static_cast<int>(reader.Integer());
  reader.Expect("max_abs_error");
  report.max_abs_error = reader.Real();
  reader.Expect("rms_error");
  report.rms_error = reader.Real();
  report.desired = reader.Vector("desired");
  report.output = reader.Vector("output");
  report.input = reader.Vector("input");
  reader.Expect("end");
  return report;
}

void AgentStore::SaveReport(const AxisRepetitionReport& report) const {
  std::ostringstream out;
  out << "dlc-axis-report 1\nrep " << report.rep << "\naxis " << report.axis
      << "\nmax_abs_error " << Hex(report.max_abs_error) << "\nrms_error "
      << Hex(report.rms_error) << '\n';
  WriteVector(out, "desired", report.desired);
  WriteVector(out, "output", report.output);
  WriteVector(out, "input", report.input);
  out << "end\n";
  WriteFileAtomically(Path(".report"), out.str());
}

}  // namespace dlc
