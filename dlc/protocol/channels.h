#pragma once

#include <string>
#include <vector>

#include "dlc/protocol/role.h"

namespace dlc {

// The LCM channels of a dlc run (one stream each; axis `i` is 0-based). These functions are the
// only place the names are spelled.

/// Coordinator -> everyone: repetition_t (START / END / STOP).
std::string RepetitionChannel();
/// Plant -> agent `axis`: axis_output_t, the joint's measurement at one sample.
std::string AxisOutputChannel(int axis);
/// Agent `axis` -> plant: axis_input_t, the learning input for one sample.
std::string AxisInputChannel(int axis);
/// Agent `axis` -> plant: axis_table_t, the whole input of one repetition (protocol.mode batch).
std::string AxisTableChannel(int axis);
/// Plant -> agent `axis`: axis_history_t, what was applied and measured in one repetition
/// (protocol.mode realtime and batch).
std::string AxisHistoryChannel(int axis);
/// Agent `axis` -> coordinator: axis_report_t, the result of one repetition.
std::string AxisReportChannel(int axis);
/// Plant -> coordinator: plant_status_t.
std::string PlantStatusChannel();

/// One channel of a run: its one writer and its readers.
struct ChannelRoute {
  std::string channel;        ///< its name, e.g. "AXIS0_INPUT"
  Role writer;                ///< the one role that may write it
  std::vector<Role> readers;  ///< the roles that subscribe to it
};

/// Every channel of a run with `num_axes` axes, who writes it and who reads it: the table the
/// key set's write authority comes from (dlc/protocol/key_set.h). DLC_REPETITION has every other
/// role as its readers; every other channel has exactly one reader.
std::vector<ChannelRoute> ChannelRoutes(int num_axes);

}  // namespace dlc
