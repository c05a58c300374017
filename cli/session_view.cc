#include "cli/session_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "dlc/protocol/channels.h"
#include "dlc/protocol/protocol_mode_wire.h"

namespace dlc {

namespace {

std::string Sci(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
}

std::string Fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

const char* PhaseName(int phase) {
  switch (phase) {
    case repetition_t::START:
      return "running";
    case repetition_t::END:
      return "ending";
    case repetition_t::STOP:
      return "stopped";
    case repetition_t::ABORT:
      return "aborted";
    default:
      return "waiting";
  }
}

}  // namespace

std::string Sparkline(const std::vector<double>& values) {
  static const char* const kBars[] = {"▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
  double least = INFINITY, largest = 0.0;
  for (double v : values) {
    if (std::isfinite(v) && v > 0) {
      least = std::min(least, v);
      largest = std::max(largest, v);
    }
  }
  std::string line;
  for (double v : values) {
    if (!std::isfinite(v) || v <= 0) {
      line += "?";
      continue;
    }
    const double span = std::log(largest) - std::log(least);
    const int bar = span > 0 ? static_cast<int>(std::lround(7 * (std::log(v) - std::log(least)) / span)) : 3;
    line += kBars[std::clamp(bar, 0, 7)];
  }
  return line;
}

SessionView::SessionView(int repetitions, std::size_t history)
    : repetitions_(repetitions), history_(std::max<std::size_t>(history, 1)) {}

void SessionView::Reset(std::int64_t session) {
  session_ = session;
  rep_ = 0;
  last_complete_ = 0;
  completed_at_.clear();
  axes_.clear();
  plant_ = plant_status_t{};
  plant_heard_ = false;
  num_axes_ = 0;
}

void SessionView::OnRepetition(const repetition_t& message, double) {
  // A new session begins with its START: follow it. Anything else of another session is old.
  if (message.session != session_) {
    if (message.phase != repetition_t::START) return;
    Reset(message.session);
  }
  rep_ = message.rep;
  phase_ = message.phase;
  steps_ = message.steps;
  sample_time_ = message.sample_time;
  mode_ = message.mode;
}

void SessionView::OnPlantStatus(const plant_status_t& message, double) {
  if (message.session != session_ || session_ == 0) return;
  plant_ = message;
  plant_heard_ = true;
  if (message.num_axes > 0 && message.num_axes <= 1000) num_axes_ = message.num_axes;
}

int SessionView::axes_seen() const {
  return std::max(num_axes_, static_cast<int>(axes_.size()));
}

std::optional<int> SessionView::OnReport(int axis, const axis_report_t& message, double now) {
  if (message.session != session_ || session_ == 0 || axis < 0 || axis >= 1000 ||
      message.axis != axis || message.num_samples == 0) {
    return std::nullopt;
  }
  if (static_cast<int>(axes_.size()) <= axis) axes_.resize(axis + 1);
  AxisFigures& figures = axes_[axis];
  if (!figures.reported.insert(message.rep).second) return std::nullopt;  // a repeat
  figures.errors[message.rep] = {message.max_abs_error, message.rms_error};
  while (figures.errors.size() > history_) figures.errors.erase(figures.errors.begin());
  while (figures.reported.size() > history_ + 4) figures.reported.erase(figures.reported.begin());
  const int axes = axes_seen();
  if (message.rep <= last_complete_ || static_cast<int>(axes_.size()) < axes) return std::nullopt;
  for (const AxisFigures& a : axes_) {
    if (a.reported.count(message.rep) == 0) return std::nullopt;
  }
  last_complete_ = message.rep;
  completed_at_.push_back(now);
  while (completed_at_.size() > 6) completed_at_.pop_front();
  return message.rep;
}

std::string SessionView::Mark(const std::string& channel) const {
  return unverified_.count(channel) != 0 ? " (unverified)" : "";
}

std::string SessionView::Pace() const {
  if (completed_at_.size() < 2) return "pace: -";
  const double per_rep =
      (completed_at_.back() - completed_at_.front()) / static_cast<double>(completed_at_.size() - 1);
  std::string text = "pace " + Fixed(per_rep, 3) + " s/repetition";
  if (repetitions_ > 0) {
    const int left = std::max(repetitions_ - last_complete_, 0);
    text += ", time left " + Fixed(per_rep * left, 1) + " s (" + std::to_string(left) +
            " repetitions)";
  } else {
    text += ", time left unknown (give --repetitions)";
  }
  return text;
}

std::vector<std::string> SessionView::Screen() const {
  std::vector<std::string> lines;
  if (session_ == 0) {
    lines.push_back("dlc watch: waiting for a session on " + RepetitionChannel() + " ...");
    return lines;
  }
  const std::string total = repetitions_ > 0 ? "/" + std::to_string(repetitions_) : "";
  lines.push_back("session " + std::to_string(session_) + "  " + WireModeName(mode_) + "  p = " +
                  std::to_string(steps_) + ", T = " + Fixed(sample_time_, 4) + " s  rep " +
                  std::to_string(rep_) + total + " " + PhaseName(phase_) + Mark(RepetitionChannel()) +
                  "  (complete: " + std::to_string(last_complete_) + ")");
  for (int i = 0; i < static_cast<int>(axes_.size()); ++i) {
    const AxisFigures& a = axes_[i];
    if (a.errors.empty()) {
      lines.push_back("axis" + std::to_string(i) + "  no report yet");
      continue;
    }
    std::vector<double> history;
    for (const auto& [rep, e] : a.errors) history.push_back(e.first);
    const auto& [rep, latest] = *a.errors.rbegin();
    lines.push_back("axis" + std::to_string(i) + "  rep " + std::to_string(rep) + "  max|e| " +
                    Sci(latest.first) + "  rms " + Sci(latest.second) + "  " + Sparkline(history) +
                    Mark(AxisReportChannel(i)));
  }
  if (plant_heard_) {
    std::string misses;
    for (std::size_t i = 0; i < plant_.misses.size(); ++i) {
      misses += (i == 0 ? "" : " ") + std::to_string(plant_.misses[i]);
    }
    lines.push_back("plant  misses " + std::to_string(plant_.total_misses) + " (this rep by axis: " +
                    misses + ")  retransmissions " + std::to_string(plant_.retransmissions) +
                    "  restarts " + std::to_string(plant_.restarts) + "  ignored " +
                    std::to_string(plant_.ignored_messages) + Mark(PlantStatusChannel()));
    lines.push_back("plant clock  " + std::to_string(plant_.steps_timed) + " steps timed, lateness p50 " +
                    Fixed(plant_.lateness_p50 * 1e6, 0) + " us, p99 " +
                    Fixed(plant_.lateness_p99 * 1e6, 0) + " us, max " +
                    Fixed(plant_.lateness_max * 1e6, 0) + " us, overruns " +
                    std::to_string(plant_.overruns));
  } else {
    lines.push_back("plant  not heard yet");
  }
  lines.push_back("rejected  " + rejected_ + ", undecodable " + std::to_string(undecodable_));
  lines.push_back(Pace());
  return lines;
}

std::string SessionView::RepetitionLine(int rep) const {
  const std::string total = repetitions_ > 0 ? "/" + std::to_string(repetitions_) : "";
  std::string line = "rep " + std::to_string(rep) + total;
  for (int i = 0; i < static_cast<int>(axes_.size()); ++i) {
    const auto it = axes_[i].errors.find(rep);
    if (it == axes_[i].errors.end()) continue;
    line += "  axis" + std::to_string(i) + " max|e| " + Sci(it->second.first) + " rms " +
            Sci(it->second.second) + Mark(AxisReportChannel(i));
  }
  line += "  misses " + std::to_string(plant_.total_misses) + "  retransmissions " +
          std::to_string(plant_.retransmissions) + "  restarts " +
          std::to_string(plant_.restarts) + "  rejected " + rejected_ + "  lateness p99 " +
          Fixed(plant_.lateness_p99 * 1e6, 0) + " us  " + Pace();
  return line;
}

}  // namespace dlc
