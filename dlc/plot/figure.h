#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dlc {

/// What a plot shows, apart from how it is drawn: a title over one or more panels stacked top to
/// bottom, each with its axes' labels and its lines. The renderers (SvgFigure()) decide the
/// layout, the ticks and the colours; the caller only says what the data are.

/// One line: y against x, point by point. Points whose x or y is not finite (and, on a log
/// axis, whose y is not positive) are left out and break the line there, so a gap in the data
/// shows as a gap.
struct PlotSeries {
  std::string name;  ///< in the legend
  std::vector<double> x;  ///< the points' abscissae
  std::vector<double> y;  ///< same size as x
};

/// How a panel's y axis maps values: linearly, or by decades (positive values only).
enum class PlotScale { kLinear, kLog };

/// One set of axes.
struct PlotPanel {
  std::string x_label;  ///< under the x axis
  std::string y_label;  ///< beside the y axis
  PlotScale y_scale = PlotScale::kLinear;  ///< how y values are mapped
  /// @{
  /// The x range drawn; by default the data's, widened to whole ticks.
  std::optional<double> x_min, x_max;
  /// @}
  std::vector<PlotSeries> series;  ///< the lines, in legend order
};

/// A whole plot: a title over panels stacked top to bottom, and its size.
struct Figure {
  std::string title;  ///< above the top panel
  int width = 900;   ///< pixels (SVG user units)
  int height = 600;  ///< pixels, all panels together (the legends are beside them, never on
                     ///< the data)
  std::vector<PlotPanel> panels;  ///< top to bottom; at least one to be drawn
};

}  // namespace dlc
