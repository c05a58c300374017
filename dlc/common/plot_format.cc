#include "dlc/common/plot_format.h"

#include <stdexcept>

namespace dlc {

std::vector<std::string> PlotFormatNames() {
  return {ToString(PlotFormat::kSvg), ToString(PlotFormat::kPng)};
}

PlotFormat ParsePlotFormat(const std::string& name) {
  for (PlotFormat format : {PlotFormat::kSvg, PlotFormat::kPng}) {
    if (ToString(format) == name) return format;
  }
  throw std::invalid_argument("unknown plot format '" + name + "' (svg | png)");
}

std::string ToString(PlotFormat format) {
  return format == PlotFormat::kPng ? "png" : "svg";
}

}  // namespace dlc
