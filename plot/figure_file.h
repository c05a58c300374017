#pragma once

#include <string>
#include <vector>

#include "core/plot_format.h"
#include "plot/figure.h"

namespace dlc {

/// Writes figures[i] to stems[i] + ".svg" or ".png" and returns those paths, in order. SVG is
/// drawn here (WriteSvgFigure()); PNG is that drawing rasterized by `rsvg-convert` from
/// stems[i] + ".png.svg" (removed once it is a PNG; a stems[i] + ".svg" is never touched), the
/// renderers running side by side, one per core. Throws std::runtime_error naming the file,
/// or, for PNG, "rsvg-convert not found: apt-get install librsvg2-bin (or plots.format: svg)"
/// when the renderer is missing, and rsvg-convert's own message when it fails; every renderer
/// started is waited for first, and the error is the first figure's (in figure order).
/// Precondition (std::invalid_argument): one stem per figure.
std::vector<std::string> WriteFigures(const std::vector<Figure>& figures,
                                      const std::vector<std::string>& stems, PlotFormat format);

}  // namespace dlc
