#pragma once

#include <string>
#include <vector>

#include "dlc/axis_history_t.hpp"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/axis_table_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/transport/bus.h"

namespace dlc {

/// Where each endpoint's messages go. The endpoints (PlantEndpoint, AgentEndpoint,
/// RepetitionCoordinator) only call these; a test may record the calls, and the Bus* outboxes
/// below publish each message on its channel with `utime` stamped.

/// Where the plant's messages go.
class PlantOutbox {
 public:
  virtual ~PlantOutbox() = default;
  /// Axis `axis`'s measurement of one step (`AXIS<i>_OUTPUT`); 0 <= axis < the plant's axes.
  virtual void SendOutput(int axis, const axis_output_t& message) = 0;
  /// Axis `axis`'s history of one repetition (`AXIS<i>_HISTORY`); 0 <= axis < the plant's axes.
  virtual void SendHistory(int axis, const axis_history_t& message) = 0;
  /// The plant's status (PLANT_STATUS).
  virtual void SendStatus(const plant_status_t& message) = 0;
};

/// Where one axis agent's messages go.
class AgentOutbox {
 public:
  virtual ~AgentOutbox() = default;
  /// The input of one step (`AXIS<i>_INPUT`).
  virtual void SendInput(const axis_input_t& message) = 0;
  /// The whole input of a repetition at once (`AXIS<i>_TABLE`; batch mode).
  virtual void SendTable(const axis_table_t& message) = 0;
  /// The agent's report of a repetition (`AXIS<i>_REPORT`).
  virtual void SendReport(const axis_report_t& message) = 0;
};

/// Where the coordinator's messages go.
class CoordinatorOutbox {
 public:
  virtual ~CoordinatorOutbox() = default;
  /// A repetition's START, END, STOP or ABORT (DLC_REPETITION).
  virtual void SendRepetition(const repetition_t& message) = 0;
};

/// Publishes `message` on `channel` with utime set to now (wall time, microseconds).
template <class Msg>
void PublishStamped(Bus& bus, const std::string& channel, Msg message) {
  message.utime = WallClockMicros();
  bus.Publish(channel, message);
}

/// The plant's messages: `AXIS<i>_OUTPUT`, `AXIS<i>_HISTORY`, PLANT_STATUS.
class BusPlantOutbox final : public PlantOutbox {
 public:
  /// Publishes on `bus` (which must outlive it) for axes 0 .. num_axes - 1.
  BusPlantOutbox(Bus& bus, int num_axes) : bus_(bus) {
    for (int i = 0; i < num_axes; ++i) {
      output_channels_.push_back(AxisOutputChannel(i));
      history_channels_.push_back(AxisHistoryChannel(i));
    }
  }
  /// Publishes on axis `axis`'s output channel; throws std::out_of_range beyond num_axes.
  void SendOutput(int axis, const axis_output_t& message) override {
    PublishStamped(bus_, output_channels_.at(axis), message);
  }
  /// Publishes on axis `axis`'s history channel; throws std::out_of_range beyond num_axes.
  void SendHistory(int axis, const axis_history_t& message) override {
    PublishStamped(bus_, history_channels_.at(axis), message);
  }
  /// Publishes on PLANT_STATUS.
  void SendStatus(const plant_status_t& message) override {
    PublishStamped(bus_, PlantStatusChannel(), message);
  }

 private:
  Bus& bus_;
  std::vector<std::string> output_channels_, history_channels_;
};

/// Agent `axis`'s messages: AXIS<axis>_INPUT, AXIS<axis>_TABLE, AXIS<axis>_REPORT.
class BusAgentOutbox final : public AgentOutbox {
 public:
  /// Publishes axis `axis`'s messages on `bus`, which must outlive it.
  BusAgentOutbox(Bus& bus, int axis)
      : bus_(bus),
        input_channel_(AxisInputChannel(axis)),
        table_channel_(AxisTableChannel(axis)),
        report_channel_(AxisReportChannel(axis)) {}
  /// Publishes on AXIS<axis>_INPUT.
  void SendInput(const axis_input_t& message) override {
    PublishStamped(bus_, input_channel_, message);
  }
  /// Publishes on AXIS<axis>_TABLE.
  void SendTable(const axis_table_t& message) override {
    PublishStamped(bus_, table_channel_, message);
  }
  /// Publishes on AXIS<axis>_REPORT.
  void SendReport(const axis_report_t& message) override {
    PublishStamped(bus_, report_channel_, message);
  }

 private:
  Bus& bus_;
  std::string input_channel_, table_channel_, report_channel_;
};

/// The coordinator's messages: DLC_REPETITION.
class BusCoordinatorOutbox final : public CoordinatorOutbox {
 public:
  /// Publishes on `bus`, which must outlive it.
  explicit BusCoordinatorOutbox(Bus& bus) : bus_(bus) {}
  /// Publishes on DLC_REPETITION.
  void SendRepetition(const repetition_t& message) override {
    PublishStamped(bus_, RepetitionChannel(), message);
  }

 private:
  Bus& bus_;
};

}  // namespace dlc
