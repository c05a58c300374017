#include "dlc/records/run_record.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "dlc/storage/durable_file.h"
#include "dlc/common/text_buffer.h"
#include "dlc/records/history_rows.h"
#include "dlc/plot/figure.h"
#include "dlc/plot/figure_file.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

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

// error_history_axis<axis>: e(k) = y*(k) - y(k) of each chosen repetition against t, the y
// axis naming the axis's output and unit ("error r* − r [m]").
Figure ErrorHistoryFigure(const RunRecord& record, const std::vector<int>& chosen, int axis,
                          const std::string& title) {
  const AxisLabel label = LabelOf(record.axis_labels, axis);
  PlotPanel panel;
  panel.x_label = "t [s]";
  panel.y_label = WithUnit("error " + label.name + "* − " + label.name, label.unit);
  for (int rep : chosen) {
    const AxisRepetitionReport& report = record.repetitions[rep - 1][axis];
    const Eigen::VectorXd error = report.desired - report.output;
    PlotSeries series{"rep " + std::to_string(rep), {}, {}};
    series.x.resize(error.size());
    for (Eigen::Index k = 0; k < error.size(); ++k) series.x[k] = k * record.sample_time;
    series.y.assign(error.data(), error.data() + error.size());
    panel.series.push_back(std::move(series));
  }
  Figure figure;
  figure.title = title + " - axis " + std::to_string(axis) + ": error e(k)";
  figure.panels.push_back(std::move(panel));
  return figure;
}

// error_per_repetition: max |e| of each axis against the repetition, on a log scale (exact
// zeros, which have no logarithm, are left out). Errors of different units share no axis: one
// panel per unit, in the order the units first appear.
Figure ErrorPerRepetitionFigure(const RunRecord& record, const std::string& title) {
  std::vector<std::string> units;
  for (int axis = 0; axis < record.num_axes; ++axis) {
    const std::string unit = LabelOf(record.axis_labels, axis).unit;
    if (std::find(units.begin(), units.end(), unit) == units.end()) units.push_back(unit);
  }
  Figure figure;
  figure.title = title + ": max |e| per repetition";
  figure.height = std::max(figure.height, 330 * static_cast<int>(units.size()));
  for (const std::string& unit : units) {
    PlotPanel panel;
    panel.y_label = WithUnit("max_k |e(k)|", unit);
    panel.y_scale = PlotScale::kLog;
    panel.x_min = 0.5;
    panel.x_max = record.repetitions.size() + 0.5;
    for (int axis = 0; axis < record.num_axes; ++axis) {
      const AxisLabel label = LabelOf(record.axis_labels, axis);
      if (label.unit != unit) continue;
      PlotSeries series{"axis " + std::to_string(axis) + " " + label.name, {}, {}};
      for (size_t r = 0; r < record.repetitions.size(); ++r) {
        series.x.push_back(static_cast<double>(r + 1));
        series.y.push_back(record.repetitions[r][axis].max_abs_error);
      }
      panel.series.push_back(std::move(series));
    }
    figure.panels.push_back(std::move(panel));
  }
  figure.panels.back().x_label = "repetition";  // the panels share it
  return figure;
}

}  // namespace

namespace {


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

// Appends `text` to `path`, first `header` when the file does not exist or is empty. Every
// failure names the file and errno (a full disk, a read-only folder).
void AppendText(const std::string& path, const char* header, const std::string& text) {
  const auto fail = [&](const std::string& what) {
    return std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
  };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw fail("cannot open for appending");
  struct stat status {};
  const bool fresh = ::fstat(fd, &status) == 0 && status.st_size == 0;
  bool ok = !fresh || WriteAll(fd, header);
  ok = ok && WriteAll(fd, text);
  if (!ok) {
    const std::runtime_error error = fail("write failed");
    ::close(fd);
    throw error;
  }
  if (::close(fd) != 0) throw fail("write failed (close)");
}

}  // namespace

std::string ErrorsCsv(const RunRecord& record) {
  size_t rows = 0;
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) rows += reports.size();
  TextBuffer out(64 + rows * 56);  // about the widest row: two 24-character doubles
  out << kErrorsCsvHeader;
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
  out << kHistoryCsvHeader;
  HistoryRowWriter history(record.sample_time);
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    history.Append(reports, out);
  }
  return out.Release();
}

void AppendRepetitionCsvs(const std::vector<AxisRepetitionReport>& reports,
                          HistoryRowWriter& history, const std::string& errors_path,
                          const std::string& history_path) {
  CheckHistories(reports);
  TextBuffer errors(reports.size() * 56);
  AppendErrorsRows(reports, errors);
  TextBuffer rows(HistoryRows(reports) * 128);  // about the widest row: no regrowing
  history.Append(reports, rows);
  AppendText(errors_path, kErrorsCsvHeader, errors.str());
  AppendText(history_path, kHistoryCsvHeader, rows.str());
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

void WriteAxesCsv(const std::vector<AxisLabel>& labels, int num_axes, const std::string& path) {
  TextBuffer out;
  out << kAxesCsvHeader;
  for (int axis = 0; axis < num_axes; ++axis) {
    const AxisLabel label = LabelOf(labels, axis);
    out << axis << ',' << label.name << ',' << label.unit << '\n';
  }
  WriteFileAtomically(path, out.Release());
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
                                    const std::string& dir, const std::string& title,
                                    PlotFormat format) {
  if (record.repetitions.empty()) {
    throw std::invalid_argument("WritePlots: the record has no repetitions to plot");
  }
  fs::create_directories(dir);
  const std::vector<int> chosen = ChosenRepetitions(record, repetitions);
  std::vector<Figure> figures;
  std::vector<std::string> stems;
  for (int axis = 0; axis < record.num_axes; ++axis) {
    figures.push_back(ErrorHistoryFigure(record, chosen, axis, title));
    stems.push_back((fs::path(dir) / ("error_history_axis" + std::to_string(axis))).string());
  }
  figures.push_back(ErrorPerRepetitionFigure(record, title));
  stems.push_back((fs::path(dir) / "error_per_repetition").string());
  // Atomically: a plot can be drawn again from the CSVs, but a reader never sees half of one.
  return WriteFigures(figures, stems, format,
                      [](const std::string& path, const std::string& content) {
                        WriteFileAtomically(path, content);
                      });
}

std::string ProgressLine(const std::vector<AxisRepetitionReport>& reports,
                         int total_repetitions, const std::vector<AxisLabel>& labels) {
  const int width = static_cast<int>(std::to_string(std::max(total_repetitions, 1)).size());
  const int rep = reports.empty() ? 0 : reports.front().rep;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "rep %*d/%d", width, rep, total_repetitions);
  std::string line = buffer;
  for (const AxisRepetitionReport& report : reports) {
    const AxisLabel label = LabelOf(labels, report.axis);
    std::snprintf(buffer, sizeof(buffer), " max|e| %.3e", report.max_abs_error);
    line += "  axis" + std::to_string(report.axis) + " " + label.name + buffer;
    if (!label.unit.empty()) line += " " + label.unit;
    if (const long missed = report.misses(); missed > 0) {
      line += ", " + std::to_string(missed) + " missed";
    }
  }
  return line;
}

std::string MissWarning::Check(const std::vector<AxisRepetitionReport>& reports) {
  if (warned_) return "";
  long missed = 0;
  for (const AxisRepetitionReport& report : reports) missed += report.misses();
  if (missed == 0) return "";
  warned_ = true;
  return "warning: repetition " + std::to_string(reports.front().rep) + ": " +
         std::to_string(missed) +
         " inputs missed their deadline and the plant held the previous ones, so this run is "
         "not the lock-step result; the progress lines count them (\", N missed\"): raise "
         "sample_time or protocol.time_scale, or run protocol.mode=batch";
}

}  // namespace dlc
