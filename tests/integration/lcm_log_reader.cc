// lcm_log_reader LOG HISTORY_CSV AXES REPETITIONS
//
// Checks an LCM log written by `dlc launch --lcm-log LOG` (the real lcm-logger) against the
// coordinator's history.csv of the same run, reading the log with LCM's own reader (lcm::LogFile):
//  - every event is on a dlc channel and decodes, completely, as that channel's type (the map
//    below spells the channel names as the README documents them);
//  - every message carries the same, non-zero session;
//  - the positions the plant published on AXIS<i>_OUTPUT (deduplicated by rep/step; a
//    retransmission must repeat the same value) equal history.csv's `y` for that axis/rep/k
//    exactly, for every row and nothing more; the inputs on AXIS<i>_INPUT (k < p) equal its `u`;
//  - the first dlc message is rep 1's START (the recording began before the run); each repetition
//    1..REPETITIONS has a START before its END, in order, and the last message on DLC_REPETITION
//    is a STOP, after the last END.
// LCM's own LCM_SELF_TEST messages (one per udpm process start) are skipped.
// Prints what it checked; exits 0 when everything holds, 1 (with one line per problem) otherwise.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"

namespace {

enum class Type { kRepetition, kAxisOutput, kAxisInput, kAxisReport, kPlantStatus };

struct ChannelInfo {
  Type type;
  int axis;  // -1 for the channels that are not per axis
};

std::map<std::string, ChannelInfo> ExpectedChannels(int axes) {
  std::map<std::string, ChannelInfo> channels = {
      {dlc::RepetitionChannel(), {Type::kRepetition, -1}},
      {dlc::PlantStatusChannel(), {Type::kPlantStatus, -1}}};
  for (int i = 0; i < axes; ++i) {
    channels[dlc::AxisOutputChannel(i)] = {Type::kAxisOutput, i};
    channels[dlc::AxisInputChannel(i)] = {Type::kAxisInput, i};
    channels[dlc::AxisReportChannel(i)] = {Type::kAxisReport, i};
  }
  return channels;
}

using Key = std::tuple<int, int, int>;  // axis, rep, step

std::string Name(const Key& key) {
  return "axis " + std::to_string(std::get<0>(key)) + " rep " + std::to_string(std::get<1>(key)) +
         " k " + std::to_string(std::get<2>(key));
}

struct HistoryRow {
  double y;
  bool has_u;
  double u;
};

std::map<Key, HistoryRow> ReadHistory(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::map<std::string, size_t> column;
  {
    std::istringstream header(line);
    std::string name;
    for (size_t i = 0; std::getline(header, name, ','); ++i) column[name] = i;
  }
  for (const char* needed : {"rep", "axis", "k", "y", "u"}) {
    if (column.count(needed) == 0) throw std::runtime_error(path + ": no column " + needed);
  }
  std::map<Key, HistoryRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    auto at = [&](const char* name) { return cells.at(column.at(name)); };
    const Key key{std::stoi(at("axis")), std::stoi(at("rep")), std::stoi(at("k"))};
    const std::string u = at("u");
    rows[key] = {std::strtod(at("y").c_str(), nullptr), !u.empty(),
                 u.empty() ? 0.0 : std::strtod(u.c_str(), nullptr)};
  }
  return rows;
}

template <typename Message>
bool Decode(const lcm::LogEvent& event, Message* message) {
  return message->decode(event.data, 0, event.datalen) == event.datalen;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: lcm_log_reader LOG HISTORY_CSV AXES REPETITIONS\n";
    return 2;
  }
  const std::string log_path = argv[1];
  const int axes = std::atoi(argv[3]);
  const int repetitions = std::atoi(argv[4]);
  std::vector<std::string> problems;
  auto problem = [&](const std::string& what) {
    if (problems.size() < 20) std::cerr << "lcm_log_reader: " << what << "\n";
    problems.push_back(what);
  };

  const std::map<Key, HistoryRow> history = ReadHistory(argv[2]);
  const std::map<std::string, ChannelInfo> channels = ExpectedChannels(axes);

  lcm::LogFile log(log_path, "r");
  if (!log.good()) {
    std::cerr << "lcm_log_reader: cannot open LCM log " << log_path << "\n";
    return 1;
  }
  std::map<std::string, int> events_per_channel;
  std::set<int64_t> sessions;
  std::map<Key, double> outputs, inputs;
  std::vector<dlc::repetition_t> repetition_messages;
  std::string first_channel;
  int events = 0, duplicates = 0;
  for (const lcm::LogEvent* event = log.readNextEvent(); event != nullptr;
       event = log.readNextEvent(), ++events) {
    ++events_per_channel[event->channel];
    // Each LCM udpm process sends one message to itself on this channel when it starts: LCM's
    // own, no dlc message.
    if (event->channel == "LCM_SELF_TEST") continue;
    if (first_channel.empty()) first_channel = event->channel;
    const auto info = channels.find(event->channel);
    if (info == channels.end()) {
      problem("event " + std::to_string(events) + " on unexpected channel " + event->channel);
      continue;
    }
    const int axis = info->second.axis;
    bool decoded = false;
    switch (info->second.type) {
      case Type::kRepetition: {
        dlc::repetition_t m;
        if ((decoded = Decode(*event, &m))) {
          sessions.insert(m.session);
          repetition_messages.push_back(m);
        }
        break;
      }
      case Type::kPlantStatus: {
        dlc::plant_status_t m;
        if ((decoded = Decode(*event, &m))) sessions.insert(m.session);
        break;
      }
      case Type::kAxisReport: {
        dlc::axis_report_t m;
        if ((decoded = Decode(*event, &m))) {
          sessions.insert(m.session);
          if (m.axis != axis) problem(event->channel + " carries axis " + std::to_string(m.axis));
        }
        break;
      }
      case Type::kAxisOutput:
      case Type::kAxisInput: {
        const bool is_output = info->second.type == Type::kAxisOutput;
        dlc::axis_output_t out{};
        dlc::axis_input_t in{};
        decoded = is_output ? Decode(*event, &out) : Decode(*event, &in);
        if (!decoded) break;
        sessions.insert(is_output ? out.session : in.session);
        if (!is_output && in.restart != 0) problem(event->channel + ": an input asks for a restart");
        const Key key{axis, is_output ? out.rep : in.rep, is_output ? out.step : in.step};
        const double value = is_output ? out.position : in.u;
        std::map<Key, double>& recorded = is_output ? outputs : inputs;
        const auto [where, inserted] = recorded.emplace(key, value);
        if (!inserted) {
          ++duplicates;
          if (where->second != value) {
            problem(event->channel + ": " + Name(key) + " recorded twice with different values");
          }
        }
        break;
      }
    }
    if (!decoded) {
      problem("event " + std::to_string(events) + " on " + event->channel +
              " does not decode as that channel's type");
    }
  }

  if (sessions.size() != 1 || *sessions.begin() == 0) {
    problem("expected one non-zero session in the log, found " + std::to_string(sessions.size()));
  }

  // Repetitions: START r before END r, in order 1..R, then STOP last.
  int steps = -1;
  size_t cursor = 0;  // after the loop: the last END
  bool in_order = true;
  for (int rep = 1; rep <= repetitions && in_order; ++rep) {
    for (const int8_t phase : {dlc::repetition_t::START, dlc::repetition_t::END}) {
      while (cursor < repetition_messages.size() &&
             !(repetition_messages[cursor].rep == rep &&
               repetition_messages[cursor].phase == phase)) {
        ++cursor;
      }
      if (cursor == repetition_messages.size()) {
        problem("no " + std::string(phase == dlc::repetition_t::START ? "START" : "END") +
                " of rep " + std::to_string(rep) + " in order on DLC_REPETITION");
        in_order = false;
        break;
      }
      steps = repetition_messages[cursor].steps;
    }
  }
  // The logger was subscribed before the run began: the first dlc message is rep 1's START
  // (every other process speaks only after it).
  if (first_channel != dlc::RepetitionChannel() || repetition_messages.empty() ||
      repetition_messages.front().rep != 1 ||
      repetition_messages.front().phase != dlc::repetition_t::START) {
    problem("the first dlc message in the log is not rep 1's START (it is on " + first_channel +
            "): the recording began late");
  }
  bool stop_after_last_end = false;
  for (size_t i = cursor + 1; in_order && i < repetition_messages.size(); ++i) {
    if (repetition_messages[i].phase == dlc::repetition_t::STOP) stop_after_last_end = true;
    if (repetition_messages[i].phase != dlc::repetition_t::STOP &&
        repetition_messages[i].rep > repetitions) {
      problem("DLC_REPETITION has rep " + std::to_string(repetition_messages[i].rep) +
              " beyond the " + std::to_string(repetitions) + " asked for");
    }
  }
  if (in_order && (repetition_messages.back().phase != dlc::repetition_t::STOP ||
                   !stop_after_last_end)) {
    problem("the last message on DLC_REPETITION is not a STOP after the last END");
  }

  // Every history row has its recorded output (and input, k < p); nothing recorded is missing
  // from history.
  int compared_outputs = 0, compared_inputs = 0;
  for (const auto& [key, row] : history) {
    const auto y = outputs.find(key);
    if (y == outputs.end()) {
      problem("no AXIS" + std::to_string(std::get<0>(key)) + "_OUTPUT for " + Name(key));
    } else if (y->second != row.y) {
      char text[160];
      std::snprintf(text, sizeof text, "%s: recorded y %.17g, history.csv %.17g",
                    Name(key).c_str(), y->second, row.y);
      problem(text);
    } else {
      ++compared_outputs;
    }
    if (std::get<2>(key) == steps) continue;  // k = p: no input, the step is an acknowledgement
    const auto u = inputs.find(key);
    if (!row.has_u) {
      problem(Name(key) + ": history.csv has no u");
    } else if (u == inputs.end()) {
      problem("no AXIS" + std::to_string(std::get<0>(key)) + "_INPUT for " + Name(key));
    } else if (u->second != row.u) {
      char text[160];
      std::snprintf(text, sizeof text, "%s: recorded u %.17g, history.csv %.17g",
                    Name(key).c_str(), u->second, row.u);
      problem(text);
    } else {
      ++compared_inputs;
    }
  }
  for (const auto& [key, y] : outputs) {
    if (history.count(key) == 0) problem("recorded output for " + Name(key) + " not in history.csv");
  }
  const size_t expected_rows = static_cast<size_t>(axes) * repetitions * (steps + 1);
  if (history.size() != expected_rows) {
    problem("history.csv has " + std::to_string(history.size()) + " rows, expected " +
            std::to_string(expected_rows) + " (axes x repetitions x (p + 1))");
  }

  std::cout << "lcm_log_reader: " << events << " events (" << duplicates
            << " duplicates of outputs/inputs), session "
            << (sessions.empty() ? 0 : *sessions.begin()) << ", p = " << steps << ";";
  for (const auto& [channel, count] : events_per_channel) std::cout << " " << channel << " " << count;
  std::cout << "\nlcm_log_reader: " << compared_outputs << " outputs equal history.csv's y, "
            << compared_inputs << " inputs equal its u, " << repetitions
            << " repetitions START/END in order, STOP last\n";
  if (!problems.empty()) {
    std::cerr << "lcm_log_reader: " << problems.size() << " problem(s)\n";
    return 1;
  }
  return 0;
}
