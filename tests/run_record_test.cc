// The run record's files: CSVs that round-trip every double, PNG plots, progress lines.

#include "coordinator/run_record.h"
#include "core/durable_file.h"


#include <cfloat>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;
using test::Bits;
using test::Fields;
using test::FreshDir;
using test::IsPng;
using test::Lines;

double Parse(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

// Values chosen so that a lossy format (%g, fixed digits) would not round-trip them.
RunRecord MakeRecord(int repetitions, int axes, int p) {
  RunRecord record;
  record.sample_time = 0.1 / 3.0;
  record.num_axes = axes;
  for (int rep = 1; rep <= repetitions; ++rep) {
    std::vector<AxisRepetitionReport> reports;
    for (int axis = 0; axis < axes; ++axis) {
      AxisRepetitionReport report;
      report.rep = rep;
      report.axis = axis;
      report.desired = Eigen::VectorXd::LinSpaced(p + 1, 0.0, 1.0 / 7.0).array() + axis;
      report.output = report.desired.array() - std::pow(0.37, rep) / (axis + 3.0) *
                                                   Eigen::ArrayXd::LinSpaced(p + 1, 0.0, 1.0);
      report.input = Eigen::VectorXd::LinSpaced(p, 1.0 / 3.0, 2.0 / 3.0) * rep;
      if (axis == 1 && rep % 2 == 0) {  // some with held inputs (a realtime run), some without
        report.held.assign(p, 0);
        for (int k = 0; k < p; k += 3) report.held[k] = 1;
      }
      const Eigen::VectorXd e = (report.desired - report.output).tail(p);
      report.max_abs_error = e.cwiseAbs().maxCoeff();
      report.rms_error = std::sqrt(e.squaredNorm() / p);
      reports.push_back(report);
    }
    record.repetitions.push_back(reports);
  }
  return record;
}

TEST(RunRecordTest, ErrorsCsvHasTheHeaderAndRoundTripsEveryValue) {
  const RunRecord record = MakeRecord(4, 2, 5);
  const FreshDir dir("errors");
  const fs::path path = dir / "errors.csv";
  WriteErrorsCsv(record, path.string());
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 1u + 4 * 2);
  EXPECT_EQ(lines[0], "rep,axis,max_abs_error,rms_error,misses");
  for (int rep = 1; rep <= 4; ++rep) {
    for (int axis = 0; axis < 2; ++axis) {
      const std::vector<std::string> fields = Fields(lines[1 + (rep - 1) * 2 + axis]);
      ASSERT_EQ(fields.size(), 5u);
      EXPECT_EQ(fields[0], std::to_string(rep));
      EXPECT_EQ(fields[1], std::to_string(axis));
      const AxisRepetitionReport& report = record.repetitions[rep - 1][axis];
      EXPECT_EQ(Parse(fields[2]), report.max_abs_error);  // bit for bit
      EXPECT_EQ(Parse(fields[3]), report.rms_error);
      EXPECT_EQ(fields[4], std::to_string(report.misses()));
    }
  }
}

TEST(RunRecordTest, HistoryCsvHasOneRowPerSampleAndNoInputAtTheLastStep) {
  const int repetitions = 3, axes = 2, p = 6;
  const RunRecord record = MakeRecord(repetitions, axes, p);
  const FreshDir dir("history");
  const fs::path path = dir / "history.csv";
  WriteHistoryCsv(record, path.string());
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 1u + repetitions * axes * (p + 1));
  EXPECT_EQ(lines[0], "rep,axis,k,t,y_desired,y,error,u,held");
  size_t row = 1;
  for (int rep = 1; rep <= repetitions; ++rep) {
    for (int axis = 0; axis < axes; ++axis) {
      const AxisRepetitionReport& report = record.repetitions[rep - 1][axis];
      for (int k = 0; k <= p; ++k, ++row) {
        const std::vector<std::string> f = Fields(lines[row]);
        ASSERT_EQ(f.size(), 9u) << lines[row];
        EXPECT_EQ(f[0], std::to_string(rep));
        EXPECT_EQ(f[1], std::to_string(axis));
        EXPECT_EQ(f[2], std::to_string(k));
        EXPECT_EQ(Parse(f[3]), k * record.sample_time);
        EXPECT_EQ(Parse(f[4]), report.desired(k));
        EXPECT_EQ(Parse(f[5]), report.output(k));
        EXPECT_EQ(Parse(f[6]), report.desired(k) - report.output(k));
        if (k < p) {
          EXPECT_EQ(Parse(f[7]), report.input(k));
          EXPECT_EQ(f[8], report.held.empty() ? "0" : std::to_string(report.held[k]));
        } else {
          EXPECT_EQ(f[7], "") << "u(p) does not exist";
          EXPECT_EQ(f[8], "");
        }
      }
    }
  }
}

TEST(RunRecordTest, HistoryCsvRejectsInconsistentReports) {
  RunRecord record = MakeRecord(1, 1, 4);
  record.repetitions[0][0].output.conservativeResize(3);
  const FreshDir dir("bad_history");
  const fs::path path = dir / "history.csv";
  EXPECT_THROW(WriteHistoryCsv(record, path.string()), std::invalid_argument);
}

// The coordinator's CSVs grow a repetition at a time: after each, they are the very texts the
// whole record's would be (the same rows, the header once), held inputs and all.
TEST(RunRecordTest, CsvsAppendedARepetitionAtATimeAreTheWholeRecordsCsvs) {
  const RunRecord record = MakeRecord(4, 2, 6);
  const FreshDir dir("appended_csvs");
  const std::string errors = (dir / "errors.csv").string();
  const std::string history = (dir / "history.csv").string();
  RunRecord so_far = record;
  for (size_t j = 0; j < record.repetitions.size(); ++j) {
    AppendRepetitionCsvs(record.repetitions[j], record.sample_time, errors, history);
    so_far.repetitions.assign(record.repetitions.begin(), record.repetitions.begin() + j + 1);
    EXPECT_EQ(ReadFileIfExists(errors).value(), ErrorsCsv(so_far)) << "after rep " << j + 1;
    EXPECT_EQ(ReadFileIfExists(history).value(), HistoryCsv(so_far)) << "after rep " << j + 1;
  }
  SyncFiles({errors, history});
  EXPECT_THROW(SyncFiles({(dir / "missing.csv").string()}), std::runtime_error);
  // A report of wrong sample counts appends nothing to either file.
  std::vector<AxisRepetitionReport> bad = record.repetitions[0];
  bad[1].output.conservativeResize(3);
  EXPECT_THROW(AppendRepetitionCsvs(bad, record.sample_time, errors, history),
               std::invalid_argument);
  EXPECT_EQ(ReadFileIfExists(errors).value(), ErrorsCsv(record));
}

// A CSV is replaced whole or not at all: a failed write keeps the previous run's file.
TEST(RunRecordTest, AFailedHistoryKeepsThePreviousFile) {
  const FreshDir dir("kept_history");
  const fs::path path = dir / "history.csv";
  WriteHistoryCsv(MakeRecord(1, 1, 4), path.string());
  const std::vector<std::string> before = Lines(path);
  RunRecord bad = MakeRecord(2, 1, 4);
  bad.repetitions[0][0].output.conservativeResize(3);  // fails before any row is complete
  EXPECT_THROW(WriteHistoryCsv(bad, path.string()), std::invalid_argument);
  EXPECT_EQ(Lines(path), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(RunRecordTest, CsvToAnUnwritablePathThrowsNamingIt) {
  const RunRecord record = MakeRecord(1, 1, 4);
  const std::string path = "/nonexistent_dir_for_dlc_test/errors.csv";
  try {
    WriteErrorsCsv(record, path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(RunRecordTest, PlotsArePngFilesPerAxisAndPerRepetition) {
  const RunRecord record = MakeRecord(12, 2, 8);
  const FreshDir dir("plots");
  // Repetitions out of range (0, 99) and duplicates are left out, not an error.
  const std::vector<std::string> written =
      WritePlots(record, {1, 2, 5, 5, 12, 0, 99}, dir.string(), "it's a test");
  const std::vector<std::string> expected = {(dir / "error_history_axis0.png").string(),
                                             (dir / "error_history_axis1.png").string(),
                                             (dir / "error_per_repetition.png").string()};
  EXPECT_EQ(written, expected);
  for (const std::string& png : expected) {
    EXPECT_TRUE(IsPng(png)) << png;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
  }
  // The error-history data holds t and one column per chosen repetition: 1, 2, 5, 12.
  const std::vector<std::string> data = Lines(dir / "error_history_axis1.dat");
  ASSERT_EQ(data.size(), 1u + 9);
  EXPECT_EQ(data[0], "# t rep1 rep2 rep5 rep12");
  std::stringstream last(data.back());
  double t, e1, e2, e5, e12;
  last >> t >> e1 >> e2 >> e5 >> e12;
  const AxisRepetitionReport& rep5 = record.repetitions[4][1];
  EXPECT_EQ(t, 8 * record.sample_time);
  EXPECT_EQ(e5, rep5.desired(8) - rep5.output(8));
}

// Values a lossy or hand-rolled formatter gets wrong: no exact decimal, the extremes of the
// range, denormals, a negative zero.
const std::vector<double> kHardValues = {0.1,     1.0 / 3.0, 0.30000000000000004, 1e-300,
                                         -0.0,    5e-324,    DBL_MIN / 3,         DBL_MIN,
                                         DBL_MAX, -2.0 / 3, 123456789.0123,       1e22,
                                         0.0};

TEST(RunRecordTest, CsvNumbersParseBackBitForBit) {
  RunRecord record = MakeRecord(1, 1, static_cast<int>(kHardValues.size()));
  record.sample_time = 0.1;  // k * 0.1 is 0.30000000000000004 at k = 3
  AxisRepetitionReport& report = record.repetitions[0][0];
  for (size_t i = 0; i < kHardValues.size(); ++i) {
    report.desired(i) = kHardValues[i];
    report.output(i) = kHardValues[kHardValues.size() - 1 - i];
    report.input(i) = -kHardValues[i];
  }
  report.max_abs_error = 5e-324;
  report.rms_error = -0.0;
  const FreshDir dir("bit_for_bit");
  WriteErrorsCsv(record, (dir / "errors.csv").string());
  WriteHistoryCsv(record, (dir / "history.csv").string());

  const std::vector<std::string> errors = Lines(dir / "errors.csv");
  ASSERT_EQ(errors.size(), 2u);
  const std::vector<std::string> e = Fields(errors[1]);
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(Bits(Parse(e[2])), Bits(report.max_abs_error)) << e[2];
  EXPECT_EQ(Bits(Parse(e[3])), Bits(report.rms_error)) << e[3];

  const std::vector<std::string> history = Lines(dir / "history.csv");
  ASSERT_EQ(history.size(), 1u + report.desired.size());
  for (int k = 0; k < report.desired.size(); ++k) {
    const std::vector<std::string> f = Fields(history[1 + k]);
    ASSERT_EQ(f.size(), 9u) << history[1 + k];
    EXPECT_EQ(Bits(Parse(f[3])), Bits(k * record.sample_time)) << f[3];
    EXPECT_EQ(Bits(Parse(f[4])), Bits(report.desired(k))) << f[4];
    EXPECT_EQ(Bits(Parse(f[5])), Bits(report.output(k))) << f[5];
    EXPECT_EQ(Bits(Parse(f[6])), Bits(report.desired(k) - report.output(k))) << f[6];
    if (k < report.input.size()) {
      EXPECT_EQ(Bits(Parse(f[7])), Bits(report.input(k))) << f[7];
    }
  }
  // Shortest, not 17 digits: 0.1 is written "0.1".
  EXPECT_EQ(Fields(history[1])[4], "0.1");
}

// A directory holding a `gnuplot` that logs each start to `count` and then runs `body`.
void WriteFakeGnuplot(const fs::path& dir, const std::string& body) {
  const fs::path fake = dir / "gnuplot";
  std::ofstream(fake) << "#!/bin/sh\necho started >> '" << (dir / "count").string() << "'\n"
                      << body << "\n";
  fs::permissions(fake, fs::perms::owner_all);
}

// Puts `dir` first on PATH for the life of the object.
class PathPrefix {
 public:
  explicit PathPrefix(const fs::path& dir) : saved_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", (dir.string() + ":" + saved_).c_str(), 1);
  }
  ~PathPrefix() { ::setenv("PATH", saved_.c_str(), 1); }
  const std::string& saved() const { return saved_; }

 private:
  std::string saved_;
};

TEST(RunRecordTest, OneGnuplotProcessDrawsEveryPlot) {
  const RunRecord record = MakeRecord(6, 3, 8);
  const FreshDir dir("one_gnuplot");
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  const fs::path out = dir / "out";
  PathPrefix prefix(bin);
  WriteFakeGnuplot(bin, "PATH='" + prefix.saved() + "' exec gnuplot \"$@\"");
  const std::vector<std::string> written = WritePlots(record, {}, out.string(), "one process");

  const std::vector<std::string> expected = {(out / "error_history_axis0.png").string(),
                                             (out / "error_history_axis1.png").string(),
                                             (out / "error_history_axis2.png").string(),
                                             (out / "error_per_repetition.png").string()};
  EXPECT_EQ(written, expected);
  for (const std::string& png : expected) {
    EXPECT_TRUE(IsPng(png)) << png;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
  }
  EXPECT_EQ(Lines(bin / "count").size(), 1u) << "gnuplot started more than once";
  // One script, one `set output` per PNG, in the order returned.
  std::vector<std::string> scripts, outputs;
  for (const fs::directory_entry& entry : fs::directory_iterator(out)) {
    if (entry.path().extension() == ".gp") scripts.push_back(entry.path().filename());
  }
  EXPECT_EQ(scripts, std::vector<std::string>{"plots.gp"});
  for (const std::string& line : Lines(out / "plots.gp")) {
    if (line.rfind("set output '", 0) == 0) outputs.push_back(line.substr(12, line.size() - 13));
  }
  EXPECT_EQ(outputs, expected);
  EXPECT_FALSE(fs::exists(out / "plots.log")) << "gnuplot said nothing: no log is left";
}

TEST(RunRecordTest, FailingGnuplotIsOneLineNamingTheScriptAndTheWayOut) {
  const RunRecord record = MakeRecord(2, 1, 4);
  const FreshDir dir("gnuplot_fails");
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  PathPrefix prefix(bin);
  WriteFakeGnuplot(bin, "echo 'warning: something' >&2\necho '\"plots.gp\" line 9: bad' >&2\n"
                        "echo >&2\nexit 1");
  const fs::path out = dir / "out";
  try {
    WritePlots(record, {1}, out.string(), "t");
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "gnuplot failed on " + (out / "plots.gp").string() + " (see " +
                  (out / "plots.log").string() +
                  "): \"plots.gp\" line 9: bad; --no-plots leaves the plots out");
  }
}

TEST(RunRecordTest, PlotsWithoutGnuplotSayHowToInstallIt) {
  const RunRecord record = MakeRecord(2, 1, 4);
  const FreshDir dir("no_gnuplot");
  const std::string saved_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", dir.c_str(), 1);  // a directory without gnuplot
  try {
    WritePlots(record, {1}, dir.string(), "t");
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "gnuplot not found: apt-get install gnuplot-nox");
  }
  ::setenv("PATH", saved_path.c_str(), 1);
}

TEST(RunRecordTest, FailingGnuplotScriptThrows) {
  const FreshDir dir("bad_script");
  const fs::path script = dir / "bad.gp";
  std::ofstream(script) << "this is not gnuplot\n";
  EXPECT_THROW(RunGnuplot(script.string(), (dir / "bad.log").string()), std::runtime_error);
}

TEST(RunRecordTest, GnuplotQuotedDoublesQuotes) {
  EXPECT_EQ(GnuplotQuoted("it's"), "'it''s'");
}

TEST(RunRecordTest, ProgressLineNamesRepetitionAndEachAxisError) {
  std::vector<AxisRepetitionReport> reports(2);
  reports[0].rep = reports[1].rep = 3;
  reports[0].axis = 0;
  reports[1].axis = 1;
  reports[0].max_abs_error = 1.234e-2;
  reports[1].max_abs_error = 5.678e-3;
  EXPECT_EQ(ProgressLine(reports, 51), "rep  3/51  axis0 max|e| 1.234e-02  axis1 max|e| 5.678e-03");
  reports[0].rep = reports[1].rep = 51;
  EXPECT_EQ(ProgressLine(reports, 51).substr(0, 10), "rep 51/51 ");
}

}  // namespace
}  // namespace dlc
