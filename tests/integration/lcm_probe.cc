// lcm_probe: publishes, or counts, sample traffic on every dlc channel, for the integration
// tests of the transport (lcm-spy decoding, fault injection). Not part of a dlc run.
//
//   lcm_probe publish [--axes N] [--rounds R] [--interval-ms M] [--url URL]
//     Each round publishes one message on DLC_REPETITION, PLANT_STATUS and, per axis,
//     AXIS<i>_OUTPUT, AXIS<i>_INPUT, AXIS<i>_REPORT, with the values that SampleValues documents
//     (LcmJarCheck.java checks the same values). Then publishes STOP on DLC_REPETITION 20 times.
//   lcm_probe count [--axes N] [--timeout-s S] [--url URL]
//     Counts valid messages per channel until a STOP arrives (or S seconds pass: exit 1) and
//     prints one line per channel: "<channel> <count>", then "decode_failures <n>".
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_history_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/axis_table_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/transport/lcm_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {
namespace {

// SampleValues: every message of round r (1-based) for axis i carries session 4242 and rep r;
// repetition_t: steps 100, phase START; plant_status_t: step 7, state RUNNING,
// ignored_messages 3, retransmissions 5; axis_output_t: step 10 + i, position 0.5 + i,
// velocity -0.25; axis_input_t: step 20 + i, u 1.5 + i, restart 0; axis_report_t: axis i,
// max_abs_error 0.25, rms_error 0.125, desired {0, 0.5, 1}, output {0, 0.25, 0.75},
// input {i, -i}, held {0, 1}; axis_table_t: input {0.5 + i, -0.5}; axis_history_t: position
// {0, 0.25 + i, 0.75}, velocity {0, 1, 2}, input {i, i}, held {0, 1}. repetition_t also has
// sample_time 0.01 and mode REALTIME; plant_status_t num_axes 2, misses {4, 0}, applied_digest
// {11, -12}, total_misses 9, lateness_p99 2.5e-5, overruns 1; axis_output_t nonce 30 + i and
// axis_input_t answers 30 + i.
constexpr std::int64_t kSession = 4242;

struct Options {
  std::string mode;
  std::string url;
  int axes = 2;
  int rounds = 100;
  int interval_ms = 5;
  int timeout_s = 60;
};

int PositiveInt(const std::string& flag, const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 0) {
    throw std::invalid_argument(flag + " needs a non-negative integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

Options Parse(int argc, char** argv) {
  if (argc < 2) throw std::invalid_argument("usage: lcm_probe publish|count [options]");
  Options o;
  o.mode = argv[1];
  if (o.mode != "publish" && o.mode != "count") {
    throw std::invalid_argument("unknown mode '" + o.mode + "': use publish or count");
  }
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    const char* value = argv[++i];
    if (flag == "--axes") o.axes = PositiveInt(flag, value);
    else if (flag == "--rounds") o.rounds = PositiveInt(flag, value);
    else if (flag == "--interval-ms") o.interval_ms = PositiveInt(flag, value);
    else if (flag == "--timeout-s") o.timeout_s = PositiveInt(flag, value);
    else if (flag == "--url") o.url = value;
    else throw std::invalid_argument("unknown option '" + flag + "'");
  }
  return o;
}

void PublishRound(LcmBus& node, int round, int axes) {
  repetition_t repetition{};
  repetition.utime = WallClockMicros();
  repetition.session = kSession;
  repetition.rep = round;
  repetition.steps = 100;
  repetition.sample_time = 0.01;
  repetition.mode = repetition_t::REALTIME;
  repetition.phase = repetition_t::START;
  node.Publish(RepetitionChannel(), repetition);

  plant_status_t status{};
  status.utime = WallClockMicros();
  status.session = kSession;
  status.rep = round;
  status.step = 7;
  status.state = plant_status_t::RUNNING;
  status.ignored_messages = 3;
  status.retransmissions = 5;
  status.num_axes = 2;
  status.misses = {4, 0};
  status.applied_digest = {11, -12};
  status.total_misses = 9;
  status.lateness_p99 = 2.5e-5;
  status.overruns = 1;
  node.Publish(PlantStatusChannel(), status);

  for (int i = 0; i < axes; ++i) {
    axis_output_t output{};
    output.utime = WallClockMicros();
    output.session = kSession;
    output.rep = round;
    output.step = 10 + i;
    output.nonce = 30 + i;
    output.position = 0.5 + i;
    output.velocity = -0.25;
    node.Publish(AxisOutputChannel(i), output);

    axis_input_t input{};
    input.utime = WallClockMicros();
    input.session = kSession;
    input.rep = round;
    input.step = 20 + i;
    input.answers = 30 + i;
    input.u = 1.5 + i;
    input.restart = 0;
    node.Publish(AxisInputChannel(i), input);

    axis_report_t report{};
    report.utime = WallClockMicros();
    report.session = kSession;
    report.rep = round;
    report.axis = i;
    report.max_abs_error = 0.25;
    report.rms_error = 0.125;
    report.num_samples = 3;
    report.desired = {0.0, 0.5, 1.0};
    report.output = {0.0, 0.25, 0.75};
    report.num_inputs = 2;
    report.input = {static_cast<double>(i), -static_cast<double>(i)};
    report.held = {0, 1};
    node.Publish(AxisReportChannel(i), report);

    axis_table_t table{};
    table.utime = WallClockMicros();
    table.session = kSession;
    table.rep = round;
    table.num_inputs = 2;
    table.input = {0.5 + i, -0.5};
    node.Publish(AxisTableChannel(i), table);

    axis_history_t history{};
    history.utime = WallClockMicros();
    history.session = kSession;
    history.rep = round;
    history.num_samples = 3;
    history.position = {0.0, 0.25 + i, 0.75};
    history.velocity = {0.0, 1.0, 2.0};
    history.num_inputs = 2;
    history.input = {static_cast<double>(i), static_cast<double>(i)};
    history.held = {0, 1};
    node.Publish(AxisHistoryChannel(i), history);
  }
}

int Publish(const Options& o) {
  LcmBus node(o.url);
  for (int round = 1; round <= o.rounds; ++round) {
    PublishRound(node, round, o.axes);
    ::usleep(static_cast<useconds_t>(o.interval_ms) * 1000);
  }
  repetition_t stop{};
  stop.session = kSession;
  stop.phase = repetition_t::STOP;
  for (int i = 0; i < 20; ++i) {  // UDP may lose some; the counter needs one
    stop.utime = WallClockMicros();
    node.Publish(RepetitionChannel(), stop);
    ::usleep(2000);
  }
  if (node.publish_failures() > 0) {
    std::cerr << "lcm_probe: " << node.publish_failures() << " publish failures\n";
    return 1;
  }
  return 0;
}

int Count(const Options& o) {
  LcmBus node(o.url);
  std::map<std::string, long> counts;
  auto counter = [&](const std::string& channel) {
    counts[channel] = 0;
    return [&counts, channel](const auto& message) {
      if (message.session == kSession) ++counts[channel];
    };
  };
  node.Subscribe<repetition_t>(RepetitionChannel(), [&](const repetition_t& m) {
    if (m.session != kSession) return;
    if (m.phase == repetition_t::STOP) node.Stop();
    else ++counts[RepetitionChannel()];
  });
  counts[RepetitionChannel()] = 0;
  node.Subscribe<plant_status_t>(PlantStatusChannel(), counter(PlantStatusChannel()));
  for (int i = 0; i < o.axes; ++i) {
    node.Subscribe<axis_output_t>(AxisOutputChannel(i), counter(AxisOutputChannel(i)));
    node.Subscribe<axis_input_t>(AxisInputChannel(i), counter(AxisInputChannel(i)));
    node.Subscribe<axis_report_t>(AxisReportChannel(i), counter(AxisReportChannel(i)));
    node.Subscribe<axis_table_t>(AxisTableChannel(i), counter(AxisTableChannel(i)));
    node.Subscribe<axis_history_t>(AxisHistoryChannel(i), counter(AxisHistoryChannel(i)));
  }
  bool timed_out = false;
  boost::asio::steady_timer deadline(node.io(), std::chrono::seconds(o.timeout_s));
  deadline.async_wait([&](const boost::system::error_code& e) {
    if (!e) {
      timed_out = true;
      node.Stop();
    }
  });
  // Tell a waiting script we are subscribed (udpm drops what nobody listens to yet).
  std::cout << "ready" << std::endl;
  if (node.Run()) return 1;
  for (const auto& [channel, count] : counts) std::cout << channel << ' ' << count << '\n';
  std::cout << "decode_failures " << node.decode_failures() << std::endl;
  if (timed_out) {
    std::cerr << "lcm_probe count: no STOP on " << RepetitionChannel() << " within "
              << o.timeout_s << " s\n";
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  try {
    const dlc::Options options = dlc::Parse(argc, argv);
    return options.mode == "publish" ? dlc::Publish(options) : dlc::Count(options);
  } catch (const std::exception& e) {
    std::cerr << "lcm_probe: " << e.what() << '\n';
    return 2;
  }
}
