#include "dlc/protocol/channels.h"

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

std::vector<ChannelRoute> ChannelRoutes(int num_axes) {
  const Role coordinator = Role::Coordinator();
  const Role plant = Role::Plant();
  std::vector<Role> everyone_else = {plant};
  for (int i = 0; i < num_axes; ++i) everyone_else.push_back(Role::Axis(i));
  std::vector<ChannelRoute> routes = {{RepetitionChannel(), coordinator, everyone_else},
                                      {PlantStatusChannel(), plant, {coordinator}}};
  for (int i = 0; i < num_axes; ++i) {
    const Role axis = Role::Axis(i);
    routes.push_back({AxisOutputChannel(i), plant, {axis}});
    routes.push_back({AxisHistoryChannel(i), plant, {axis}});
    routes.push_back({AxisInputChannel(i), axis, {plant}});
    routes.push_back({AxisTableChannel(i), axis, {plant}});
    routes.push_back({AxisReportChannel(i), axis, {coordinator}});
  }
  return routes;
}

}  // namespace dlc
