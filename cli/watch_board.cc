#include "cli/watch_board.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dlc/protocol/refusal.h"

namespace dlc {
namespace {

std::string Scientific(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3e", value);
  return buffer;
}

std::string ModeName(std::int8_t mode) {
  switch (mode) {
    case repetition_t::LOCKSTEP: return "lockstep";
    case repetition_t::REALTIME: return "realtime";
    case repetition_t::BATCH: return "batch";
  }
  return "mode " + std::to_string(mode);
}

std::string PhaseName(std::int8_t phase) {
  switch (phase) {
    case repetition_t::START: return "running";
    case repetition_t::END: return "learning";
    case repetition_t::STOP: return "stopped";
    case repetition_t::ABORT: return "aborted";
  }
  return "phase " + std::to_string(phase);
}

std::string Seconds(double seconds) {
  char buffer[32];
  if (seconds < 120) {
    std::snprintf(buffer, sizeof(buffer), "%.0f s", seconds);
  } else if (seconds < 7200) {
    std::snprintf(buffer, sizeof(buffer), "%.0f min", seconds / 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.1f h", seconds / 3600);
  }
  return buffer;
}

}  // namespace

WatchBoard::WatchBoard(Options options) : options_(options) {
  if (options_.history <= 0 || options_.total_repetitions < 0) {
    throw std::invalid_argument("WatchBoard: history must be > 0 and total_repetitions >= 0");
  }
  session_ = options_.session;
}

bool WatchBoard::Watches(std::int64_t session) {
  if (session_ == 0) return false;  // before any START: whose it is cannot be told
  if (session == session_) return true;
  ++other_session_;
  return false;
}

void WatchBoard::Reset(std::int64_t session) {
  const long other = other_session_;
  const Options options = options_;
  std::vector<std::string> lines = std::move(lines_);
  *this = WatchBoard(options);
  session_ = session;
  other_session_ = other;
  lines_ = std::move(lines);
}

void WatchBoard::OnRepetition(const repetition_t& message, bool verified,
                              Clock::time_point now) {
  if (options_.session == 0 && message.phase == repetition_t::START &&
      message.session != session_) {
    Reset(message.session);  // a new run started: watch it
  }
  if (!Watches(message.session)) return;
  if (ended_) return;
  coordinator_unverified_ = coordinator_unverified_ || !verified;
  mode_ = message.mode;
  steps_ = message.steps;
  sample_time_ = message.sample_time;
  phase_ = message.phase;
  if (message.phase == repetition_t::START && message.rep != rep_) {
    if (rep_ == 0) line_rep_ = message.rep - 1;  // joined mid-run: nothing to say of before
    rep_ = message.rep;
    if (first_timed_rep_ == 0) {
      first_timed_rep_ = rep_;
      first_start_ = now;
    }
    latest_start_ = now;
  }
  if (message.phase == repetition_t::STOP || message.phase == repetition_t::ABORT) {
    ended_ = true;
    WriteFinishedLines();
    // The message names the run's last repetition: a listener that missed its START still
    // says where the run ended.
    lines_.push_back("session " + std::to_string(session_) + " " + PhaseName(message.phase) +
                     " after repetition " + std::to_string(message.rep > 0 ? message.rep : rep_));
  }
  WriteFinishedLines();
}

void WatchBoard::OnReport(const axis_report_t& message, bool verified) {
  if (!Watches(message.session) || message.axis < 0) return;
  // An agent's refusal carries no errors (its fields say why, dlc/protocol/refusal.h); the
  // coordinator's ABORT that follows says the run ended.
  if (IsRefusal(message)) return;
  Axis& axis = axes_[message.axis];
  axis.unverified = axis.unverified || !verified;
  if (message.rep == axis.rep) return;  // a report repeated: already counted
  axis.rep = message.rep;
  axis.max_abs_error = message.max_abs_error;
  axis.rms_error = message.rms_error;
  axis.held = static_cast<int>(std::count(message.held.begin(), message.held.end(), 1));
  axis.history.push_back(message.max_abs_error);
  while (static_cast<int>(axis.history.size()) > options_.history) axis.history.pop_front();
  if (message.rep > line_rep_) {
    unwritten_[message.rep][message.axis] = {axis.max_abs_error, axis.rms_error, axis.held};
  }
  WriteFinishedLines();
}

int WatchBoard::KnownAxes() const { return have_status_ ? status_.num_axes : 0; }

void WatchBoard::WriteFinishedLines() {
  while (line_rep_ < rep_) {
    const int rep = line_rep_ + 1;
    const auto found = unwritten_.find(rep);
    // How many axes there are, only the plant's status says.
    const bool complete = found != unwritten_.end() && KnownAxes() > 0 &&
                          static_cast<int>(found->second.size()) >= KnownAxes();
    if (!complete && !ended_ && rep_ < rep + 2) return;
    lines_.push_back(RepetitionLine(rep, found != unwritten_.end() ? found->second
                                                                   : std::map<int, Reported>{}));
    if (found != unwritten_.end()) unwritten_.erase(found);
    line_rep_ = rep;
  }
}

void WatchBoard::OnPlantStatus(const plant_status_t& message, bool verified) {
  if (!Watches(message.session)) return;
  plant_unverified_ = plant_unverified_ || !verified;
  status_ = message;
  have_status_ = true;
}

std::vector<std::string> WatchBoard::TakeLines() { return std::move(lines_); }

std::string WatchBoard::RepetitionLine(int rep, const std::map<int, Reported>& reports) const {
  std::string line = "rep " + std::to_string(rep);
  if (options_.total_repetitions > 0) line += "/" + std::to_string(options_.total_repetitions);
  for (const auto& [index, axis] : axes_) {
    line += "  axis" + std::to_string(index);
    const auto reported = reports.find(index);
    if (reported == reports.end()) {
      line += " no report heard";
      continue;
    }
    const Reported& r = reported->second;
    line += " max|e| " + Scientific(r.max_abs_error) + " rms " + Scientific(r.rms_error);
    if (r.held > 0) line += ", " + std::to_string(r.held) + " missed";
  }
  if (axes_.empty()) line += "  no report heard";
  if (have_status_) {
    line += "  plant: " + std::to_string(status_.total_misses) + " missed, " +
            std::to_string(status_.retransmissions) + " retransmitted, " +
            std::to_string(status_.restarts) + " restarts, " +
            std::to_string(status_.ignored_messages) + " ignored";
    if (status_.steps_timed > 0) line += ", lateness p99 " + Scientific(status_.lateness_p99) + " s";
  }
  return line;
}

std::string WatchBoard::TimeLeft(Clock::time_point now) const {
  if (options_.total_repetitions == 0) return "time left: unknown (dlc watch --repetitions N)";
  if (ended_) return "time left: none";
  const int done = rep_ - first_timed_rep_;
  if (done <= 0) return "time left: measuring the pace";
  const double per_repetition =
      std::chrono::duration<double>(latest_start_ - first_start_).count() / done;
  const double left = per_repetition * (options_.total_repetitions - rep_ + 1) -
                      std::chrono::duration<double>(now - latest_start_).count();
  return "time left: about " + Seconds(std::max(left, 0.0)) + " at " +
         Scientific(per_repetition) + " s per repetition";
}

std::string WatchBoard::Sparkline(const std::deque<double>& values) const {
  static const char* const kBlocks[] = {"▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
  // On a log scale: learning changes the error by decades.
  std::vector<double> logs;
  for (double v : values) logs.push_back(std::log10(std::max(v, 1e-300)));
  if (logs.empty()) return "";
  const auto [low, high] = std::minmax_element(logs.begin(), logs.end());
  const double span = *high - *low;
  std::string line;
  for (double v : logs) {
    const int level = span > 0 ? static_cast<int>(std::lround((v - *low) / span * 7)) : 3;
    line += kBlocks[std::clamp(level, 0, 7)];
  }
  return line;
}

std::string WatchBoard::Screen(Clock::time_point now, const std::string& rejected) const {
  std::string text;
  if (session_ == 0 || rep_ == 0) {
    text += "dlc watch: waiting for a run's START on DLC_REPETITION";
    if (session_ != 0) text += " (session " + std::to_string(session_) + ")";
    text += "\n";
  } else {
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer), "session %lld  %s  p = %d  T = %g s  repetition %d",
                  static_cast<long long>(session_), ModeName(mode_).c_str(), steps_,
                  sample_time_, rep_);
    text += buffer;
    if (options_.total_repetitions > 0) text += "/" + std::to_string(options_.total_repetitions);
    text += " (" + PhaseName(phase_) + ")";
    if (coordinator_unverified_) text += "  [unverified]";
    text += "\n" + TimeLeft(now) + "\n\n";
    std::snprintf(buffer, sizeof(buffer), "%-6s %-5s %-10s %-10s %-7s %s\n", "axis", "rep",
                  "max|e|", "rms", "missed", "max|e| history (log scale, newest right)");
    text += buffer;
    for (const auto& [index, axis] : axes_) {
      std::snprintf(buffer, sizeof(buffer), "%-6d %-5d %-10s %-10s %-7d ", index, axis.rep,
                    Scientific(axis.max_abs_error).c_str(), Scientific(axis.rms_error).c_str(),
                    axis.held);
      text += buffer + Sparkline(axis.history);
      if (axis.unverified) text += "  [unverified]";
      text += "\n";
    }
    if (axes_.empty()) text += "(no report yet)\n";
  }
  text += "\n";
  if (have_status_) {
    text += "plant: " + std::to_string(status_.total_misses) + " inputs missed, " +
            std::to_string(status_.retransmissions) + " retransmissions, " +
            std::to_string(status_.restarts) + " restarts, " +
            std::to_string(status_.ignored_messages) + " ignored messages";
    if (plant_unverified_) text += "  [unverified]";
    text += "\n";
    if (status_.steps_timed > 0) {
      text += "plant lateness: p50 " + Scientific(status_.lateness_p50) + " s, p99 " +
              Scientific(status_.lateness_p99) + " s, max " + Scientific(status_.lateness_max) +
              " s, " + std::to_string(status_.overruns) + " overruns\n";
    } else {
      text += "plant lateness: not timed in this mode\n";
    }
  } else {
    text += "plant: no status yet\n";
  }
  text += "rejected here: " + rejected + "; " + std::to_string(other_session_) +
          " messages of other sessions\n";
  return text;
}

}  // namespace dlc
