#pragma once

#include <string>

#include "dlc/plot/figure.h"

namespace dlc {

/// `figure` as a standalone SVG 1.1 document, drawn in-process: no plotting program, no font
/// loaded (the text is left to the viewer's sans-serif font), a few kB for a few lines, so that
/// a study's plots cost less than the study. Each panel has a frame, ticks and a dotted grid
/// (AxisTicks), its labels, and a legend to its right, outside the frame (a `<g class="legend">`);
/// each series is a polyline clipped to its panel, with
/// round markers when it has at most kSvgMarkersUpTo points, thinned to ColumnExtremes() when it
/// has more points than the panel has pixel columns. Text is XML-escaped; characters XML cannot
/// hold (control characters) become '?'.
/// Preconditions (std::invalid_argument): at least one panel; width >= 200 and height >= 100 ×
/// the number of panels; each series' x and y of the same size.
std::string SvgFigure(const Figure& figure);

/// Series with at most this many points get a marker at each point.
inline constexpr int kSvgMarkersUpTo = 100;

/// Writes SvgFigure(figure) to `path`, not atomically: for a scratch drawing (WriteFigures()
/// rasterizes a PNG from it and deletes it), or a file no reader waits on. Throws
/// std::runtime_error naming the path when it cannot.
void WriteSvgFigure(const Figure& figure, const std::string& path);

}  // namespace dlc
