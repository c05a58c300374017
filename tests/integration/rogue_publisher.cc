// rogue_publisher [--lcm-url URL] [--axes N] [--steps P]: a misbehaving process for the protocol
// tests. Until SIGTERM it floods every dlc channel with what a correct endpoint must ignore:
// messages of a foreign session on every channel (including START/END/STOP and other axes'
// inputs, outputs and reports), messages of the real session (learned from DLC_REPETITION) for
// repetitions and steps out of range, and undecodable bytes. It never sends a message that a
// correct endpoint could take for a legitimate one. It starts once every agent has answered the
// real run's plant (an AXIS<i>_INPUT of the real session for each axis): endpoints adopt the
// first session they hear, and one that subscribed after the coordinator's first START would
// otherwise hear the rogue's foreign START first. Prints what it sent at exit.
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "dlc/axis_history_t.hpp"
#include "dlc/axis_table_t.hpp"

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/transport/lcm_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace {

struct Rogue {
  dlc::LcmBus& node;
  int axes;
  int steps;
  int64_t real_session = 0;
  int real_rep = 0;
  double real_sample_time = 0;  // the run's T, copied like its session: only the rep is wrong
  std::set<int> answering_axes = {};  // axes whose agent sent an input of the real session
  long sent = 0;
  long oversized = 0;
  int64_t foreign = 0x5eed0000deadbeefLL;

  void Burst() {
    // Only once every endpoint is bound to the real session: a process adopts the first session
    // it hears.
    if (real_session == 0 || static_cast<int>(answering_axes.size()) < axes) return;
    for (int64_t session : {foreign, real_session}) {
      if (session == 0) continue;
      const bool is_foreign = session == foreign;
      // In the real session only repetitions/steps no endpoint may accept.
      const int rep = is_foreign ? std::max(real_rep, 1) : real_rep + 1000;
      const int bad_step = is_foreign ? 0 : steps + 7;
      dlc::repetition_t r{};
      r.session = session;
      r.rep = is_foreign ? rep : -3;
      r.steps = steps;
      r.sample_time = real_sample_time;
      for (int8_t phase : {dlc::repetition_t::START, dlc::repetition_t::END,
                           dlc::repetition_t::STOP}) {
        if (!is_foreign && phase == dlc::repetition_t::STOP) continue;  // STOP has no rep check
        r.phase = phase;
        Send(dlc::RepetitionChannel(), r);
      }
      for (int i = 0; i < axes; ++i) {
        dlc::axis_output_t out{};
        out.session = session;
        out.rep = rep;
        out.step = bad_step;
        out.position = 1e6;
        out.velocity = -1e6;
        Send(dlc::AxisOutputChannel(i), out);
        dlc::axis_input_t in{};
        in.session = session;
        in.rep = rep;
        in.step = is_foreign ? 0 : -5;
        in.u = 1e9;
        in.restart = static_cast<int8_t>(sent % 2);
        Send(dlc::AxisInputChannel(i), in);
        dlc::axis_report_t report{};
        report.session = session;
        report.rep = rep;
        report.axis = i;
        report.max_abs_error = 0;
        // In the real session a report without samples is an agent's refusal, which (like
        // STOP) every process honours: only --keys keeps a forger from sending one. The rogue's
        // carries samples, so only its repetition is wrong.
        report.num_samples = is_foreign ? 0 : 2;
        report.desired.assign(report.num_samples, 0.0);
        report.output.assign(report.num_samples, 1e6);
        report.num_inputs = is_foreign ? 0 : 1;
        report.input.assign(report.num_inputs, 1e9);
        report.held.assign(report.num_inputs, 0);
        Send(dlc::AxisReportChannel(i), report);
        const char garbage[] = "not an lcm message";
        node.PublishRaw(dlc::AxisInputChannel(i), garbage, sizeof garbage);
        ++sent;
        SendOversized(i, session);
      }
      dlc::plant_status_t status{};
      status.session = session;
      status.rep = rep;
      status.state = dlc::plant_status_t::DONE;
      Send(dlc::PlantStatusChannel(), status);
    }
  }
  // Well-formed messages of the run whose array counts are forged (2^28 doubles: LCM 1.3.1's
  // own check overflows an int and reads past the buffer; INT32_MAX; 10^8: an allocation of
  // gigabytes), and fixed-size ones with bytes appended, on every channel that carries them.
  // Every process must refuse each before decoding, and count it as undecodable.
  void SendOversized(int axis, int64_t session) {
    dlc::axis_report_t report{};
    report.session = session;
    report.rep = real_rep;
    report.axis = axis;
    SendWithCount(dlc::AxisReportChannel(axis), report, 8 + 8 + 8 + 4 + 4 + 8 + 8, 1 << 28);
    dlc::axis_table_t table{};
    table.session = session;
    table.rep = real_rep;
    SendWithCount(dlc::AxisTableChannel(axis), table, 8 + 8 + 8 + 4, 0x7fffffff);
    dlc::axis_history_t history{};
    history.session = session;
    history.rep = real_rep;
    SendWithCount(dlc::AxisHistoryChannel(axis), history, 8 + 8 + 8 + 4, 100000000);
    dlc::plant_status_t status{};
    status.session = session;
    status.rep = real_rep;
    SendWithCount(dlc::PlantStatusChannel(), status, 8 + 8 + 8 + 4 + 4 + 1 + 8 + 8 + 8, 1 << 28);
    dlc::axis_input_t input{};
    input.session = session;
    input.rep = real_rep;
    SendPadded(dlc::AxisInputChannel(axis), input);
    dlc::axis_output_t output{};
    output.session = session;
    output.rep = real_rep;
    SendPadded(dlc::AxisOutputChannel(axis), output);
    dlc::repetition_t repetition{};
    repetition.session = session;
    repetition.rep = real_rep;
    repetition.phase = dlc::repetition_t::STOP;
    SendPadded(dlc::RepetitionChannel(), repetition);
  }
  template <class Msg>
  static std::vector<uint8_t> Bytes(const Msg& m) {
    std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return bytes;
  }
  // `m` (encoded with empty arrays) with the int32 count at `offset` replaced by `count`.
  template <class Msg>
  void SendWithCount(const std::string& channel, const Msg& m, size_t offset, int32_t count) {
    std::vector<uint8_t> bytes = Bytes(m);
    for (int b = 0; b < 4; ++b) bytes[offset + b] = static_cast<uint8_t>(uint32_t(count) >> (24 - 8 * b));
    node.PublishRaw(channel, bytes.data(), bytes.size());
    ++sent;
    ++oversized;
  }
  // A fixed-size message with 4 KiB appended.
  template <class Msg>
  void SendPadded(const std::string& channel, const Msg& m) {
    std::vector<uint8_t> bytes = Bytes(m);
    bytes.resize(bytes.size() + 4096, 0x7f);
    node.PublishRaw(channel, bytes.data(), bytes.size());
    ++sent;
    ++oversized;
  }

  template <class Msg>
  void Send(const std::string& channel, const Msg& m) {
    node.Publish(channel, m);
    ++sent;
  }
};

void Arm(boost::asio::steady_timer& timer, Rogue& rogue) {
  timer.expires_after(std::chrono::milliseconds(2));
  timer.async_wait([&timer, &rogue](const boost::system::error_code& error) {
    if (error) return;
    rogue.Burst();
    Arm(timer, rogue);
  });
}

}  // namespace

int main(int argc, char** argv) {
  std::string url;
  int axes = 2, steps = 50;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--lcm-url") url = argv[i + 1];
    else if (flag == "--axes") axes = std::atoi(argv[i + 1]);
    else if (flag == "--steps") steps = std::atoi(argv[i + 1]);
  }
  dlc::LcmBus node(url);
  Rogue rogue{node, axes, steps};
  node.Subscribe<dlc::repetition_t>(dlc::RepetitionChannel(), [&rogue](const dlc::repetition_t& m) {
    if (m.session != rogue.foreign) {
      rogue.real_session = m.session;
      rogue.real_rep = m.rep;
      rogue.real_sample_time = m.sample_time;
    }
  });
  for (int i = 0; i < axes; ++i) {
    node.Subscribe<dlc::axis_input_t>(
        dlc::AxisInputChannel(i), [&rogue, i](const dlc::axis_input_t& m) {
          // Not its own: the rogue's real-session inputs have step < 0.
          if (m.session == rogue.real_session && m.step >= 0) rogue.answering_axes.insert(i);
        });
  }
  boost::asio::steady_timer timer(node.io());
  Arm(timer, rogue);
  node.Run();
  std::cerr << "rogue_publisher: sent " << rogue.sent << " messages (" << rogue.oversized
            << " with forged array counts or padded), real session "
            << rogue.real_session << '\n';
  return rogue.real_session != 0 ? 0 : 1;  // it must have seen the run it disturbed
}
