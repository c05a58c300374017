#include "protocol/channels.h"

#include <stdexcept>

namespace dlc {
namespace {

std::string AxisChannel(int axis, const char* suffix) {
  if (axis < 0) {
    throw std::invalid_argument("axis " + std::to_string(axis) +
                                " has no channel: axes are numbered from 0");
  }
  return "AXIS" + std::to_string(axis) + "_" + suffix;
}

}  // namespace

std::string RepetitionChannel() { return "DLC_REPETITION"; }
std::string AxisOutputChannel(int axis) { return AxisChannel(axis, "OUTPUT"); }
std::string AxisInputChannel(int axis) { return AxisChannel(axis, "INPUT"); }
std::string AxisTableChannel(int axis) { return AxisChannel(axis, "TABLE"); }
std::string AxisHistoryChannel(int axis) { return AxisChannel(axis, "HISTORY"); }
std::string AxisReportChannel(int axis) { return AxisChannel(axis, "REPORT"); }
std::string PlantStatusChannel() { return "PLANT_STATUS"; }

}  // namespace dlc
