#pragma once

#include "dlc/axis_history_t.hpp"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/axis_table_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/protocol_counters.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {

// Which channel goes to which handler of each endpoint: the one table that plant_server,
// axis_agent, coordinator, the tests and the benchmarks all use. Templates over the endpoint
// type, so that this room needs none of the endpoints' code (and their models) to link.

/// The plant hears DLC_REPETITION (OnRepetition), every `AXIS<i>_INPUT` (OnInput(i, ...)) and
/// every `AXIS<i>_TABLE` (OnTable(i, ...)).
template <class PlantEndpointT>
void WirePlant(EndpointDriver<PlantEndpointT>& driver, int num_axes) {
  using Now = ProtocolClock::time_point;
  driver.template Subscribe<repetition_t>(
      RepetitionChannel(),
      [](PlantEndpointT& e, const repetition_t& m, Now now) { e.OnRepetition(m, now); });
  for (int i = 0; i < num_axes; ++i) {
    driver.template Subscribe<axis_input_t>(
        AxisInputChannel(i),
        [i](PlantEndpointT& e, const axis_input_t& m, Now now) { e.OnInput(i, m, now); });
    driver.template Subscribe<axis_table_t>(
        AxisTableChannel(i),
        [i](PlantEndpointT& e, const axis_table_t& m, Now now) { e.OnTable(i, m, now); });
  }
}

/// Agent `axis` hears DLC_REPETITION and its own AXIS<axis>_OUTPUT and AXIS<axis>_HISTORY,
/// nothing else.
template <class AgentEndpointT>
void WireAgent(EndpointDriver<AgentEndpointT>& driver, int axis) {
  using Now = ProtocolClock::time_point;
  driver.template Subscribe<repetition_t>(
      RepetitionChannel(),
      [](AgentEndpointT& e, const repetition_t& m, Now now) { e.OnRepetition(m, now); });
  driver.template Subscribe<axis_output_t>(
      AxisOutputChannel(axis),
      [](AgentEndpointT& e, const axis_output_t& m, Now now) { e.OnOutput(m, now); });
  driver.template Subscribe<axis_history_t>(
      AxisHistoryChannel(axis),
      [](AgentEndpointT& e, const axis_history_t& m, Now now) { e.OnHistory(m, now); });
}

/// The coordinator hears PLANT_STATUS and every `AXIS<i>_REPORT` (OnReport(i, ...)).
template <class CoordinatorT>
void WireCoordinator(EndpointDriver<CoordinatorT>& driver, int num_axes) {
  using Now = ProtocolClock::time_point;
  driver.template Subscribe<plant_status_t>(
      PlantStatusChannel(),
      [](CoordinatorT& c, const plant_status_t& m, Now now) { c.OnPlantStatus(m, now); });
  for (int i = 0; i < num_axes; ++i) {
    driver.template Subscribe<axis_report_t>(
        AxisReportChannel(i),
        [i](CoordinatorT& c, const axis_report_t& m, Now now) { c.OnReport(i, m, now); });
  }
}

}  // namespace dlc
