// Runs compared by their error per repetition (`dlc plot RUN...`): one plot per axis, a max|e|
// and an rms panel, one line per run; runs that cannot be compared are refused naming them.

#include "dlc/records/run_comparison.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/records/run_record_reader.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;
using test::Count;
using test::FreshDir;
using test::IsSvg;
using test::Text;

// A run of `repetitions` whose max|e| is `max_scale`·2^-rep and rms `rms_scale`·2^-rep on every
// axis: the two panels' decades tell which quantity each draws.
ComparedRun MakeRun(const std::string& name, int repetitions, double max_scale, double rms_scale) {
  ComparedRun run{name, {}};
  run.record.num_axes = 2;
  run.record.axis_labels = {{"r", "m"}, {"θ", "rad"}};
  for (int rep = 1; rep <= repetitions; ++rep) {
    std::vector<AxisRepetitionReport> reports(2);
    for (int axis = 0; axis < 2; ++axis) {
      reports[axis].rep = rep;
      reports[axis].axis = axis;
      reports[axis].max_abs_error = max_scale * std::pow(0.5, rep);
      reports[axis].rms_error = rms_scale * std::pow(0.5, rep);
    }
    run.record.repetitions.push_back(reports);
  }
  return run;
}

TEST(RunComparisonTest, OnePlotPerAxisWithAMaxAndAnRmsPanelAndALinePerRun) {
  const FreshDir dir("compare");
  const std::vector<ComparedRun> runs = {MakeRun("first", 8, 1e3, 1e-5),
                                         MakeRun("second", 5, 1e3, 1e-5),
                                         MakeRun("third", 8, 1e3, 1e-5)};
  const std::vector<std::string> written =
      WriteComparisonPlots(runs, (dir / "plots").string(), "noise");
  ASSERT_EQ(written.size(), 2u);
  for (int axis = 0; axis < 2; ++axis) {
    const fs::path plot = dir / "plots" / ("error_per_repetition_axis" + std::to_string(axis) + ".svg");
    EXPECT_EQ(written[axis], plot.string());
    ASSERT_TRUE(IsSvg(plot)) << plot;
    const std::string svg = Text(plot);
    const char* unit = axis == 0 ? "m" : "rad";
    const size_t max_label = svg.find(std::string(">max_k |e(k)| [") + unit + "]</text>");
    const size_t rms_label = svg.find(std::string(">rms_k e(k) [") + unit + "]</text>");
    ASSERT_NE(max_label, std::string::npos);
    ASSERT_NE(rms_label, std::string::npos);
    EXPECT_NE(svg.find(axis == 0 ? ">noise - axis 0 r: error per repetition</text>"
                                 : ">noise - axis 1 θ: error per repetition</text>"),
              std::string::npos);
    EXPECT_EQ(Count(svg, "fill=\"none\" stroke=\"black\""), 2u) << "two frames";
    EXPECT_EQ(Count(svg, "<polyline "), 6u) << "a line per run in each panel";
    for (const char* name : {">first<", ">second<", ">third<"}) EXPECT_EQ(Count(svg, name), 2u);
    EXPECT_EQ(Count(svg, ">repetition</text>"), 1u) << "one x label, below";
    // Each panel's ticks come before its y label, the panels top to bottom: max|e| (from
    // 1e3·2^-8 to 500) spans 10^0..10^3, rms (1e-5·2^-8 to 5e-6) 10^-8..10^-5, so each
    // quantity's decades show in its own panel only.
    ASSERT_LT(max_label, rms_label) << "max|e| above rms";
    const std::string max_panel = svg.substr(0, max_label);
    const std::string rms_panel = svg.substr(max_label, rms_label - max_label);
    EXPECT_NE(max_panel.find("font-size=\"9\">2</tspan>"), std::string::npos);
    EXPECT_EQ(max_panel.find("font-size=\"9\">-6</tspan>"), std::string::npos);
    EXPECT_NE(rms_panel.find("font-size=\"9\">-6</tspan>"), std::string::npos);
    EXPECT_EQ(rms_panel.find("font-size=\"9\">2</tspan>"), std::string::npos);
  }
}

TEST(RunComparisonTest, ReadsRunsWithoutHistories) {
  const FreshDir dir("compare_read");
  const ComparedRun run = MakeRun("r", 3, 2.0 / 3.0, 1.0 / 7.0);
  WriteErrorsCsv(run.record, (dir / "errors.csv").string());
  WriteAxesCsv(run.record.axis_labels, 2, (dir / kAxesCsvName).string());
  const RunRecord read = ReadRunErrors(dir.string());  // no history.csv in the folder
  ASSERT_EQ(read.repetitions.size(), 3u);
  EXPECT_EQ(read.num_axes, 2);
  EXPECT_EQ(read.axis_labels, run.record.axis_labels);
  for (int rep = 0; rep < 3; ++rep) {
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_EQ(read.repetitions[rep][axis].max_abs_error,
                run.record.repetitions[rep][axis].max_abs_error);
      EXPECT_EQ(read.repetitions[rep][axis].rms_error, run.record.repetitions[rep][axis].rms_error);
    }
  }
  EXPECT_THROW(ReadRunRecord(dir.string(), {1}), std::runtime_error) << "it needs history.csv";
}

// What cannot be compared is refused before anything is written, naming the runs.
TEST(RunComparisonTest, RunsThatCannotBeComparedAreRefusedNamingThem) {
  const FreshDir dir("compare_refused");
  const fs::path plots = dir / "plots";
  auto refusal = [&plots](const std::vector<ComparedRun>& runs) {
    try {
      WriteComparisonPlots(runs, plots.string(), "t");
    } catch (const std::invalid_argument& refused) {
      return std::string(refused.what());
    }
    return std::string("not refused");
  };
  EXPECT_EQ(refusal({MakeRun("only", 3, 1, 1)}), "a comparison needs at least two runs, got 1");
  EXPECT_EQ(refusal({MakeRun("a", 3, 1, 1), MakeRun("a", 4, 1, 1)}),
            "two runs are named a: their lines could not be told apart");
  ComparedRun three_axes = MakeRun("b", 3, 1, 1);
  three_axes.record.num_axes = 3;
  for (auto& reports : three_axes.record.repetitions) reports.push_back(reports.back());
  EXPECT_EQ(refusal({MakeRun("a", 3, 1, 1), three_axes}),
            "run b has 3 axes, run a 2: only runs of the same axes can be compared");
  ComparedRun other_unit = MakeRun("b", 3, 1, 1);
  other_unit.record.axis_labels[1].unit = "deg";
  EXPECT_EQ(refusal({MakeRun("a", 3, 1, 1), other_unit}),
            "axis 1 is θ [deg] in run b but θ [rad] in run a: only runs of the same axes can be "
            "compared");
  ComparedRun empty{"b", {}};
  empty.record.num_axes = 2;
  empty.record.axis_labels = {{"r", "m"}, {"θ", "rad"}};
  EXPECT_EQ(refusal({MakeRun("a", 3, 1, 1), empty}), "run b has no repetitions to compare");
  EXPECT_FALSE(fs::exists(plots)) << "nothing written";
}

}  // namespace
}  // namespace dlc
