#include "dlc/protocol/refusal.h"

namespace dlc {

axis_input_t RefusalInput(int64_t session, int rep) {
  axis_input_t input{};
  input.session = session;
  input.rep = rep;
  input.restart = axis_input_t::REFUSE;
  return input;
}

axis_report_t RefusalReport(int64_t session, int axis, int learned) {
  axis_report_t report{};
  report.session = session;
  report.rep = learned;
  report.axis = axis;
  return report;  // num_samples = num_inputs = 0
}

bool IsRefusal(const axis_report_t& message) {
  return message.num_samples == 0 && message.num_inputs == 0;
}

std::string DescribeAgentRefusal(int axis, int learned, int rep) {
  const std::string agent = "axis_agent " + std::to_string(axis);
  const std::string head = agent + " refused the run at repetition " + std::to_string(rep) +
                           " and quit: ";
  const std::string memory = "its --memory folder has learned " + std::to_string(learned) +
                             " repetition" + (learned == 1 ? "" : "s");
  // While repetition rep runs an agent fitting the run has learned rep - 1 or rep
  // (AgentEndpoint::CheckMemoryFitsTheRun).
  if (learned > rep) {
    return head + memory + ": it is another run's memory; give that agent a fresh --memory "
                  "folder (or delete it) and start the run again";
  }
  if (learned < rep - 1) {
    return head + memory + ": it lost what it learned (restarted without its --memory "
                  "folder?); start the run again";
  }
  return head + "its file is of another split (p, T or protocol.mode differ; its own error "
                "names them): give every process the files of one dlc split";
}

std::string DescribeAbort(int rep) {
  return "the coordinator ended the run at repetition " + std::to_string(rep) +
         ": another process refused it or could not go on (the coordinator's error names it "
         "and the fix)";
}

}  // namespace dlc
