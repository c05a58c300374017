#pragma once

// Outboxes that record what an endpoint sends, for the endpoint tests that drive one endpoint
// message by message.

#include <utility>
#include <vector>

#include "dlc/protocol/outboxes.h"

namespace dlc {
namespace test {

/// Everything a PlantEndpoint sent, in order, by kind.
struct RecordingPlantOutbox : PlantOutbox {
  std::vector<std::pair<int, axis_output_t>> outputs;
  std::vector<std::pair<int, axis_history_t>> histories;
  std::vector<plant_status_t> statuses;
  void SendOutput(int axis, const axis_output_t& m) override { outputs.emplace_back(axis, m); }
  void SendHistory(int axis, const axis_history_t& m) override { histories.emplace_back(axis, m); }
  void SendStatus(const plant_status_t& m) override { statuses.push_back(m); }
};

/// `input` as a correct agent of `axis` sends it: answering (axis_input_t.answers) the nonce of
/// the history of its repetition when it acknowledges one, else of the last output of its
/// repetition and step that `outbox` recorded for the axis. Left 0 when there is none.
inline axis_input_t Answering(const RecordingPlantOutbox& outbox, int axis, axis_input_t input) {
  for (auto it = outbox.histories.rbegin(); it != outbox.histories.rend(); ++it) {
    if (it->first == axis && it->second.rep == input.rep &&
        input.step == it->second.num_inputs) {
      input.answers = it->second.nonce;
      return input;
    }
  }
  for (auto it = outbox.outputs.rbegin(); it != outbox.outputs.rend(); ++it) {
    if (it->first == axis && it->second.rep == input.rep && it->second.step == input.step) {
      input.answers = it->second.nonce;
      return input;
    }
  }
  return input;
}

/// Everything an AgentEndpoint sent, in order, by kind.
struct RecordingAgentOutbox : AgentOutbox {
  std::vector<axis_input_t> inputs;
  std::vector<axis_table_t> tables;
  std::vector<axis_report_t> reports;
  void SendInput(const axis_input_t& m) override { inputs.push_back(m); }
  void SendTable(const axis_table_t& m) override { tables.push_back(m); }
  void SendReport(const axis_report_t& m) override { reports.push_back(m); }
};

}  // namespace test
}  // namespace dlc
