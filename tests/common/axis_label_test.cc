// Per-axis names and units (axes.<i>.name, axes.<i>.unit): the shipped plants' defaults, the
// one-line errors of bad ones, and their way from a scenario to the coordinator's file
// (dlc split) and to a run's folder (axes.csv), where `dlc plot` reads them back.
#include "dlc/common/axis_label.h"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/study/study.h"
#include "dlc/records/run_record.h"
#include "dlc/records/run_record_reader.h"
#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using test::FreshDir;

const std::string kScenarios = std::string(DLC_SOURCE_DIR) + "/scenarios/";

std::vector<AxisLabel> LabelsOf(const std::string& file, const std::vector<std::string>& set = {}) {
  return LoadScenario(kScenarios + file, set).axis_labels();
}

std::string ErrorOf(const std::vector<std::string>& set) {
  try {
    LoadScenario(kScenarios + "example2.yaml", set);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(AxisLabelTest, TheShippedPlantsNameTheirAxesAndUnits) {
  // Example 2, the polar robot: r in m and θ in rad; velocities in m/s and rad/s.
  EXPECT_EQ(LabelsOf("example2.yaml"), (std::vector<AxisLabel>{{"r", "m"}, {"θ", "rad"}}));
  EXPECT_EQ(LabelsOf("example2.yaml", {"learning.output=velocity"}),
            (std::vector<AxisLabel>{{"dr/dt", "m/s"}, {"dθ/dt", "rad/s"}}));
  // Example 1 and the chains (coupled LTI): the outputs y_i, of no unit.
  EXPECT_EQ(LabelsOf("example1.yaml"), (std::vector<AxisLabel>{{"y0", ""}, {"y1", ""}}));
  EXPECT_EQ(LabelsOf("three_axis_chain.yaml"),
            (std::vector<AxisLabel>{{"y0", ""}, {"y1", ""}, {"y2", ""}}));
}

TEST(AxisLabelTest, TheKeysOverrideTheDefaults) {
  EXPECT_EQ(LabelsOf("example1.yaml", {"axes.0.name=x", "axes.0.unit=mm", "axes.1.unit=V"}),
            (std::vector<AxisLabel>{{"x", "mm"}, {"y1", "V"}}));
  EXPECT_EQ(LabelsOf("example2.yaml", {"axes.1.unit=\"\"", "axes.1.name=angle"}),
            (std::vector<AxisLabel>{{"r", "m"}, {"angle", ""}}))
      << "an empty unit is no unit";
}

TEST(AxisLabelTest, BadNamesAndUnitsAreOneLineNamingTheKey) {
  const std::string path = kScenarios + "example2.yaml";
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"axes.0.name=\"\""}, {": axes.0.name: is empty", "name: r"}},
      {{"axes.1.unit=\"a,b\""}, {": axes.1.unit: holds ','", "unit: m"}},
      {{"axes.0.name=\"r\\nx\""}, {": axes.0.name: holds a control character", "'r?x'"}},
      {{"axes.0.unit=\"[m]\""}, {": axes.0.unit: holds a bracket"}},
      {{"axes.0.name=\" r\""}, {": axes.0.name: begins or ends with a space"}},
      {{"axes.0.name=abcdefghijklmnopqrstuvwxyz"}, {": axes.0.name: is 26 bytes long; at most 24"}},
      {{"axes.0.name=[r]"}, {": axes.0.name: expected a name, got a list"}},
  };
  for (const auto& [set, fragments] : cases) {
    const std::string error = ErrorOf(set);
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "not one line: " << error;
    for (const std::string& fragment : fragments) {
      EXPECT_NE(error.find(fragment), std::string::npos) << "lacks '" << fragment << "': " << error;
    }
  }
}

TEST(AxisLabelTest, TheCoordinatorsFileCarriesTheLabels) {
  const FreshDir dir("labels_split");
  const std::string scenario = kScenarios + "example2.yaml";
  const std::vector<std::string> set = {"axes.0.unit=mm"};
  const Scenario resolved = PrepareStudy(LoadScenario(scenario, set)).scenario;
  const SplitFiles files = WriteSplit(scenario, set, resolved, dir.string());
  EXPECT_EQ(LoadCoordinatorConfig(files.coordinator).axis_labels,
            (std::vector<AxisLabel>{{"r", "mm"}, {"θ", "rad"}}));
  EXPECT_EQ(CoordinatorConfigOf(resolved, "t").axis_labels, resolved.axis_labels());

  // One {name, unit} per axis, checked like a scenario's.
  std::ofstream(dir / "short.yaml") << "role: coordinator\naxes: 2\naxis_labels: [{name: r}]\n";
  std::ofstream(dir / "bad.yaml")
      << "role: coordinator\naxes: 1\naxis_labels: [{name: r, unit: \"m,s\"}]\n";
  for (const auto& [file, fragment] :
       {std::pair{"short.yaml", ": axis_labels: has 1 items but axes is 2"},
        std::pair{"bad.yaml", ": axis_labels.0.unit: holds ','"}}) {
    try {
      LoadCoordinatorConfig((dir / file).string());
      ADD_FAILURE() << file << " loaded";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  // A file written before the labels: every axis generic.
  std::ofstream(dir / "old.yaml") << "role: coordinator\naxes: 2\n";
  EXPECT_TRUE(LoadCoordinatorConfig((dir / "old.yaml").string()).axis_labels.empty());
  EXPECT_EQ(LabelOf({}, 1), (AxisLabel{"y1", ""}));
}

TEST(AxisLabelTest, ARunsFolderKeepsTheLabelsForDlcPlot) {
  const FreshDir dir("labels_folder");
  Scenario scenario = LoadScenario(kScenarios + "example2.yaml", {"repetitions=2"});
  const RunRecord record = RunInProcessStudy(scenario);
  EXPECT_EQ(record.axis_labels, scenario.axis_labels());
  WriteErrorsCsv(record, (dir / "errors.csv").string());
  WriteHistoryCsv(record, (dir / "history.csv").string());
  EXPECT_EQ(ReadRunRecord(dir.string(), {1}).axis_labels, std::vector<AxisLabel>{})
      << "no axes.csv: no labels (generic)";
  WriteAxesCsv(record.axis_labels, record.num_axes, (dir / kAxesCsvName).string());
  EXPECT_EQ(test::Lines(dir / kAxesCsvName),
            (std::vector<std::string>{"axis,name,unit", "0,r,m", "1,θ,rad"}));
  EXPECT_EQ(ReadRunRecord(dir.string(), {1}).axis_labels, scenario.axis_labels());

  // A hand-broken axes.csv names the file and the line.
  std::ofstream(dir / kAxesCsvName) << "axis,name,unit\n0,r,m\n2,θ,rad\n";
  try {
    ReadRunRecord(dir.string(), {1});
    ADD_FAILURE() << "read a broken axes.csv";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("axes.csv line 3: axis 2 where axis 1 was due"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dlc
