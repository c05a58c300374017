#pragma once

#include <string>
#include <vector>

namespace dlc {

/// The file format of a run's plots (scenario key `plots.format`).
enum class PlotFormat {
  /// Drawn in-process (SvgFigure()): no program to run, a few ms for a run's plots.
  kSvg,
  /// The same drawing rasterized by rsvg-convert (librsvg2-bin), one process per plot: for
  /// viewers and documents that take no SVG; costs what starting a renderer costs.
  kPng,
};

/// "svg", "png": what ToString() gives and the scenario takes.
std::vector<std::string> PlotFormatNames();
/// One of PlotFormatNames(); throws std::invalid_argument naming them otherwise.
PlotFormat ParsePlotFormat(const std::string& name);
/// The format's name, one of PlotFormatNames().
std::string ToString(PlotFormat format);

}  // namespace dlc
