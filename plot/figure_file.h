#pragma once

#include <string>
#include <vector>

#include "core/plot_format.h"
#include "plot/figure.h"

namespace dlc {

/// Writes `figure` to `stem` + ".svg" or ".png" and returns that path. SVG is drawn here
/// (WriteSvgFigure()); PNG is that SVG rasterized by `rsvg-convert` (then removed). Throws
/// std::runtime_error naming the file, or, for PNG, "rsvg-convert not found: apt-get install
/// librsvg2-bin (or plots.format: svg)" when the renderer is missing and rsvg-convert's own
/// message when it fails.
std::string WriteFigure(const Figure& figure, const std::string& stem, PlotFormat format);

/// WriteFigure() of each figure (figures[i] to stems[i]), returning the paths in that order;
/// for PNG the renderers run side by side, one per core. On failure every renderer started is
/// waited for, and the first figure's error (in figure order) is thrown.
/// Precondition (std::invalid_argument): one stem per figure.
std::vector<std::string> WriteFigures(const std::vector<Figure>& figures,
                                      const std::vector<std::string>& stems, PlotFormat format);

}  // namespace dlc
