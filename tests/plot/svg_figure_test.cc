#include "dlc/plot/svg_figure.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/plot/axis_ticks.h"
#include "dlc/plot/column_extremes.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using test::FreshDir;

// --- Ticks ---------------------------------------------------------------------------------

// Whether `step` is 1, 2 or 5 times a power of ten.
bool IsNiceStep(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  for (double nice : {1.0, 2.0, 5.0, 10.0}) {
    if (std::abs(mantissa - nice) < 1e-9) return true;
  }
  return false;
}

// A random data range [lo, hi] of magnitude 10^±max_exponent, either sign, either end first.
struct RandomRanges {
  RandomRanges(unsigned seed, double max_exponent)
      : random(seed), exponent(-max_exponent, max_exponent), unit(-1.0, 1.0) {}
  std::pair<double, double> Next() {
    const double scale = std::pow(10.0, exponent(random));
    const double a = unit(random) * scale, b = unit(random) * scale;
    return {std::min(a, b), std::max(a, b)};
  }
  std::mt19937 random;
  std::uniform_real_distribution<double> exponent, unit;
};

TEST(AxisTicksTest, LinearTicksCoverTheDataInNiceSteps) {
  RandomRanges ranges(7, 12.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const auto [lo, hi] = ranges.Next();
    const AxisTicks ticks = LinearTicks(lo, hi, 6);
    ASSERT_LE(ticks.min, lo) << lo << " " << hi;
    ASSERT_GE(ticks.max, hi) << lo << " " << hi;
    ASSERT_TRUE(IsNiceStep(ticks.step)) << ticks.step;
    ASSERT_GE(ticks.values.size(), 3u) << lo << " " << hi;
    ASSERT_LE(ticks.values.size(), 13u) << lo << " " << hi;
    // Widened to whole steps: the ends are ticks, and no more than one step beyond the data.
    EXPECT_DOUBLE_EQ(ticks.values.front(), ticks.min);
    EXPECT_DOUBLE_EQ(ticks.values.back(), ticks.max);
    EXPECT_LT(lo - ticks.min, ticks.step * (1 + 1e-9));
    EXPECT_LT(ticks.max - hi, ticks.step * (1 + 1e-9));
    for (size_t i = 1; i < ticks.values.size(); ++i) {
      EXPECT_NEAR(ticks.values[i] - ticks.values[i - 1], ticks.step, ticks.step * 1e-9);
    }
  }
}

TEST(AxisTicksTest, ZeroIsExactlyATickWhenInRange) {
  const AxisTicks ticks = LinearTicks(-0.3, 0.7, 6);
  EXPECT_NE(std::find(ticks.values.begin(), ticks.values.end(), 0.0), ticks.values.end());
  EXPECT_EQ(ticks.step, 0.2);
}

TEST(AxisTicksTest, WithoutWideningTheRangeIsTheOneAsked) {
  const AxisTicks ticks = LinearTicks(0.5, 51.5, 6, /*widen=*/false);
  EXPECT_EQ(ticks.min, 0.5);
  EXPECT_EQ(ticks.max, 51.5);
  EXPECT_EQ(ticks.step, 10.0);
  EXPECT_EQ(ticks.values, (std::vector<double>{10, 20, 30, 40, 50}));
}

TEST(AxisTicksTest, ASingleValueGetsARangeAroundIt) {
  const AxisTicks zero = LinearTicks(0.0, 0.0, 6);
  EXPECT_LT(zero.min, 0.0);
  EXPECT_GT(zero.max, 0.0);
  const AxisTicks five = LinearTicks(5.0, 5.0, 6);
  EXPECT_LT(five.min, 5.0);
  EXPECT_GT(five.max, 5.0);
}

TEST(AxisTicksTest, LogTicksAreWholeDecadesCoveringTheData) {
  const AxisTicks ticks = LogTicks(1.7e-4, 0.23, 10);
  EXPECT_EQ(ticks.step, 1.0);
  ASSERT_EQ(ticks.values.size(), 5u);
  EXPECT_DOUBLE_EQ(ticks.min, 1e-4);
  EXPECT_DOUBLE_EQ(ticks.max, 1.0);
  for (size_t i = 0; i < ticks.values.size(); ++i) {
    EXPECT_DOUBLE_EQ(ticks.values[i], std::pow(10.0, -4.0 + i));
  }
  // 30 decades in at most 10 ticks: every 4th decade, still powers of ten covering the data.
  const AxisTicks wide = LogTicks(2e-25, 3e4, 10);
  EXPECT_LE(wide.values.size(), 10u);
  EXPECT_LE(wide.min, 2e-25);
  EXPECT_GE(wide.max, 3e4);
  for (double value : wide.values) {
    const double decade = std::log10(value);
    EXPECT_NEAR(decade, std::round(decade), 1e-9);
    EXPECT_EQ(static_cast<long>(std::lround(decade)) % static_cast<long>(wide.step), 0);
  }
}

TEST(AxisTicksTest, RangesAtTheEdgesOfDoublesGiveFiniteTicks) {
  // Adjacent doubles at 1e17: counting ticks by `i += 1` from lo / step would never end.
  const AxisTicks narrow = LinearTicks(1e17, 1e17 + 16, 6);
  EXPECT_LE(narrow.values.size(), 13u);
  EXPECT_LT(narrow.min, 1e17);
  EXPECT_GT(narrow.max, 1e17 + 16);
  for (const auto& [lo, hi] : {std::pair{-DBL_MAX, DBL_MAX}, std::pair{0.0, DBL_MAX},
                               std::pair{-DBL_MAX, -DBL_MAX / 3}, std::pair{5e-324, 1e-323}}) {
    const AxisTicks ticks = LinearTicks(lo, hi, 6);
    EXPECT_TRUE(std::isfinite(ticks.min) && std::isfinite(ticks.max)) << lo << " " << hi;
    EXPECT_LT(ticks.min, ticks.max) << lo << " " << hi;
    EXPECT_LE(ticks.values.size(), 13u) << lo << " " << hi;
  }
  const AxisTicks all = LogTicks(5e-324, DBL_MAX, 10);
  EXPECT_GT(all.min, 0.0);
  EXPECT_TRUE(std::isfinite(all.max));
  EXPECT_LE(all.values.size(), 10u);
}

// The range drawn holds every datum, up to the largest doubles: a diverging run's 1.6e307 is
// inside the axis, not above a range that stops at 1e296.
TEST(AxisTicksTest, ALogRangeAlwaysHoldsTheData) {
  std::vector<std::pair<double, double>> ranges = {
      {1e-3, 1.6e307}, {1.0, 1.7e308},   {1e-12, DBL_MAX}, {DBL_MAX, DBL_MAX}, {5e-324, 1e-300},
      {5e-324, 5e-324}, {1e-320, 1e-310}, {2e-25, 3e4},     {0.3, 0.3},        {9.99e307, 1e308}};
  std::mt19937 random(11);
  std::uniform_real_distribution<double> exponent(-323.0, 308.25);
  for (int i = 0; i < 2000; ++i) {
    const double a = std::pow(10.0, exponent(random)), b = std::pow(10.0, exponent(random));
    if (a > 0.0 && std::isfinite(a) && b > 0.0 && std::isfinite(b)) {
      ranges.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  for (const auto& [lo, hi] : ranges) {
    for (int max_ticks : {2, 5, 10}) {
      const AxisTicks ticks = LogTicks(lo, hi, max_ticks);
      SCOPED_TRACE(testing::Message() << lo << " .. " << hi << ", " << max_ticks << " ticks");
      EXPECT_GT(ticks.min, 0.0);
      EXPECT_TRUE(std::isfinite(ticks.max));
      EXPECT_LT(ticks.min, ticks.max);
      EXPECT_LE(ticks.min, lo);
      EXPECT_GE(ticks.max, hi);
      EXPECT_TRUE(std::isfinite(std::log10(ticks.max) - std::log10(ticks.min)));
      ASSERT_FALSE(ticks.values.empty());
      EXPECT_LE(ticks.values.size(), static_cast<size_t>(max_ticks) + 1);
      for (size_t v = 0; v < ticks.values.size(); ++v) {
        EXPECT_GE(ticks.values[v], ticks.min);
        EXPECT_LE(ticks.values[v], ticks.max);
        if (v > 0) EXPECT_GT(ticks.values[v], ticks.values[v - 1]);
      }
    }
  }
}

TEST(AxisTicksTest, BadRangesAreRefused) {
  EXPECT_THROW(LinearTicks(1.0, 0.0, 6), std::invalid_argument);
  EXPECT_THROW(LinearTicks(0.0, INFINITY, 6), std::invalid_argument);
  EXPECT_THROW(LinearTicks(NAN, 1.0, 6), std::invalid_argument);
  EXPECT_THROW(LogTicks(0.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(LogTicks(-1.0, 1.0, 10), std::invalid_argument);
}

TEST(AxisTicksTest, LabelsAreShortAndReadBackAsTheTick) {
  EXPECT_EQ(LinearTickLabel(10.0, 10.0), "10");
  EXPECT_EQ(LinearTickLabel(0.05, 0.05), "0.05");
  EXPECT_EQ(LinearTickLabel(-1.5, 0.5), "-1.5");
  EXPECT_EQ(LinearTickLabel(1e-17, 0.2), "0");  // a rounding residue is zero, not "1e-17"
  EXPECT_EQ(LinearTickLabel(2e-5, 1e-5), "2e-5");
  EXPECT_EQ(LinearTickLabel(2.5e6, 5e5), "2.5e6");
  RandomRanges ranges(11, 15.0);
  for (int trial = 0; trial < 500; ++trial) {
    const auto [lo, hi] = ranges.Next();
    const AxisTicks ticks = LinearTicks(lo, hi, 6);
    std::vector<std::string> labels;
    for (double value : ticks.values) {
      const std::string label = LinearTickLabel(value, ticks.step);
      EXPECT_LE(std::abs(std::strtod(label.c_str(), nullptr) - value), ticks.step * 1e-3)
          << label << " for " << value;
      EXPECT_LE(label.size(), 10u) << label;
      labels.push_back(label);
    }
    // Distinct ticks never share a label.
    std::sort(labels.begin(), labels.end());
    EXPECT_EQ(std::adjacent_find(labels.begin(), labels.end()), labels.end());
  }
}

// --- Thinning ------------------------------------------------------------------------------

TEST(ColumnExtremesTest, KeepsEveryColumnRunsEnvelopeAndEnds) {
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 50.0);
  const int n = 100000;
  std::vector<double> px(n), py(n);
  for (int i = 0; i < n; ++i) {
    px[i] = 80.0 + 700.0 * i / (n - 1);  // 100,000 samples over 700 pixel columns
    py[i] = 300.0 + 100.0 * std::sin(i * 1e-3) + noise(random);
  }
  const std::vector<size_t> kept = ColumnExtremes(px, py);
  EXPECT_LE(kept.size(), 4u * 701);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end()) << "an index twice";
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), static_cast<size_t>(n - 1));
  // Against a brute-force envelope: per column, the kept points reach the same lowest and
  // highest y as all the points.
  std::vector<double> low(702, INFINITY), high(702, -INFINITY), kept_low = low,
                                                                 kept_high = high;
  for (int i = 0; i < n; ++i) {
    const int column = static_cast<int>(std::floor(px[i])) - 80;
    low[column] = std::min(low[column], py[i]);
    high[column] = std::max(high[column], py[i]);
  }
  for (size_t i : kept) {
    const int column = static_cast<int>(std::floor(px[i])) - 80;
    kept_low[column] = std::min(kept_low[column], py[i]);
    kept_high[column] = std::max(kept_high[column], py[i]);
  }
  EXPECT_EQ(kept_low, low);
  EXPECT_EQ(kept_high, high);
}

TEST(ColumnExtremesTest, APolylineWithinOneColumnPerPointIsKeptWhole) {
  const std::vector<double> px = {0.5, 1.5, 2.5, 3.5}, py = {4, 3, 2, 1};
  EXPECT_EQ(ColumnExtremes(px, py), (std::vector<size_t>{0, 1, 2, 3}));
  EXPECT_THROW(ColumnExtremes({1.0}, {}), std::invalid_argument);
}

// --- The SVG -------------------------------------------------------------------------------

struct Point {
  double x, y;
};

// Every polyline's points, in document order. (Parsed by hand: std::regex recurses per
// character and overflows the stack on a long points attribute.)
std::vector<std::vector<Point>> Polylines(const std::string& svg) {
  std::vector<std::vector<Point>> lines;
  for (size_t at = svg.find("<polyline "); at != std::string::npos;
       at = svg.find("<polyline ", at + 1)) {
    const size_t begin = svg.find("points=\"", at) + 8, end = svg.find('"', begin);
    std::stringstream points(svg.substr(begin, end - begin));
    std::vector<Point> line;
    Point point;
    char comma;
    while (points >> point.x >> comma >> point.y) line.push_back(point);
    lines.push_back(line);
  }
  return lines;
}

// The panels' frames (x, y, width, height), in document order.
std::vector<std::vector<double>> Frames(const std::string& svg) {
  std::vector<std::vector<double>> frames;
  const std::regex frame(
      "<rect x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" width=\"([-0-9.]+)\" height=\"([-0-9.]+)\" "
      "fill=\"none\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), frame);
       it != std::sregex_iterator(); ++it) {
    frames.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]),
                      std::stod((*it)[4])});
  }
  return frames;
}

size_t Count(const std::string& text, const std::string& needle) {
  size_t count = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

Figure OnePanel(std::vector<PlotSeries> series, PlotScale scale = PlotScale::kLinear) {
  Figure figure;
  figure.title = "test";
  PlotPanel panel;
  panel.x_label = "x";
  panel.y_label = "y";
  panel.y_scale = scale;
  panel.series = std::move(series);
  figure.panels.push_back(std::move(panel));
  return figure;
}

// Data whose ranges are whole ticks ([0, 1] and [-1, 1]) map onto the frame exactly: each
// drawn point, mapped back through the frame, is the data point (to the 0.01 px written).
TEST(SvgFigureTest, PointsMapBackToTheDataThroughTheFrame) {
  PlotSeries series{"s", {}, {}};
  for (int k = 0; k <= 40; ++k) {
    series.x.push_back(k / 40.0);
    series.y.push_back(std::sin(2 * M_PI * k / 40.0));
  }
  const std::string svg = SvgFigure(OnePanel({series}));
  const auto frames = Frames(svg);
  ASSERT_EQ(frames.size(), 1u);
  const double left = frames[0][0], top = frames[0][1], width = frames[0][2],
               height = frames[0][3];
  const auto lines = Polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(lines[0].size(), series.x.size());
  for (size_t k = 0; k < series.x.size(); ++k) {
    EXPECT_NEAR((lines[0][k].x - left) / width, series.x[k], 0.01 / width) << k;
    EXPECT_NEAR(-1.0 + 2.0 * (top + height - lines[0][k].y) / height, series.y[k],
                0.02 / height)
        << k;
  }
  EXPECT_EQ(Count(svg, "<circle "), series.x.size() + 1) << "a marker per point, + legend";
}

TEST(SvgFigureTest, ALogAxisPlacesDecadesEvenly) {
  PlotSeries series{"s", {0.0, 1.0, 2.0, 3.0, 4.0}, {1e-3, 1e-2, 1e-1, 1.0, 10.0}};
  const std::string svg = SvgFigure(OnePanel({series}, PlotScale::kLog));
  const auto frames = Frames(svg);
  const auto lines = Polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(lines[0].size(), 5u);
  const double top = frames[0][1], height = frames[0][3];
  for (int k = 0; k < 5; ++k) {
    // 1e-3 at the bottom, 10 at the top, each decade a quarter of the height.
    EXPECT_NEAR(lines[0][k].y, top + height * (1.0 - k / 4.0), 0.01) << k;
  }
  EXPECT_NE(svg.find(">10<tspan dy=\"-5\" font-size=\"9\">-3</tspan>"), std::string::npos)
      << "decade labels as 10 with a raised exponent";
}

// The x coordinates of everything in the figure's legends (x, x1, x2, cx attributes).
std::vector<double> LegendXs(const std::string& svg) {
  std::vector<double> xs;
  const std::regex x_attribute(" (?:x|x1|x2|cx)=\"([-0-9.]+)\"");
  for (size_t at = svg.find("<g class=\"legend\">"); at != std::string::npos;
       at = svg.find("<g class=\"legend\">", at + 1)) {
    const std::string group = svg.substr(at, svg.find("</g>", at) - at);
    for (auto it = std::sregex_iterator(group.begin(), group.end(), x_attribute);
         it != std::sregex_iterator(); ++it) {
      xs.push_back(std::stod((*it)[1]));
    }
  }
  return xs;
}

// A diverging run on a log axis, up to 1.6e307: every point is inside the frame (the axis
// covers the data), and the legend is beside the frame, never on a line.
TEST(SvgFigureTest, ADivergingRunIsDrawnWholeWithTheLegendBesideIt) {
  Figure figure;
  figure.title = "diverging";
  for (int p = 0; p < 2; ++p) {
    PlotPanel panel;
    panel.y_scale = PlotScale::kLog;
    panel.x_min = 0.5;
    panel.x_max = 60.5;
    for (int axis = 0; axis < 2; ++axis) {
      PlotSeries series{"axis " + std::to_string(axis) + " a long name", {}, {}};
      for (int rep = 1; rep <= 60; ++rep) {
        series.x.push_back(rep);
        series.y.push_back(std::pow(10.0, -2.0 + rep * (310.0 / 60.0)) / (axis + 1) / 6.25);
      }
      panel.series.push_back(series);
    }
    figure.panels.push_back(panel);
  }
  ASSERT_NEAR(figure.panels[0].series[0].y.back(), 1.6e307, 1e299);
  const std::string svg = SvgFigure(figure);
  const auto frames = Frames(svg);
  ASSERT_EQ(frames.size(), 2u);
  const auto lines = Polylines(svg);
  ASSERT_EQ(lines.size(), 4u);
  for (size_t l = 0; l < lines.size(); ++l) {
    const auto& frame = frames[l / 2];
    ASSERT_EQ(lines[l].size(), 60u);
    for (const Point& point : lines[l]) {
      EXPECT_GE(point.y, frame[1] - 0.01) << "above the frame: the axis stops below the data";
      EXPECT_LE(point.y, frame[1] + frame[3] + 0.01);
    }
  }
  const std::vector<double> legend = LegendXs(svg);
  ASSERT_EQ(legend.size(), 2u * 2 * 4) << "per entry: a line (x1, x2), a marker, a name";
  for (const auto& frame : frames) {
    const double frame_right = frame[0] + frame[2];
    for (double x : legend) EXPECT_GT(x, frame_right) << "a legend inside the data's frame";
  }
}

TEST(SvgFigureTest, GapsInTheDataBreakTheLine) {
  PlotSeries linear{"s", {0, 1, 2, 3, 4, 5}, {1, 2, NAN, 4, INFINITY, 6}};
  EXPECT_EQ(Polylines(SvgFigure(OnePanel({linear}))).size(), 1u)
      << "two single points are markers, not lines: only 0-1 is a line";
  PlotSeries log{"s", {0, 1, 2, 3, 4, 5}, {1, 2, 0.0, 4, 5, -6}};
  const auto lines = Polylines(SvgFigure(OnePanel({log}, PlotScale::kLog)));
  ASSERT_EQ(lines.size(), 2u) << "zero and negative values have no logarithm";
  EXPECT_EQ(lines[0].size(), 2u);
  EXPECT_EQ(lines[1].size(), 2u);
}

TEST(SvgFigureTest, LongSeriesAreThinnedAndLoseNoExtreme) {
  PlotSeries series{"long", {}, {}};
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    series.x.push_back(k);
    series.y.push_back(std::sin(k * 0.01) + (k == 54321 ? 3.0 : 0.0));  // one spike
  }
  const std::string svg = SvgFigure(OnePanel({series}));
  const auto lines = Polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_LT(lines[0].size(), 4u * 900);
  EXPECT_EQ(Count(svg, "<circle "), 0u) << "no markers on a long series, nor in its legend";
  const auto frames = Frames(svg);
  const double top = frames[0][1], height = frames[0][3];
  const auto highest = std::min_element(lines[0].begin(), lines[0].end(),
                                        [](const Point& a, const Point& b) { return a.y < b.y; });
  // The spike (y = 3 + sin(543.21)) is still drawn, at its place.
  const AxisTicks y = LinearTicks(-1.0, 3.0 + std::sin(543.21), 6);
  EXPECT_NEAR(highest->y, top + height * (y.max - (3.0 + std::sin(543.21))) / (y.max - y.min),
              0.01);
}

TEST(SvgFigureTest, PanelsStackWithOneFrameEach) {
  Figure figure = OnePanel({{"a", {0, 1}, {0, 1}}});
  figure.panels.push_back(figure.panels[0]);
  figure.height = 700;
  const auto frames = Frames(SvgFigure(figure));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0][0], frames[1][0]) << "aligned left edges";
  EXPECT_EQ(frames[0][2], frames[1][2]) << "same widths";
  EXPECT_GT(frames[1][1], frames[0][1] + frames[0][3]) << "the second below the first";
}

TEST(SvgFigureTest, EveryTextIsEscapedAndTheDocumentIsWellFormed) {
  if (std::system("command -v xmllint >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "xmllint not installed (libxml2-utils)";
  }
  Figure figure = OnePanel({{"a<b & \"c\"", {0, 1, 2}, {1, 2, 3}}, {"λ0", {0, 1}, {2, 1}}});
  figure.title = "it's <b>bold</b> & \x01 control";
  figure.panels[0].y_label = "y > 0";
  const FreshDir dir("svg_escape");
  const std::string path = (dir / "figure.svg").string();
  WriteSvgFigure(figure, path);
  EXPECT_EQ(std::system(("xmllint --noout '" + path + "'").c_str()), 0) << path;
  std::ifstream in(path);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("<title>it&apos;s &lt;b&gt;bold&lt;/b&gt; &amp; ? control</title>"),
            std::string::npos)
      << "the document's title";
  EXPECT_EQ(Count(svg, "it&apos;s &lt;b&gt;bold&lt;/b&gt; &amp; ? control"), 2u)
      << "and the drawn one";
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(svg.find("λ0"), std::string::npos) << "UTF-8 passes through";
}

TEST(SvgFigureTest, AnEmptyPanelStillDrawsItsAxes) {
  const std::string svg = SvgFigure(OnePanel({{"none", {}, {}}}));
  EXPECT_EQ(Frames(svg).size(), 1u);
  EXPECT_TRUE(Polylines(svg).empty());
}

TEST(SvgFigureTest, BadFiguresAreRefused) {
  EXPECT_THROW(SvgFigure(Figure{}), std::invalid_argument);
  EXPECT_THROW(SvgFigure(OnePanel({{"bad", {0, 1}, {0}}})), std::invalid_argument);
  Figure tiny = OnePanel({});
  tiny.width = 50;
  EXPECT_THROW(SvgFigure(tiny), std::invalid_argument);
  EXPECT_THROW(WriteSvgFigure(OnePanel({}), "/nonexistent_dir_for_dlc_test/x.svg"),
               std::runtime_error);
}

}  // namespace
}  // namespace dlc
