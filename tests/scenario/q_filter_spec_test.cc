// axes.<i>.q_filter: read from a scenario and from an agent's file of dlc split, and every bad
// value refused in one line naming the key and the allowed range.
#include "dlc/scenario/q_filter_spec.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dlc/scenario/process_config.h"
#include "dlc/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";

std::string ErrorOf(const std::vector<std::string>& overrides) {
  try {
    LoadScenario(kExample1, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded without error";
  return "";
}

TEST(QFilterSpec, ButterworthAndTapsAreRead) {
  const Scenario s = LoadScenario(
      kExample1, {"axes.0.q_filter.order=3", "axes.0.q_filter.cutoff=0.25",
                  "axes.1.q_filter={taps: [0.25, 0.5, 0.25]}"});
  ASSERT_TRUE(s.axes[0].q_filter && s.axes[1].q_filter);
  EXPECT_EQ(s.axes[0].q_filter->order, 3);
  EXPECT_EQ(s.axes[0].q_filter->cutoff, 0.25);
  EXPECT_EQ(s.axes[0].q_filter->Filter().b, ButterworthLowPass(3, 0.25).b);
  EXPECT_EQ(s.axes[1].q_filter->taps, Eigen::Vector3d(0.25, 0.5, 0.25));
  EXPECT_EQ(s.axes[1].q_filter->min_steps(), 10);
  EXPECT_FALSE(LoadScenario(kExample1).axes[0].q_filter);
}

TEST(QFilterSpec, BadValuesAreRefusedInOneLineNamingTheKeyAndTheRange) {
  const struct {
    std::vector<std::string> overrides;
    std::string key, range;
  } cases[] = {
      {{"axes.0.q_filter={order: 0, cutoff: 0.2}"}, "axes.0.q_filter.order", "must be 1..10"},
      {{"axes.0.q_filter={order: 11, cutoff: 0.2}"}, "axes.0.q_filter.order", "must be 1..10"},
      {{"axes.0.q_filter={order: 1.5, cutoff: 0.2}"}, "axes.0.q_filter.order", "integer"},
      {{"axes.0.q_filter={order: 2, cutoff: 0}"}, "axes.0.q_filter.cutoff", "0 < cutoff < 1"},
      {{"axes.0.q_filter={order: 2, cutoff: 1}"}, "axes.0.q_filter.cutoff", "0 < cutoff < 1"},
      {{"axes.1.q_filter={order: 2, cutoff: -0.3}"}, "axes.1.q_filter.cutoff", "0 < cutoff < 1"},
      {{"axes.0.q_filter={order: 2, cutoff: .nan}"}, "axes.0.q_filter.cutoff", "finite"},
      {{"axes.0.q_filter={order: 2}"}, "axes.0.q_filter.cutoff", "{order: 2, cutoff: 0.2}"},
      {{"axes.0.q_filter={cutoff: 0.2}"}, "axes.0.q_filter.order", "{order: 2, cutoff: 0.2}"},
      {{"axes.0.q_filter={taps: []}"}, "axes.0.q_filter.taps", "non-empty list of finite"},
      {{"axes.0.q_filter={taps: 0.5}"}, "axes.0.q_filter.taps", "non-empty list of finite"},
      {{"axes.0.q_filter={taps: [0.5, .inf]}"}, "axes.0.q_filter.taps.1", "finite"},
      {{"axes.0.q_filter={taps: [0.5], order: 2}"}, "axes.0.q_filter.order", "give one of them"},
      {{"axes.0.q_filter={taps: [0.5], width: 2}"}, "axes.0.q_filter.width", "order, cutoff, taps"},
      {{"axes.0.q_filter=lowpass"}, "axes.0.q_filter", "map"},
      // Order 1 needs p >= 3 · 2 + 1 = 7: p = 5 here.
      {{"duration=0.1", "axes.0.q_filter={order: 1, cutoff: 0.2}"}, "axes.0.q_filter",
       "p = 5, needs p >= 7"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.overrides.back());
    const std::string message = ErrorOf(c.overrides);
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(": " + c.key + ":"), std::string::npos) << message;
    EXPECT_NE(message.find(c.range), std::string::npos) << message;
  }
  // 17 taps need p >= 3 · 17 + 1 = 52 > 50.
  std::string taps = "1";
  for (int i = 1; i < 17; ++i) taps += ", 1";
  const std::string message = ErrorOf({"axes.0.q_filter={taps: [" + taps + "]}"});
  EXPECT_NE(message.find("axes.0.q_filter: FIR 17 taps"), std::string::npos) << message;
  EXPECT_NE(message.find("p = 50, needs p >= 52"), std::string::npos) << message;
}

TEST(QFilterSpec, TheAgentsFileOfASplitCarriesItsAxisFilter) {
  const test::FreshDir dir("q_filter_split");
  const std::vector<std::string> overrides = {"axes.1.q_filter={order: 2, cutoff: 0.3}"};
  const Scenario scenario = LoadScenario(kExample1, overrides);
  const SplitFiles files = WriteSplit(kExample1, overrides, scenario, dir.string());
  const AxisConfig axis0 = LoadAxisConfig(files.axes[0]);
  const AxisConfig axis1 = LoadAxisConfig(files.axes[1]);
  EXPECT_FALSE(axis0.spec.q_filter);
  ASSERT_TRUE(axis1.spec.q_filter);
  EXPECT_EQ(axis1.spec.q_filter->order, 2);
  EXPECT_EQ(axis1.spec.q_filter->cutoff, 0.3);
}

}  // namespace
}  // namespace dlc
