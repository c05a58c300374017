#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dlc/common/plot_format.h"
#include "dlc/plot/figure.h"

namespace dlc {

/// Throws std::runtime_error "rsvg-convert not found: apt-get install librsvg2-bin (or
/// plots.format: svg)" when `format` is PNG and no rsvg-convert is on PATH: for a program to
/// call before its run, so that it does not fail only after the whole study.
void RequirePlotRenderer(PlotFormat format);

/// How WriteFigures() puts a finished plot file in place: all of `content` at `path`, e.g.
/// atomically (WriteFileAtomically() of dlc/storage, which this layer does not use), so that a
/// reader never sees half a plot. Throws std::runtime_error naming the path when it cannot.
using FigureFileWriter = std::function<void(const std::string& path, const std::string& content)>;

/// Writes figures[i] to stems[i] + ".svg" or ".png" (each by `write`, whole) and returns those
/// paths, in order. SVG is drawn here (SvgFigure()); PNG is that drawing rasterized by
/// `rsvg-convert` from stems[i] + ".png.svg" into stems[i] + ".render.png" (both removed once
/// the PNG is written, and every one of them removed when anything fails; a stems[i] + ".svg"
/// is never touched), the renderers running side by side, one per core. Throws std::runtime_error naming the file, or, for PNG, RequirePlotRenderer()'s
/// message before anything is written when the renderer is missing, and rsvg-convert's own
/// message when it fails; every renderer started is waited for first, and the error is the
/// first figure's (in figure order).
/// Precondition (std::invalid_argument): one stem per figure.
std::vector<std::string> WriteFigures(const std::vector<Figure>& figures,
                                      const std::vector<std::string>& stems, PlotFormat format,
                                      const FigureFileWriter& write);

}  // namespace dlc
