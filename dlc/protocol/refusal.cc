#include "dlc/protocol/refusal.h"

#include <cmath>
#include <cstdint>

namespace dlc {

namespace {

// A 32-bit half of a session as a double, exactly, and back (any other number: none).
constexpr double kHalf = 4294967296.0;  // 2^32

bool IsHalf(double v) { return v >= 0.0 && v < kHalf && std::floor(v) == v; }

}  // namespace

axis_input_t RefusalInput(int64_t session, int rep) {
  axis_input_t input{};
  input.session = session;
  input.rep = rep;
  input.restart = axis_input_t::REFUSE;
  return input;
}

axis_report_t RefusalReport(int64_t session, int axis, int learned, int64_t memory_session) {
  axis_report_t report{};
  report.session = session;
  report.rep = learned;
  report.axis = axis;
  const auto bits = static_cast<uint64_t>(memory_session);
  report.max_abs_error = static_cast<double>(bits >> 32);
  report.rms_error = static_cast<double>(bits & 0xffffffffu);
  return report;  // num_samples = num_inputs = 0
}

bool IsRefusal(const axis_report_t& message) {
  return message.num_samples == 0 && message.num_inputs == 0;
}

int64_t RefusedMemorySession(const axis_report_t& refusal) {
  if (!IsHalf(refusal.max_abs_error) || !IsHalf(refusal.rms_error)) return 0;
  return static_cast<int64_t>((static_cast<uint64_t>(refusal.max_abs_error) << 32) |
                              static_cast<uint64_t>(refusal.rms_error));
}

std::string DescribeAgentRefusal(int axis, int learned, int rep, int64_t memory_session,
                                 int64_t run_session) {
  const std::string agent = "axis_agent " + std::to_string(axis);
  const std::string head = agent + " refused the run at repetition " + std::to_string(rep) +
                           " and quit: ";
  const std::string memory = "its --memory folder has learned " + std::to_string(learned) +
                             " repetition" + (learned == 1 ? "" : "s");
  if (memory_session != 0) {
    // The agent knows its memory is of another run whatever the count (docs/protocol.md §7.5).
    return head + memory + ": it is another run's memory (session " +
           std::to_string(memory_session) + ", this run is session " +
           std::to_string(run_session) + "); give that agent a fresh --memory folder, or continue "
           "that run (dlc launch --resume, or every process with --session " +
           std::to_string(memory_session) + ")";
  }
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
