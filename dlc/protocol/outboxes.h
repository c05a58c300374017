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

class PlantOutbox {
 public:
  virtual ~PlantOutbox() = default;
  virtual void SendOutput(int axis, const axis_output_t& message) = 0;
  virtual void SendHistory(int axis, const axis_history_t& message) = 0;
  virtual void SendStatus(const plant_status_t& message) = 0;
};

class AgentOutbox {
 public:
  virtual ~AgentOutbox() = default;
  virtual void SendInput(const axis_input_t& message) = 0;
  virtual void SendTable(const axis_table_t& message) = 0;
  virtual void SendReport(const axis_report_t& message) = 0;
};

class CoordinatorOutbox {
 public:
  virtual ~CoordinatorOutbox() = default;
  virtual void SendRepetition(const repetition_t& message) = 0;
};

/// Publishes `message` on `channel` with utime set to now (wall time, microseconds).
template <class Msg>
void PublishStamped(Bus& bus, const std::string& channel, Msg message) {
  message.utime = WallClockMicros();
  bus.Publish(channel, message);
}

/// The plant's messages: AXIS<i>_OUTPUT, AXIS<i>_HISTORY, PLANT_STATUS.
class BusPlantOutbox final : public PlantOutbox {
 public:
  BusPlantOutbox(Bus& bus, int num_axes) : bus_(bus) {
    for (int i = 0; i < num_axes; ++i) {
      output_channels_.push_back(AxisOutputChannel(i));
      history_channels_.push_back(AxisHistoryChannel(i));
    }
  }
  void SendOutput(int axis, const axis_output_t& message) override {
    PublishStamped(bus_, output_channels_.at(axis), message);
  }
  void SendHistory(int axis, const axis_history_t& message) override {
    PublishStamped(bus_, history_channels_.at(axis), message);
  }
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
  BusAgentOutbox(Bus& bus, int axis)
      : bus_(bus),
        input_channel_(AxisInputChannel(axis)),
        table_channel_(AxisTableChannel(axis)),
        report_channel_(AxisReportChannel(axis)) {}
  void SendInput(const axis_input_t& message) override {
    PublishStamped(bus_, input_channel_, message);
  }
  void SendTable(const axis_table_t& message) override {
    PublishStamped(bus_, table_channel_, message);
  }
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
  explicit BusCoordinatorOutbox(Bus& bus) : bus_(bus) {}
  void SendRepetition(const repetition_t& message) override {
    PublishStamped(bus_, RepetitionChannel(), message);
  }

 private:
  Bus& bus_;
};

}  // namespace dlc
