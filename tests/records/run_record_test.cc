// The run record's files: CSVs that round-trip every double, PNG plots, progress lines.

#include "dlc/records/run_record.h"
#include "dlc/records/run_record_reader.h"
#include "dlc/storage/durable_file.h"
#include "dlc/plot/figure_file.h"


#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/records/history_rows.h"
#include "tests/support/standard_number_text.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;
using test::Bits;
using test::Count;
using test::Fields;
using test::FreshDir;
using test::IsPng;
using test::IsSvg;
using test::Lines;
using test::Text;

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
  HistoryRowWriter rows(record.sample_time);
  for (size_t j = 0; j < record.repetitions.size(); ++j) {
    AppendRepetitionCsvs(record.repetitions[j], rows, errors, history);
    so_far.repetitions.assign(record.repetitions.begin(), record.repetitions.begin() + j + 1);
    EXPECT_EQ(ReadFileIfExists(errors).value(), ErrorsCsv(so_far)) << "after rep " << j + 1;
    EXPECT_EQ(ReadFileIfExists(history).value(), HistoryCsv(so_far)) << "after rep " << j + 1;
  }
  SyncFiles({errors, history});
  EXPECT_THROW(SyncFiles({(dir / "missing.csv").string()}), std::runtime_error);
  // A report of wrong sample counts appends nothing to either file.
  std::vector<AxisRepetitionReport> bad = record.repetitions[0];
  bad[1].output.conservativeResize(3);
  EXPECT_THROW(AppendRepetitionCsvs(bad, rows, errors, history),
               std::invalid_argument);
  EXPECT_EQ(ReadFileIfExists(errors).value(), ErrorsCsv(record));
}

// history.csv as its header line documents it, every number formatted by the standard library:
// the text HistoryCsv must write, whatever it formats once and reuses.
std::string ExpectedHistoryCsv(const RunRecord& record) {
  std::string text = kHistoryCsvHeader;
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    for (const AxisRepetitionReport& r : reports) {
      const int p = static_cast<int>(r.input.size());
      for (int k = 0; k <= p; ++k) {
        text += std::to_string(r.rep) + "," + std::to_string(r.axis) + "," + std::to_string(k) +
                "," + test::StandardShortest(k * record.sample_time) + "," +
                test::StandardShortest(r.desired(k)) + "," + test::StandardShortest(r.output(k)) +
                "," + test::StandardShortest(r.desired(k) - r.output(k)) + ",";
        if (k < p) {
          text += test::StandardShortest(r.input(k)) + "," +
                  std::to_string(r.held.empty() ? 0 : r.held[k]);
        } else {
          text += ",";
        }
        text += "\n";
      }
    }
  }
  return text;
}

// The time column and each axis's y* are formatted once and reused while their bits stay
// (HistoryRowWriter): the rows are the numbers formatted anew, also when y* changes by a sign
// (-0.0) or an ulp, or p does, and appended repetition by repetition.
TEST(RunRecordTest, HistoryRowsReusedFromRepetitionToRepetitionAreTheNumbersFormattedAnew) {
  RunRecord record = MakeRecord(6, 2, 7);  // y* alike in every repetition
  record.repetitions[2][0].desired(0) = -0.0;
  record.repetitions[3][1].desired(7) = std::nextafter(record.repetitions[3][1].desired(7), 9.0);
  for (AxisRepetitionReport& r : record.repetitions[4]) {  // another p
    r.desired.conservativeResize(5);
    r.output.conservativeResize(5);
    r.input.conservativeResize(4);
    if (!r.held.empty()) r.held.resize(4);
  }
  const std::string expected = ExpectedHistoryCsv(record);
  EXPECT_EQ(HistoryCsv(record), expected);

  const FreshDir dir("reused_history_rows");
  const std::string errors = (dir / "errors.csv").string();
  const std::string history = (dir / "history.csv").string();
  HistoryRowWriter rows(record.sample_time);
  for (const std::vector<AxisRepetitionReport>& reports : record.repetitions) {
    AppendRepetitionCsvs(reports, rows, errors, history);
  }
  EXPECT_EQ(ReadFileIfExists(history).value(), expected);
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

TEST(RunRecordTest, PlotsAreSvgFilesPerAxisAndPerRepetition) {
  const RunRecord record = MakeRecord(12, 2, 8);
  const FreshDir dir("plots");
  // Repetitions out of range (0, 99) and duplicates are left out, not an error.
  const std::vector<std::string> written =
      WritePlots(record, {1, 2, 5, 5, 12, 0, 99}, dir.string(), "it's <a> test");
  const std::vector<std::string> expected = {(dir / "error_history_axis0.svg").string(),
                                             (dir / "error_history_axis1.svg").string(),
                                             (dir / "error_per_repetition.svg").string()};
  EXPECT_EQ(written, expected);
  for (const std::string& svg : expected) EXPECT_TRUE(IsSvg(svg)) << svg;
  // One line per chosen repetition (1, 2, 5, 12), named in the legend in that order.
  const std::string history = Text(dir / "error_history_axis1.svg");
  EXPECT_EQ(Count(history, "<polyline "), 4u);
  size_t at = 0;
  for (const char* name : {">rep 1<", ">rep 2<", ">rep 5<", ">rep 12<"}) {
    at = history.find(name, at);
    EXPECT_NE(at, std::string::npos) << name << " missing or out of order";
  }
  EXPECT_NE(history.find("it&apos;s &lt;a&gt; test - axis 1: error e(k)"), std::string::npos)
      << "the title, escaped";
  // One line per axis over the 12 repetitions, each point marked.
  const std::string per_repetition = Text(dir / "error_per_repetition.svg");
  EXPECT_EQ(Count(per_repetition, "<polyline "), 2u);
  EXPECT_EQ(Count(per_repetition, "<circle "), 2u * 12 + 2);  // + the legend's two markers
}

TEST(RunRecordTest, PlotsNeedNoProgram) {
  const RunRecord record = MakeRecord(3, 3, 8);
  const FreshDir dir("no_program");
  const std::string saved_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", dir.c_str(), 1);  // a directory without any program
  const std::vector<std::string> written = WritePlots(record, {}, dir.string(), "in-process");
  ::setenv("PATH", saved_path.c_str(), 1);
  ASSERT_EQ(written.size(), 4u);
  for (const std::string& svg : written) EXPECT_TRUE(IsSvg(svg)) << svg;
}

// Puts `dir` first on PATH for the life of the object.
class PathPrefix {
 public:
  explicit PathPrefix(const fs::path& dir) : saved_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", (dir.string() + ":" + saved_).c_str(), 1);
  }
  ~PathPrefix() { ::setenv("PATH", saved_.c_str(), 1); }

 private:
  std::string saved_;
};

bool OnPath(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

TEST(RunRecordTest, PngPlotsAreTheSvgRasterizedByRsvgConvert) {
  if (!OnPath("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed (librsvg2-bin)";
  const RunRecord record = MakeRecord(4, 2, 8);
  const FreshDir dir("png");
  const std::vector<std::string> written =
      WritePlots(record, {1, 4}, dir.string(), "png", PlotFormat::kPng);
  ASSERT_EQ(written.size(), 3u);
  for (const std::string& png : written) {
    EXPECT_TRUE(IsPng(png)) << png;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().extension(), ".png") << "left behind: " << entry.path();
  }
}

// PNGs drawn into a run's folder (dlc plot --format png) leave its SVGs as they were.
TEST(RunRecordTest, PngPlotsLeaveTheSvgsBesideThem) {
  if (!OnPath("rsvg-convert")) GTEST_SKIP() << "rsvg-convert not installed (librsvg2-bin)";
  const RunRecord record = MakeRecord(4, 1, 8);
  const FreshDir dir("png_beside_svg");
  const std::vector<std::string> svgs = WritePlots(record, {1, 4}, dir.string(), "the run's");
  std::vector<std::string> before;
  for (const std::string& svg : svgs) before.push_back(Text(svg));
  const std::vector<std::string> pngs =
      WritePlots(record, {2}, dir.string(), "another title", PlotFormat::kPng);
  for (size_t i = 0; i < svgs.size(); ++i) {
    EXPECT_EQ(Text(svgs[i]), before[i]) << svgs[i] << " was changed";
    EXPECT_TRUE(IsPng(pngs[i])) << pngs[i];
  }
  EXPECT_FALSE(fs::exists(dir / "error_history_axis0.png.svg")) << "the PNG's drawing is removed";
}

// A plot is written whole and put in place by a rename (WriteFileAtomically): an earlier plot
// of that name is replaced, not overwritten in place, so a reader holding it (here: a hard link
// to it) keeps the old one whole and never sees half of the new one.
TEST(RunRecordTest, PlotsReplaceEarlierOnesAtomically) {
  const RunRecord record = MakeRecord(4, 1, 8);
  const FreshDir dir("plots_atomic");
  std::vector<PlotFormat> formats = {PlotFormat::kSvg};
  if (OnPath("rsvg-convert")) formats.push_back(PlotFormat::kPng);
  for (const PlotFormat format : formats) {
    const std::string extension = format == PlotFormat::kPng ? ".png" : ".svg";
    const fs::path plot = dir / ("error_per_repetition" + extension);
    const fs::path reader = dir / (format == PlotFormat::kPng ? "reader_png" : "reader_svg");
    std::ofstream(plot) << "an earlier plot";
    fs::create_hard_link(plot, reader);
    WritePlots(record, {1}, dir.string(), "t", format);
    EXPECT_EQ(Text(reader), "an earlier plot") << extension;
    EXPECT_NE(Text(plot), "an earlier plot") << extension;
    EXPECT_EQ(fs::hard_link_count(plot), 1u) << extension << ": a new file in place";
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(dir.path())) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".render."), std::string::npos) << "left behind: " << name;
    EXPECT_EQ(name.find(".png.svg"), std::string::npos) << "left behind: " << name;
  }
}

TEST(RunRecordTest, PngPlotsWithoutTheRendererSayHowToInstallIt) {
  const RunRecord record = MakeRecord(2, 1, 4);
  const FreshDir dir("no_renderer");
  const std::string saved_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", dir.c_str(), 1);  // a directory without rsvg-convert
  try {
    WritePlots(record, {1}, dir.string(), "t", PlotFormat::kPng);
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "rsvg-convert not found: apt-get install librsvg2-bin (or plots.format: svg)");
  }
  EXPECT_THROW(RequirePlotRenderer(PlotFormat::kPng), std::runtime_error) << "checked up front";
  RequirePlotRenderer(PlotFormat::kSvg);  // SVG needs no program
  ::setenv("PATH", saved_path.c_str(), 1);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "nothing drawn when nothing can be rendered";
}

TEST(RunRecordTest, AFailingRendererIsOneLineNamingTheFileAndWhatItSaid) {
  const RunRecord record = MakeRecord(2, 1, 4);
  const FreshDir dir("renderer_fails");
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "rsvg-convert") << "#!/bin/sh\necho 'cannot render: broken' >&2\nexit 1\n";
  fs::permissions(bin / "rsvg-convert", fs::perms::owner_all);
  PathPrefix prefix(bin);
  const fs::path out = dir / "out";
  try {
    WritePlots(record, {1}, out.string(), "t", PlotFormat::kPng);
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "rsvg-convert failed on " +
                                         (out / "error_history_axis0.png.svg").string() +
                                         ": cannot render: broken");
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(out)) {
    ADD_FAILURE() << "left behind after the renderer failed: " << entry.path();
  }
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

// --- Reading a run's folder back (dlc plot) --------------------------------------------------

void WriteRun(const RunRecord& record, const fs::path& dir) {
  WriteErrorsCsv(record, (dir / "errors.csv").string());
  WriteHistoryCsv(record, (dir / "history.csv").string());
}

void ExpectSameVector(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  ASSERT_EQ(got.size(), want.size());
  for (Eigen::Index k = 0; k < want.size(); ++k) EXPECT_EQ(Bits(got(k)), Bits(want(k))) << k;
}

TEST(RunRecordReaderTest, ReadsBackEveryNumberWrittenBitForBit) {
  const RunRecord record = MakeRecord(5, 2, 9);
  const FreshDir dir("read_back");
  WriteRun(record, dir);
  EXPECT_EQ(CountRepetitions(dir.string()), 5);
  const RunRecord read = ReadRunRecord(dir.string(), {2, 5, 9});  // 9: beyond the run
  EXPECT_EQ(Bits(read.sample_time), Bits(record.sample_time));
  EXPECT_EQ(read.num_axes, 2);
  ASSERT_EQ(read.repetitions.size(), 5u);
  for (int rep = 1; rep <= 5; ++rep) {
    for (int axis = 0; axis < 2; ++axis) {
      SCOPED_TRACE("rep " + std::to_string(rep) + " axis " + std::to_string(axis));
      const AxisRepetitionReport& got = read.repetitions[rep - 1][axis];
      const AxisRepetitionReport& want = record.repetitions[rep - 1][axis];
      EXPECT_EQ(got.rep, rep);
      EXPECT_EQ(got.axis, axis);
      EXPECT_EQ(Bits(got.max_abs_error), Bits(want.max_abs_error));
      EXPECT_EQ(Bits(got.rms_error), Bits(want.rms_error));
      if (rep == 2 || rep == 5) {
        ExpectSameVector(got.desired, want.desired);
        ExpectSameVector(got.output, want.output);
        ExpectSameVector(got.input, want.input);
        EXPECT_EQ(got.held, want.held);
      } else {
        EXPECT_EQ(got.desired.size(), 0) << "only the repetitions asked for are read whole";
      }
    }
  }
}

TEST(RunRecordReaderTest, PlotsFromTheReadRecordAreTheRecordsOwn) {
  const RunRecord record = MakeRecord(6, 2, 12);
  const FreshDir dir("replot");
  WriteRun(record, dir);
  const std::vector<int> chosen = {1, 3, 6};
  RunRecord labelled = record;
  labelled.axis_labels = {{"r", "m"}, {"θ", "rad"}};
  WriteAxesCsv(labelled.axis_labels, labelled.num_axes, (dir / kAxesCsvName).string());
  const std::vector<std::string> original =
      WritePlots(labelled, chosen, (dir / "original").string(), "same");
  const std::vector<std::string> again =
      WritePlots(ReadRunRecord(dir.string(), chosen), chosen, (dir / "again").string(), "same");
  ASSERT_EQ(original.size(), again.size());
  for (size_t i = 0; i < original.size(); ++i) {
    EXPECT_EQ(Text(original[i]), Text(again[i])) << again[i];
  }
}

// Each damage a folder can have, and the words its one-line error must hold.
TEST(RunRecordReaderTest, ADamagedFolderIsRefusedNamingTheFileAndTheLine) {
  const RunRecord record = MakeRecord(3, 2, 4);
  struct Case {
    const char* name;
    const char* file;  // the file damaged
    std::function<std::string(std::string)> damage;
    std::vector<std::string> fragments;
  };
  // Where line `n` (1-based) of `text` starts.
  const auto line_start = [](const std::string& text, int n) {
    size_t at = 0;
    for (int i = 1; i < n; ++i) at = text.find('\n', at) + 1;
    return at;
  };
  const auto drop_line = [line_start](int n) {
    return [line_start, n](std::string text) {
      const size_t at = line_start(text, n);
      return text.erase(at, text.find('\n', at) + 1 - at);
    };
  };
  // Field `field` (0-based) of line `n` (1-based) set to `value`.
  const auto set_field = [line_start](int n, int field, std::string value) {
    return [line_start, n, field, value](std::string text) {
      size_t at = line_start(text, n);
      for (int i = 0; i < field; ++i) at = text.find(',', at) + 1;
      return text.replace(at, text.find_first_of(",\n", at) - at, value);
    };
  };
  const auto replace = [](std::string from, std::string to) {
    return [from, to](std::string text) { return text.replace(text.find(from), from.size(), to); };
  };
  const std::vector<Case> cases = {
      {"missing history", "history.csv", nullptr, {"history.csv: not found", "--out folder"}},
      {"foreign header", "errors.csv", replace("rep,axis", "run,axis"),
       {"errors.csv line 1", "the header is not dlc's"}},
      {"an axis row lost", "errors.csv", drop_line(5),
       {"errors.csv line 5", "repetition 2 has 1 axes, the first has 2"}},
      {"counted from 0", "errors.csv", set_field(2, 0, "0"),
       {"errors.csv line 2", "rep 0 first: repetitions count from 1"}},
      {"a repetition skipped", "errors.csv", set_field(4, 0, "3"),
       {"errors.csv line 4", "rep 3 after rep 1"}},
      {"axes swapped", "errors.csv", replace("\n1,0,", "\n1,1,"),
       {"errors.csv line 2", "axis 1 where axis 0 was due"}},
      {"a sample lost", "history.csv", drop_line(4), {"history.csv line 4", "k 3 where", "k 2"}},
      {"cut short", "history.csv",
       [](std::string text) { return text.substr(0, text.rfind("3,1,0,")); },
       {"history.csv", "ends after 5 whole histories; errors.csv has 6"}},
      {"an error that is not y* - y", "history.csv", set_field(4, 6, "0.5"),
       {"history.csv line 4", "error is not y_desired - y"}},
      {"held on the last sample", "history.csv", set_field(6, 8, "0"),
       {"history.csv line 6", "held without an input"}},
      {"held inputs errors.csv does not count", "history.csv", set_field(3, 8, "1"),
       {"history.csv line 6", "holds 1 inputs, errors.csv says 0 missed"}},
      {"a number that is not", "errors.csv", replace("\n2,1,", "\n2,1,x"),
       {"errors.csv line 5", "max_abs_error"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const FreshDir dir("damaged");
    WriteRun(record, dir);
    const fs::path damaged = dir / c.file;
    if (c.damage) {
      const std::string text = c.damage(Text(damaged));
      std::ofstream(damaged, std::ios::trunc) << text;
    } else {
      fs::remove(damaged);
    }
    try {
      ReadRunRecord(dir.string(), {1, 2, 3});
      ADD_FAILURE() << "accepted";
    } catch (const std::runtime_error& e) {
      for (const std::string& fragment : c.fragments) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
            << "'" << fragment << "' not in: " << e.what();
      }
    }
  }
}

TEST(RunRecordTest, ProgressLineNamesRepetitionAndEachAxisError) {
  std::vector<AxisRepetitionReport> reports(2);
  reports[0].rep = reports[1].rep = 3;
  reports[0].axis = 0;
  reports[1].axis = 1;
  reports[0].max_abs_error = 1.234e-2;
  reports[1].max_abs_error = 5.678e-3;
  EXPECT_EQ(ProgressLine(reports, 51),
            "rep  3/51  axis0 y0 max|e| 1.234e-02  axis1 y1 max|e| 5.678e-03")
      << "no labels: the generic y<i>, no unit";
  EXPECT_EQ(ProgressLine(reports, 51, {{"r", "m"}, {"θ", "rad"}}),
            "rep  3/51  axis0 r max|e| 1.234e-02 m  axis1 θ max|e| 5.678e-03 rad");
  // Inputs that missed their deadline (held by the plant) are counted per axis.
  reports[1].held = {0, 1, 1, 0, 1};
  EXPECT_EQ(ProgressLine(reports, 51, {{"r", "m"}, {"θ", "rad"}}),
            "rep  3/51  axis0 r max|e| 1.234e-02 m  axis1 θ max|e| 5.678e-03 rad, 3 missed");
  reports[0].rep = reports[1].rep = 51;
  EXPECT_EQ(ProgressLine(reports, 51).substr(0, 10), "rep 51/51 ");
}

TEST(RunRecordTest, MissesAreWarnedOfOncePerRun) {
  std::vector<AxisRepetitionReport> reports(2);
  reports[1].axis = 1;
  MissWarning warning;
  reports[0].rep = reports[1].rep = 1;
  EXPECT_EQ(warning.Check(reports), "") << "no miss, no warning";
  reports[0].rep = reports[1].rep = 2;
  reports[0].held = {1, 0};
  reports[1].held = {1, 1};
  const std::string line = warning.Check(reports);
  EXPECT_EQ(line.rfind("warning: repetition 2: 3 inputs missed their deadline", 0), 0u) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_NE(line.find("protocol.mode=batch"), std::string::npos) << "names a fix: " << line;
  reports[0].rep = reports[1].rep = 3;
  EXPECT_EQ(warning.Check(reports), "") << "once";
}

// Each plot names its axis's output and unit; errors of different units share no axis.
TEST(RunRecordTest, PlotsShowEachAxisNameAndUnitAndOnePanelPerUnit) {
  RunRecord record = MakeRecord(4, 3, 6);
  record.axis_labels = {{"r", "m"}, {"θ", "rad"}, {"z", "m"}};
  const FreshDir dir("units");
  WritePlots(record, {1, 4}, dir.string(), "units");
  EXPECT_NE(Text(dir / "error_history_axis0.svg").find(">error r* − r [m]</text>"),
            std::string::npos);
  EXPECT_NE(Text(dir / "error_history_axis1.svg").find(">error θ* − θ [rad]</text>"),
            std::string::npos);
  const std::string per_repetition = Text(dir / "error_per_repetition.svg");
  EXPECT_EQ(Count(per_repetition, "fill=\"none\" stroke=\"black\""), 2u) << "two frames";
  const size_t metres = per_repetition.find(">max_k |e(k)| [m]</text>");
  const size_t radians = per_repetition.find(">max_k |e(k)| [rad]</text>");
  ASSERT_NE(metres, std::string::npos);
  ASSERT_NE(radians, std::string::npos);
  EXPECT_LT(metres, radians) << "the units in the order of the axes";
  // The m panel holds axes 0 and 2, the rad panel axis 1.
  const std::string m_panel = per_repetition.substr(0, radians);
  const std::string rad_panel = per_repetition.substr(radians);
  EXPECT_EQ(Count(m_panel, "<polyline "), 2u);
  EXPECT_NE(m_panel.find(">axis 0 r<"), std::string::npos);
  EXPECT_NE(m_panel.find(">axis 2 z<"), std::string::npos);
  EXPECT_EQ(Count(rad_panel, "<polyline "), 1u);
  EXPECT_NE(rad_panel.find(">axis 1 θ<"), std::string::npos);
  EXPECT_EQ(Count(per_repetition, ">repetition</text>"), 1u) << "one x label, below";

  // One unit (or none): one panel, the unit on its axis or none at all.
  record.axis_labels = {{"a", "V"}, {"b", "V"}, {"c", "V"}};
  WritePlots(record, {1}, dir.string(), "units");
  EXPECT_EQ(Count(Text(dir / "error_per_repetition.svg"), "fill=\"none\" stroke=\"black\""), 1u);
  EXPECT_NE(Text(dir / "error_per_repetition.svg").find(">max_k |e(k)| [V]</text>"),
            std::string::npos);
  record.axis_labels.clear();
  WritePlots(record, {1}, dir.string(), "units");
  EXPECT_NE(Text(dir / "error_per_repetition.svg").find(">max_k |e(k)|</text>"),
            std::string::npos);
  EXPECT_NE(Text(dir / "error_history_axis2.svg").find(">error y2* − y2</text>"),
            std::string::npos);
}

}  // namespace
}  // namespace dlc
