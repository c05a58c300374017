#include "dlc/plot/svg_figure.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "dlc/common/text_buffer.h"
#include "dlc/plot/axis_ticks.h"
#include "dlc/plot/column_extremes.h"

namespace dlc {
namespace {

// Matplotlib's "tab10": ten colours told apart by most eyes, and in print.
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr double kFontSize = 12.0;
constexpr double kTitleSize = 15.0;
// About the advance of one 12 px sans-serif character: the layout's estimate of a text's width
// (no font is loaded, so text cannot be measured).
constexpr double kCharWidth = 7.0;
constexpr double kTickLength = 5.0;
constexpr double kLegendRow = 18.0;
constexpr double kLegendSample = 24.0;  // the line drawn before a legend entry's name
constexpr int kLinearTickTarget = 6;
constexpr int kLogTickMax = 10;

struct Box {
  double left, top, right, bottom;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

// A tick's label: plain text, or 10 with a superscript exponent (log axes).
struct TickLabel {
  std::string text;
  std::string exponent;  // empty on linear axes
  size_t chars() const { return text.size() + exponent.size(); }
};

std::string Escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 has no control characters but tab and newline (which text would fold anyway).
        out += static_cast<unsigned char>(c) < 0x20 ? '?' : c;
    }
  }
  return out;
}

// A coordinate to 0.01 px: finer than any screen, and short.
void Coordinate(TextBuffer& out, double value) { out << std::round(value * 100.0) / 100.0 + 0.0; }

// ` name="coordinate"`.
void Attribute(TextBuffer& out, const char* name, double value) {
  out << ' ' << name << "=\"";
  Coordinate(out, value);
  out << '"';
}

bool Drawable(double x, double y, PlotScale y_scale) {
  return std::isfinite(x) && std::isfinite(y) && (y_scale == PlotScale::kLinear || y > 0.0);
}


// One axis of a panel: its ticks and how a value maps to pixels.
class PanelAxis {
 public:
  PanelAxis(AxisTicks ticks, PlotScale scale) : ticks_(std::move(ticks)), scale_(scale) {}

  // Where `value` falls in [0, 1] along the axis (outside for values out of range).
  double Fraction(double value) const {
    if (scale_ == PlotScale::kLog) {
      return (std::log10(value) - std::log10(ticks_.min)) /
             (std::log10(ticks_.max) - std::log10(ticks_.min));
    }
    return (value - ticks_.min) / (ticks_.max - ticks_.min);
  }
  const AxisTicks& ticks() const { return ticks_; }
  PlotScale scale() const { return scale_; }

  TickLabel Label(double value) const {
    if (scale_ == PlotScale::kLog) {
      return {"10", std::to_string(static_cast<int>(std::lround(std::log10(value))))};
    }
    return {LinearTickLabel(value, ticks_.step), ""};
  }
  size_t WidestLabel() const {
    size_t widest = 0;
    for (double value : ticks_.values) widest = std::max(widest, Label(value).chars());
    return widest;
  }

 private:
  AxisTicks ticks_;
  PlotScale scale_;
};

// The data's extent in one panel, from its drawable points.
struct Extent {
  double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
  bool empty() const { return x_min > x_max; }
};

Extent DataExtent(const PlotPanel& panel) {
  Extent extent;
  for (const PlotSeries& series : panel.series) {
    for (size_t i = 0; i < series.x.size(); ++i) {
      if (!Drawable(series.x[i], series.y[i], panel.y_scale)) continue;
      extent.x_min = std::min(extent.x_min, series.x[i]);
      extent.x_max = std::max(extent.x_max, series.x[i]);
      extent.y_min = std::min(extent.y_min, series.y[i]);
      extent.y_max = std::max(extent.y_max, series.y[i]);
    }
  }
  return extent;
}

PanelAxis XAxis(const PlotPanel& panel, const Extent& extent) {
  if (panel.x_min && panel.x_max && *panel.x_min < *panel.x_max) {
    return {LinearTicks(*panel.x_min, *panel.x_max, kLinearTickTarget, /*widen=*/false),
            PlotScale::kLinear};
  }
  if (extent.empty()) return {LinearTicks(0.0, 1.0, kLinearTickTarget), PlotScale::kLinear};
  return {LinearTicks(extent.x_min, extent.x_max, kLinearTickTarget), PlotScale::kLinear};
}

PanelAxis YAxis(const PlotPanel& panel, const Extent& extent) {
  if (panel.y_scale == PlotScale::kLog) {
    return {extent.empty() ? LogTicks(1.0, 10.0, kLogTickMax)
                           : LogTicks(extent.y_min, extent.y_max, kLogTickMax),
            PlotScale::kLog};
  }
  return {extent.empty() ? LinearTicks(0.0, 1.0, kLinearTickTarget)
                         : LinearTicks(extent.y_min, extent.y_max, kLinearTickTarget),
          PlotScale::kLinear};
}

// ` x=".." y=".." width=".." height=".."`.
void BoxAttributes(TextBuffer& out, const Box& box) {
  Attribute(out, "x", box.left);
  Attribute(out, "y", box.top);
  Attribute(out, "width", box.width());
  Attribute(out, "height", box.height());
}

// `<text x=.. y=.. text-anchor=..`, left open for more attributes.
void OpenText(TextBuffer& out, double x, double y, const char* anchor) {
  out << "<text";
  Attribute(out, "x", x);
  Attribute(out, "y", y);
  out << " text-anchor=\"" << anchor << '"';
}

void Text(TextBuffer& out, double x, double y, const std::string& text, const char* anchor,
          double size = kFontSize) {
  OpenText(out, x, y, anchor);
  if (size != kFontSize) out << " font-size=\"" << size << '"';
  out << '>' << Escaped(text) << "</text>\n";
}

void Line(TextBuffer& out, double x1, double y1, double x2, double y2, const char* style) {
  out << "<line";
  Attribute(out, "x1", x1);
  Attribute(out, "y1", y1);
  Attribute(out, "x2", x2);
  Attribute(out, "y2", y2);
  out << ' ' << style << "/>\n";
}

void Marker(TextBuffer& out, double x, double y, const char* colour) {
  out << "<circle";
  Attribute(out, "cx", x);
  Attribute(out, "cy", y);
  out << " r=\"2.5\" fill=\"" << colour << "\"/>\n";
}

// A tick label at (x, y); a log label as 10 with its exponent raised.
void TickText(TextBuffer& out, double x, double y, const TickLabel& label, const char* anchor) {
  if (label.exponent.empty()) {
    Text(out, x, y, label.text, anchor);
    return;
  }
  OpenText(out, x, y, anchor);
  out << '>' << label.text << "<tspan dy=\"-5\" font-size=\"9\">" << label.exponent
      << "</tspan></text>\n";
}

void DrawAxes(TextBuffer& out, const Box& box, const PanelAxis& x, const PanelAxis& y,
              const PlotPanel& panel, double left_margin) {
  constexpr const char* kGrid = "stroke=\"#c8c8c8\" stroke-width=\"0.7\" stroke-dasharray=\"1,3\"";
  constexpr const char* kTick = "stroke=\"black\" stroke-width=\"1\"";
  for (double value : x.ticks().values) {
    const double px = box.left + x.Fraction(value) * box.width();
    Line(out, px, box.top, px, box.bottom, kGrid);
    Line(out, px, box.bottom, px, box.bottom - kTickLength, kTick);
    TickText(out, px, box.bottom + 16.0, x.Label(value), "middle");
  }
  for (double value : y.ticks().values) {
    const double py = box.bottom - y.Fraction(value) * box.height();
    Line(out, box.left, py, box.right, py, kGrid);
    Line(out, box.left, py, box.left + kTickLength, py, kTick);
    TickText(out, box.left - 6.0, py + 4.0, y.Label(value), "end");
  }
  if (y.scale() == PlotScale::kLog && y.ticks().step == 1.0) {
    // Minor ticks at 2..9 × 10^d, as on log paper.
    for (size_t i = 0; i + 1 < y.ticks().values.size(); ++i) {
      for (int digit = 2; digit <= 9; ++digit) {
        const double py = box.bottom - y.Fraction(digit * y.ticks().values[i]) * box.height();
        Line(out, box.left, py, box.left + kTickLength / 2, py, kTick);
      }
    }
  }
  out << "<rect";
  BoxAttributes(out, box);
  out << " fill=\"none\" stroke=\"black\"/>\n";
  if (!panel.x_label.empty()) {
    Text(out, box.left + box.width() / 2, box.bottom + 34.0, panel.x_label, "middle");
  }
  if (!panel.y_label.empty()) {
    const double label_x = box.left - left_margin + 16.0;
    const double label_y = box.top + box.height() / 2;
    OpenText(out, label_x, label_y, "middle");
    out << " transform=\"rotate(-90 ";
    Coordinate(out, label_x);
    out << ' ';
    Coordinate(out, label_y);
    out << ")\">" << Escaped(panel.y_label) << "</text>\n";
  }
}

// One series: its drawable runs as polylines (thinned to the pixel columns), and a marker at
// each point when it has at most kSvgMarkersUpTo. Returns whether it drew markers (its legend
// entry shows one then).
bool DrawSeries(TextBuffer& out, const Box& box, const PanelAxis& x, const PanelAxis& y,
                const PlotSeries& series, PlotScale y_scale, const char* colour) {
  std::vector<double> px, py;          // the current run, in pixels
  std::vector<double> marks_x, marks_y;  // every drawable point while they are few enough
  bool marked = true;
  auto flush = [&] {
    if (px.size() >= 2) {
      std::vector<size_t> kept;
      if (px.size() > 2 * static_cast<size_t>(box.width())) {
        kept = ColumnExtremes(px, py);
      } else {
        kept.resize(px.size());
        for (size_t i = 0; i < kept.size(); ++i) kept[i] = i;
      }
      out << "<polyline fill=\"none\" stroke=\"" << colour
          << "\" stroke-width=\"1.5\" stroke-linejoin=\"round\" points=\"";
      for (size_t n = 0; n < kept.size(); ++n) {
        if (n > 0) out << ' ';
        Coordinate(out, px[kept[n]]);
        out << ',';
        Coordinate(out, py[kept[n]]);
      }
      out << "\"/>\n";
    }
    px.clear();
    py.clear();
  };
  for (size_t i = 0; i < series.x.size(); ++i) {
    if (!Drawable(series.x[i], series.y[i], y_scale)) {
      flush();
      continue;
    }
    px.push_back(box.left + x.Fraction(series.x[i]) * box.width());
    py.push_back(box.bottom - y.Fraction(series.y[i]) * box.height());
    if (marked && marks_x.size() == static_cast<size_t>(kSvgMarkersUpTo)) {
      marked = false;  // too many: a line only
      marks_x.clear();
      marks_y.clear();
    }
    if (marked) {
      marks_x.push_back(px.back());
      marks_y.push_back(py.back());
    }
  }
  flush();
  for (size_t i = 0; i < marks_x.size(); ++i) Marker(out, marks_x[i], marks_y[i], colour);
  return marked;
}

// `marked[s]`: series s was drawn with markers.
void DrawLegend(TextBuffer& out, const PlotPanel& panel, const std::vector<bool>& marked,
                double left, double top) {
  out << "<g class=\"legend\">\n";
  for (size_t s = 0; s < panel.series.size(); ++s) {
    const char* colour = kPalette[s % std::size(kPalette)];
    const double row = top + kLegendRow * (s + 0.5);
    std::string style = std::string("stroke=\"") + colour + "\" stroke-width=\"1.5\"";
    Line(out, left, row, left + kLegendSample, row, style.c_str());
    if (marked[s]) Marker(out, left + kLegendSample / 2, row, colour);
    Text(out, left + kLegendSample + 6.0, row + 4.0, panel.series[s].name, "start");
  }
  out << "</g>\n";
}

size_t WidestName(const PlotPanel& panel) {
  size_t widest = 0;
  for (const PlotSeries& series : panel.series) widest = std::max(widest, series.name.size());
  return widest;
}

void CheckFigure(const Figure& figure) {
  if (figure.panels.empty()) throw std::invalid_argument("SvgFigure: the figure has no panel");
  if (figure.width < 200 || figure.height < 100 * static_cast<int>(figure.panels.size())) {
    throw std::invalid_argument("SvgFigure: the figure is too small (width >= 200, height >= "
                                "100 per panel)");
  }
  for (const PlotPanel& panel : figure.panels) {
    for (const PlotSeries& series : panel.series) {
      if (series.x.size() != series.y.size()) {
        throw std::invalid_argument("SvgFigure: series '" + series.name +
                                    "' has x and y of different sizes");
      }
    }
  }
}

}  // namespace

std::string SvgFigure(const Figure& figure) {
  CheckFigure(figure);
  const int panels = static_cast<int>(figure.panels.size());
  std::vector<PanelAxis> x_axes, y_axes;
  size_t widest_y_label = 0, widest_name = 0;
  for (const PlotPanel& panel : figure.panels) {
    const Extent extent = DataExtent(panel);
    x_axes.push_back(XAxis(panel, extent));
    y_axes.push_back(YAxis(panel, extent));
    widest_y_label = std::max(widest_y_label, y_axes.back().WidestLabel());
    widest_name = std::max(widest_name, WidestName(panel));
  }

  // Margins from the widest texts, the same for every panel so that their frames line up.
  const double left_margin = 30.0 + kCharWidth * widest_y_label;
  // The legends beside the panels: inside a frame a legend hides the data wherever they run
  // (a diverging run's errors climb into the top right corner).
  const double legend_width = kLegendSample + 16.0 + kCharWidth * widest_name;
  const double right = figure.width - 15.0 - legend_width;
  const double top = figure.title.empty() ? 15.0 : 40.0;
  constexpr double kPanelGap = 12.0;
  double reserved = 0.0;  // below each panel: tick labels, and its x label if any
  for (const PlotPanel& panel : figure.panels) reserved += panel.x_label.empty() ? 24.0 : 44.0;
  const double panel_height =
      (figure.height - top - 8.0 - reserved - kPanelGap * (panels - 1)) / panels;

  TextBuffer out(4096);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << figure.width
      << "\" height=\"" << figure.height << "\" viewBox=\"0 0 " << figure.width << ' '
      << figure.height << "\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" "
      << "font-size=\"" << kFontSize << "\">\n"
      << "<title>" << Escaped(figure.title) << "</title>\n"  // a viewer's tab, a screen reader
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!figure.title.empty()) {
    Text(out, (left_margin + right) / 2, 24.0, figure.title, "middle", kTitleSize);
  }
  double panel_top = top;
  for (int i = 0; i < panels; ++i) {
    const PlotPanel& panel = figure.panels[i];
    const Box box{left_margin, panel_top, right, panel_top + panel_height};
    DrawAxes(out, box, x_axes[i], y_axes[i], panel, left_margin);
    out << "<clipPath id=\"panel" << i << "\"><rect";
    BoxAttributes(out, box);
    out << "/></clipPath>\n<g clip-path=\"url(#panel" << i << ")\">\n";
    std::vector<bool> marked;
    for (size_t s = 0; s < panel.series.size(); ++s) {
      marked.push_back(DrawSeries(out, box, x_axes[i], y_axes[i], panel.series[s],
                                  panel.y_scale, kPalette[s % std::size(kPalette)]));
    }
    out << "</g>\n";
    DrawLegend(out, panel, marked, right + 12.0, box.top + 6.0);
    panel_top = box.bottom + (panel.x_label.empty() ? 24.0 : 44.0) + kPanelGap;
  }
  out << "</svg>\n";
  return out.Release();
}

void WriteSvgFigure(const Figure& figure, const std::string& path) {
  const std::string svg = SvgFigure(figure);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file << svg;
  file.close();
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace dlc
