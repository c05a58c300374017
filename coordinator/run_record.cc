#include "coordinator/run_record.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/durable_file.h"
#include "core/text_buffer.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

void WriteText(const std::string& text, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

// A shell word: single quotes, a quote written as '\''.
std::string ShellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

const char* kGnuplotMissing = "gnuplot not found: apt-get install gnuplot-nox";

bool GnuplotOnPath() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    if (::access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

// The repetitions that exist in the record, in the order asked, without duplicates; when none
// are asked for (or none exist), the first and the last.
std::vector<int> ChosenRepetitions(const RunRecord& record, const std::vector<int>& asked) {
  const int total = static_cast<int>(record.repetitions.size());
  std::vector<int> chosen;
  for (int rep : asked) {
    if (rep >= 1 && rep <= total && std::find(chosen.begin(), chosen.end(), rep) == chosen.end()) {
      chosen.push_back(rep);
    }
  }
  if (chosen.empty() && total > 0) {
    chosen.push_back(1);
    if (total > 1) chosen.push_back(total);
  }
  return chosen;
}

// Error e(k) = y*(k) − y(k), k = 0..p, of one axis in one repetition.
Eigen::VectorXd ErrorHistory(const AxisRepetitionReport& report) {
  return report.desired - report.output;
}

// Once at the top of the one script: `reset` between plots keeps the terminal and the output.
const char* kTerminal = "set terminal pngcairo size 900,600 enhanced font 'Sans,10'\n";

// Writes the data of error_history_axis<axis>.png, appends its plot to `script` and returns
// the PNG's path.
std::string AddErrorHistoryPlot(const RunRecord& record, const std::vector<int>& chosen, int axis,
                                const fs::path& dir, const std::string& title,
                                std::ostringstream& script) {
  const std::string stem = "error_history_axis" + std::to_string(axis);
  const fs::path data = dir / (stem + ".dat");
  const fs::path png = dir / (stem + ".png");

  // Columns: t, then e(k) of each chosen repetition.
  const int p = static_cast<int>(record.repetitions.front()[axis].desired.size()) - 1;
  TextBuffer out;
  out << "# t";
  for (int rep : chosen) out << " rep" << rep;
  out << '\n';
  std::vector<Eigen::VectorXd> errors;
  for (int rep : chosen) errors.push_back(ErrorHistory(record.repetitions[rep - 1][axis]));
  for (int k = 0; k <= p; ++k) {
    out << k * record.sample_time;
    for (const Eigen::VectorXd& e : errors) out << ' ' << e(k);
    out << '\n';
  }
  WriteText(out.str(), data.string());

  script << "reset\nset output " << GnuplotQuoted(png.string()) << "\n"
         << "set title "
         << GnuplotQuoted(title + " - axis " + std::to_string(axis) + ": error e(k)")
         << " noenhanced\n"
         << "set xlabel 't [s]'\nset ylabel 'error y* - y'\nset grid\nset key outside right\n"
         << "plot ";
  for (size_t c = 0; c < chosen.size(); ++c) {
    if (c > 0) script << ", \\\n     ";
    script << GnuplotQuoted(data.string()) << " using 1:" << c + 2
           << " with linespoints pt 7 ps 0.5 title 'rep " << chosen[c] << "'";
  }
  script << "\n";
  return png.string();
}

// Writes the data of error_per_repetition.png, appends its plot to `script` and returns the
// PNG's path.
std::string AddErrorPerRepetitionPlot(const RunRecord& record, const fs::path& dir,
                                      const std::string& title, std::ostringstream& script) {
  const std::string stem = "error_per_repetition";
  const fs::path data = dir / (stem + ".dat");
  const fs::path png = dir / (stem + ".png");

  // Columns: rep, then max_abs_error of each axis.
  TextBuffer out;
  out << "# rep";
  for (int axis = 0; axis < record.num_axes; ++axis) out << " axis" << axis;
  out << '\n';
  for (size_t r = 0; r < record.repetitions.size(); ++r) {
    out << r + 1;
    for (const AxisRepetitionReport& report : record.repetitions[r]) {
      out << ' ' << report.max_abs_error;
    }
    out << '\n';
  }
  WriteText(out.str(), data.string());

  script << "reset\nset output " << GnuplotQuoted(png.string()) << "\n"
         << "set title " << GnuplotQuoted(title + ": max |e| per repetition") << " noenhanced\n"
         << "set xlabel 'repetition'\nset ylabel 'max_k |e(k)|' noenhanced\n"
         << "set logscale y\nset format y '10^{%L}'\nset grid\nset key top right\n"
         << "set xrange [0.5:" << record.repetitions.size() + 0.5 << "]\n"
         << "plot ";
  for (int axis = 0; axis < record.num_axes; ++axis) {
    if (axis > 0) script << ", \\\n     ";
    // Exact zeros have no logarithm: leave them out rather than fail.
    script << GnuplotQuoted(data.string()) << " using 1:($" << axis + 2 << " > 0 ? $"
           << axis + 2 << " : 1/0) with linespoints pt 7 ps 0.6 title 'axis " << axis << "'";
  }
  script << "\n";
  return png.string();
}

// The last line of gnuplot's messages that says something: gnuplot stops at the first error,
// which it prints last, after any warnings, as "<script>" line <n>: <what>.
std::string LastMessage(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") != std::string::npos) last = line;
  }
  return last;
}

}  // namespace

std::string GnuplotQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    quoted += c;
    if (c == '\'') quoted += '\'';
  }
  return quoted + "'";
}

void RunGnuplot(const std::string& script, const std::string& log) {
  if (!GnuplotOnPath()) {
    throw std::runtime_error(kGnuplotMissing);
  }
  const std::string command =
      "gnuplot " + ShellQuoted(script) + " > " + ShellQuoted(log) + " 2>&1";
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("gnuplot failed on " + script + " (see " + log +
                             "): " + LastMessage(log));
  }
  std::error_code ignored;
  if (fs::is_regular_file(log, ignored) && fs::file_size(log, ignored) == 0) {
    fs::remove(log, ignored);  // nothing to read: don't leave an empty file behind
  }
}

namespace {

constexpr const char* kErrorsHeader = "rep,axis,max_abs_error,rms_error,misses\n";
constexpr const char* kHistoryHeader = "rep,axis,k,t,y_desired,y,error,u,held\n";

// errors.csv's rows of one repetition.
void AppendErrorsRows(const std::vector<AxisRepetitionReport>& reports, TextBuffer& out) {
  for (const AxisRepetitionReport& report : reports) {
    out << report.rep << ',' << report.axis << ',' << report.max_abs_error << ','
        << report.rms_error << ',' << report.misses() << '\n';
  }
}

// Checks the sample counts of every report before a row is written (std::invalid_argument).
void CheckHistories(const std::vector<AxisRepetitionReport>& reports) {
  for (const AxisRepetitionReport& report : reports) {
    const int p = static_cast<int>(report.input.size());
    if (report.desired.size() != p + 1 || report.output.size() != p + 1) {
      throw std::invalid_argument("WriteHistoryCsv: rep " + std::to_string(report.rep) +
                                  " axis " + std::to_string(report.axis) +
                                  ": desired/output need p + 1 samples for p inputs");
    }
    if (!report.held.empty() && static_cast<int>(report.held.size()) != p) {
      throw std::invalid_argument("WriteHistoryCsv: rep " + std::to_string(report.rep) +
                                  " axis " + std::to_string(report.axis) +
                                  ": held needs p entries (or none)");
    }
  }
}

std::size_t HistoryRows(const std::vector<AxisRepetitionReport>& reports) {
  std::size_t rows = 0;
  for (const AxisRepetitionReport& report : reports) rows += report.input.size() + 1;
  return rows;
}

// history.csv's rows of one repetition. Precondition: CheckHistories(reports).
void AppendHistoryRows(const std::vector<AxisRepetitionReport>& reports, double sample_time,
                       TextBuffer& out) {
  for (const AxisRepetitionReport& report : reports) {
    const int p = static_cast<int>(report.input.size());
    for (int k = 0; k <= p; ++k) {
      out << report.rep << ',' << report.axis << ',' << k << ',' << k * sample_time << ','
          << report.desired(k) << ',' << report.output(k) << ','
          << report.desired(k) - report.output(k) << ',';
      if (k < p) {
        out << report.input(k) << ',' << (report.held.empty() ? 0 : int{report.held[k]});
      } else {
        out << ',';
      }
      out << '\n';
    }
  }
}

// Appends `text` to `path`, first `header` when the file does not exist or is empty.
void AppendText(const std::string& path, const char* header, const std::string& text) {
  std::error_code error;
  const bool fresh = !fs::exists(path, error) || fs::file_size(path, error) == 0;
  std::ofstream out(path, std::ios::app | std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for appending");
  if (fresh) out << header;
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

std::string ErrorsCsv(const RunRecord& record) {
  size_t rows = 0;
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) rows += reports.size();
  TextBuffer out(64 + rows * 56);  // about the widest row: two 24-character doubles
  out << kErrorsHeader;
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    AppendErrorsRows(reports, out);
  }
  return out.Release();
}

std::string HistoryCsv(const RunRecord& record) {
  size_t rows = 0;
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    CheckHistories(reports);
    rows += HistoryRows(reports);
  }
  // Reserved once: at p = 10,000 the text is over 100 MB, and regrowing it would copy it all.
  TextBuffer out(64 + rows * 100);
  out << kHistoryHeader;
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    AppendHistoryRows(reports, record.sample_time, out);
  }
  return out.Release();
}

void AppendRepetitionCsvs(const std::vector<AxisRepetitionReport>& reports, double sample_time,
                          const std::string& errors_path, const std::string& history_path) {
  CheckHistories(reports);
  TextBuffer errors(reports.size() * 56);
  AppendErrorsRows(reports, errors);
  TextBuffer history(HistoryRows(reports) * 100);
  AppendHistoryRows(reports, sample_time, history);
  AppendText(errors_path, kErrorsHeader, errors.str());
  AppendText(history_path, kHistoryHeader, history.str());
}

void SyncFiles(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    const bool synced = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
    if (!synced) throw std::runtime_error(path + ": cannot sync to disk");
  }
}

void WriteErrorsCsv(const RunRecord& record, const std::string& path) {
  WriteFileAtomically(path, ErrorsCsv(record));
}

void WriteHistoryCsv(const RunRecord& record, const std::string& path) {
  WriteFileAtomically(path, HistoryCsv(record));
}

void WritePlantStatsCsv(const PlantRunStats& stats, const std::string& path) {
  TextBuffer out;
  out << "mode,time_scale,retransmissions,restarts,misses,overruns,steps_timed,lateness_p50_s,"
         "lateness_p99_s,lateness_max_s,ignored\n"
      << stats.mode << ',' << stats.time_scale << ',' << stats.retransmissions << ','
      << stats.restarts << ',' << stats.misses << ',' << stats.overruns << ','
      << stats.steps_timed << ',' << stats.lateness_p50 << ',' << stats.lateness_p99 << ','
      << stats.lateness_max << ',' << stats.ignored << '\n';
  WriteFileAtomically(path, out.Release());
}

std::vector<std::string> WritePlots(const RunRecord& record, const std::vector<int>& repetitions,
                                    const std::string& dir, const std::string& title) {
  if (record.repetitions.empty()) {
    throw std::invalid_argument("WritePlots: the record has no repetitions to plot");
  }
  if (!GnuplotOnPath()) throw std::runtime_error(kGnuplotMissing);
  fs::create_directories(dir);
  const std::vector<int> chosen = ChosenRepetitions(record, repetitions);
  // One script, one gnuplot process for every plot: starting gnuplot (its libraries, cairo's
  // fonts) costs about twice what drawing one plot does (README, Benchmarks), so a process per
  // plot paid that start m + 1 times.
  std::ostringstream script;
  script << kTerminal;
  std::vector<std::string> written;
  for (int axis = 0; axis < record.num_axes; ++axis) {
    written.push_back(AddErrorHistoryPlot(record, chosen, axis, dir, title, script));
  }
  written.push_back(AddErrorPerRepetitionPlot(record, dir, title, script));
  script << "unset output\n";  // closes, and so completes, the last PNG
  const fs::path script_path = fs::path(dir) / "plots.gp";
  WriteText(script.str(), script_path.string());
  try {
    RunGnuplot(script_path.string(), (fs::path(dir) / "plots.log").string());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + "; --no-plots leaves the plots out");
  }
  return written;
}

std::string ProgressLine(const std::vector<AxisRepetitionReport>& reports,
                         int total_repetitions) {
  const int width = static_cast<int>(std::to_string(std::max(total_repetitions, 1)).size());
  const int rep = reports.empty() ? 0 : reports.front().rep;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "rep %*d/%d", width, rep, total_repetitions);
  std::string line = buffer;
  for (const AxisRepetitionReport& report : reports) {
    std::snprintf(buffer, sizeof(buffer), "  axis%d max|e| %.3e", report.axis,
                  report.max_abs_error);
    line += buffer;
  }
  return line;
}

}  // namespace dlc
