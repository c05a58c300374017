#include "dlc/records/run_record_reader.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "dlc/storage/durable_file.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

// A dlc CSV read line by line: its header checked, each row split into fields, and every
// problem thrown naming the file and the line.
class CsvRows {
 public:
  CsvRows(const fs::path& path, const char* header) : path_(path.string()), in_(path) {
    if (!fs::is_regular_file(path)) {
      throw std::runtime_error(path_ + ": not found; give the --out folder of a dlc simulate or "
                                       "dlc launch run (it holds errors.csv and history.csv)");
    }
    if (!in_ || !std::getline(in_, line_) || line_ + "\n" != header) {
      ++line_number_;
      Fail("the header is not dlc's \"" + std::string(header, std::string_view(header).size() - 1) +
           "\"");
    }
    ++line_number_;
  }

  // The next row's fields, or false at the end of the file.
  bool Next() {
    if (!std::getline(in_, line_)) return false;
    ++line_number_;
    fields_.clear();
    std::string_view rest(line_);
    while (true) {
      const size_t comma = rest.find(',');
      fields_.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    return true;
  }

  void ExpectFields(size_t count) const {
    if (fields_.size() != count) {
      Fail("expected " + std::to_string(count) + " comma-separated fields, got " +
           std::to_string(fields_.size()));
    }
  }
  std::string_view field(size_t i) const { return fields_[i]; }

  long Integer(size_t i, const char* name) const {
    const std::string text(fields_[i]);
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno != 0 || value < 0) {
      Fail(std::string(name) + " '" + text + "' is not a non-negative integer");
    }
    return value;
  }
  double Number(size_t i, const char* name) const {
    const std::optional<double> value = ParseHexFloat(std::string(fields_[i]));
    if (!value) Fail(std::string(name) + " '" + std::string(fields_[i]) + "' is not a number");
    return *value;
  }

  [[noreturn]] void Fail(const std::string& problem) const {
    throw std::runtime_error(path_ + " line " + std::to_string(line_number_) + ": " + problem +
                             " (not as dlc writes it, or cut short: run the study again)");
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
  long line_number_ = 0;
  std::vector<std::string_view> fields_;
};

// errors.csv: one report per axis per repetition, repetitions from 1, axes from 0 in each.
std::vector<std::vector<AxisRepetitionReport>> ReadErrorsCsv(const fs::path& path,
                                                              std::vector<std::vector<long>>& misses) {
  CsvRows rows(path, kErrorsCsvHeader);
  std::vector<std::vector<AxisRepetitionReport>> repetitions;
  size_t axes = 0;  // known once repetition 1 is complete
  while (rows.Next()) {
    rows.ExpectFields(5);
    const long rep = rows.Integer(0, "rep"), axis = rows.Integer(1, "axis");
    if (rep == static_cast<long>(repetitions.size()) + 1) {
      if (!repetitions.empty()) {
        if (axes == 0) axes = repetitions.back().size();
        if (repetitions.back().size() != axes) {
          rows.Fail("repetition " + std::to_string(rep - 1) + " has " +
                    std::to_string(repetitions.back().size()) + " axes, the first has " +
                    std::to_string(axes));
        }
      }
      repetitions.emplace_back();
      misses.emplace_back();
    } else if (repetitions.empty()) {
      rows.Fail("rep " + std::to_string(rep) + " first: repetitions count from 1");
    } else if (rep != static_cast<long>(repetitions.size())) {
      rows.Fail("rep " + std::to_string(rep) + " after rep " +
                std::to_string(repetitions.size()) + ": repetitions count 1, 2, 3, ...");
    }
    if (axes != 0 && axis >= static_cast<long>(axes)) {
      rows.Fail("axis " + std::to_string(axis) + ", but the first repetition has " +
                std::to_string(axes) + " axes");
    }
    if (axis != static_cast<long>(repetitions.back().size())) {
      rows.Fail("axis " + std::to_string(axis) + " where axis " +
                std::to_string(repetitions.back().size()) + " was due");
    }
    AxisRepetitionReport report;
    report.rep = static_cast<int>(rep);
    report.axis = static_cast<int>(axis);
    report.max_abs_error = rows.Number(2, "max_abs_error");
    report.rms_error = rows.Number(3, "rms_error");
    repetitions.back().push_back(std::move(report));
    misses.back().push_back(rows.Integer(4, "misses"));
  }
  if (repetitions.empty()) rows.Fail("no repetitions");
  if (axes != 0 && repetitions.back().size() != axes) {
    rows.Fail("the last repetition has " + std::to_string(repetitions.back().size()) +
              " axes, the first has " + std::to_string(axes));
  }
  return repetitions;
}

// One (rep, axis) history being read from history.csv.
struct HistoryColumns {
  std::vector<double> desired, output, input;
  std::vector<std::int8_t> held;
  void Clear() {
    desired.clear();
    output.clear();
    input.clear();
    held.clear();
  }
};

Eigen::VectorXd ToVector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// axes.csv: one row per axis, axes 0..m-1 in order, each name and unit as a scenario allows.
std::vector<AxisLabel> ReadAxesCsv(const fs::path& path, int num_axes) {
  CsvRows rows(path, kAxesCsvHeader);
  std::vector<AxisLabel> labels;
  while (rows.Next()) {
    rows.ExpectFields(3);
    if (rows.Integer(0, "axis") != static_cast<long>(labels.size())) {
      rows.Fail("axis " + std::string(rows.field(0)) + " where axis " +
                std::to_string(labels.size()) + " was due");
    }
    AxisLabel label{std::string(rows.field(1)), std::string(rows.field(2))};
    for (const auto& [text, is_unit] : {std::pair{&label.name, false}, {&label.unit, true}}) {
      const std::string problem = AxisLabelProblem(*text, is_unit);
      if (!problem.empty()) rows.Fail((is_unit ? "the unit " : "the name ") + problem);
    }
    labels.push_back(std::move(label));
  }
  if (static_cast<int>(labels.size()) != num_axes) {
    rows.Fail(std::to_string(labels.size()) + " axes, errors.csv has " + std::to_string(num_axes));
  }
  return labels;
}

}  // namespace

int CountRepetitions(const std::string& dir) {
  std::vector<std::vector<long>> misses;
  return static_cast<int>(ReadErrorsCsv(fs::path(dir) / "errors.csv", misses).size());
}

namespace {

// A run's errors.csv and axes.csv (when the folder has one): the record without histories, and
// each report's missed inputs for checking history.csv's held samples against.
RunRecord ReadErrorsAndLabels(const std::string& dir, std::vector<std::vector<long>>& misses) {
  RunRecord record;
  record.repetitions = ReadErrorsCsv(fs::path(dir) / "errors.csv", misses);
  record.num_axes = static_cast<int>(record.repetitions.front().size());
  const fs::path axes = fs::path(dir) / kAxesCsvName;
  if (fs::exists(axes)) record.axis_labels = ReadAxesCsv(axes, record.num_axes);
  return record;
}

}  // namespace

RunRecord ReadRunErrors(const std::string& dir) {
  std::vector<std::vector<long>> misses;
  return ReadErrorsAndLabels(dir, misses);
}

RunRecord ReadRunRecord(const std::string& dir, const std::vector<int>& whole) {
  std::vector<std::vector<long>> misses;
  RunRecord record = ReadErrorsAndLabels(dir, misses);
  const long total = static_cast<long>(record.repetitions.size()) * record.num_axes;

  CsvRows rows(fs::path(dir) / "history.csv", kHistoryCsvHeader);
  long group = 0;  // the (rep, axis) being read: rep = group / m + 1, axis = group % m
  long k = 0, p = -1;
  HistoryColumns columns;
  while (rows.Next()) {
    rows.ExpectFields(9);
    const long rep = rows.Integer(0, "rep"), axis = rows.Integer(1, "axis");
    if (group >= total) rows.Fail("a history beyond errors.csv's repetitions");
    const long due_rep = group / record.num_axes + 1, due_axis = group % record.num_axes;
    if (rep != due_rep || axis != due_axis || rows.Integer(2, "k") != k) {
      rows.Fail("rep " + std::to_string(rep) + " axis " + std::to_string(axis) + " k " +
                std::string(rows.field(2)) + " where rep " + std::to_string(due_rep) + " axis " +
                std::to_string(due_axis) + " k " + std::to_string(k) + " was due");
    }
    const bool last = rows.field(7).empty();  // k = p: no input follows
    const bool keep = std::find(whole.begin(), whole.end(), rep) != whole.end();
    if (group == 0 && k == 1) record.sample_time = rows.Number(3, "t");
    if (keep) {
      const double desired = rows.Number(4, "y_desired"), output = rows.Number(5, "y");
      if (rows.Number(6, "error") != desired - output) {
        rows.Fail("error is not y_desired - y");
      }
      columns.desired.push_back(desired);
      columns.output.push_back(output);
      if (!last) {
        columns.input.push_back(rows.Number(7, "u"));
        const long held = rows.Integer(8, "held");
        if (held > 1) rows.Fail("held is 0 or 1");
        columns.held.push_back(static_cast<std::int8_t>(held));
      }
    }
    if (!last) {
      ++k;
      continue;
    }
    if (!rows.field(8).empty()) rows.Fail("held without an input");
    if (k == 0 || (p >= 0 && k != p)) {
      rows.Fail("a history of " + std::to_string(k) + " steps; " +
                (p >= 0 ? "the first has " + std::to_string(p) : "a history has at least one"));
    }
    p = k;
    if (keep) {
      AxisRepetitionReport& report = record.repetitions[rep - 1][axis];
      report.desired = ToVector(columns.desired);
      report.output = ToVector(columns.output);
      report.input = ToVector(columns.input);
      const long held = std::count(columns.held.begin(), columns.held.end(), 1);
      if (held != misses[rep - 1][axis]) {
        rows.Fail("rep " + std::to_string(rep) + " axis " + std::to_string(axis) + " holds " +
                  std::to_string(held) + " inputs, errors.csv says " +
                  std::to_string(misses[rep - 1][axis]) + " missed");
      }
      // No held sample at all is how a record says "nothing could be held" (AxisRepetitionReport).
      if (held > 0) report.held = columns.held;
    }
    columns.Clear();
    ++group;
    k = 0;
  }
  if (group != total || k != 0) {
    rows.Fail("the file ends after " + std::to_string(group) + " whole histories; errors.csv has " +
              std::to_string(total));
  }
  return record;
}

}  // namespace dlc
