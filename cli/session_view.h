#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"

namespace dlc {

/// What `dlc watch` shows of a running session, from the messages it overhears (a plain class:
/// no LCM; watch_main.cc feeds it). It follows the session of the latest START on
/// DLC_REPETITION (a new run replaces the old one's view), and keeps per axis the latest
/// repetition's max|e| and rms with a short history, the plant's counters (misses,
/// retransmissions, restarts, ignored messages, its clock's lateness), and the pace of
/// repetitions, from which it tells the time left when the run's repetitions are known.
/// A repetition is complete once every axis's report of it is in (the first of each; repeats
/// are the agents answering a repeated END).
class SessionView {
 public:
  /// `repetitions`: the run's, when known (0: not known, no time left is told); `history`: how
  /// many repetitions' max|e| each axis keeps.
  explicit SessionView(int repetitions = 0, std::size_t history = 12);

  /// A message of DLC_REPETITION at `now` [s, any steady origin].
  void OnRepetition(const repetition_t& message, double now);
  void OnPlantStatus(const plant_status_t& message, double now);
  /// An AXIS<axis>_REPORT message. Returns the repetition it completed (every axis's report of
  /// it in), if it did.
  std::optional<int> OnReport(int axis, const axis_report_t& message, double now);
  /// Channels whose messages could not be checked (the key file gives no key for them): their
  /// figures are shown marked unverified.
  void SetUnverified(std::set<std::string> channels) { unverified_ = std::move(channels); }
  /// Messages refused so far, e.g. "3 unsigned, 1 bad tag" ("none"), and undecodable ones.
  void SetRejected(std::string by_reason, long undecodable) {
    rejected_ = std::move(by_reason);
    undecodable_ = undecodable;
  }

  std::int64_t session() const { return session_; }
  int rep() const { return rep_; }  ///< the repetition the coordinator is at
  /// The number of axes: the plant's (PLANT_STATUS), or 0 before it is heard.
  int num_axes() const { return num_axes_; }
  /// The axes of reports heard so far and of the plant: what a watcher subscribes to.
  int axes_seen() const;

  /// The screen: a few lines, redrawn in place on a terminal.
  std::vector<std::string> Screen() const;
  /// One line for completed repetition `rep`, for output that is not a terminal.
  std::string RepetitionLine(int rep) const;

 private:
  struct AxisFigures {
    std::map<int, std::pair<double, double>> errors;  // rep -> (max|e|, rms), the last few
    std::set<int> reported;  // reps whose report is in (the last few)
  };
  void Reset(std::int64_t session);
  std::string Mark(const std::string& channel) const;
  std::string Pace() const;

  int repetitions_;
  std::size_t history_;
  std::int64_t session_ = 0;
  int rep_ = 0;
  int phase_ = 0;
  int steps_ = 0;
  double sample_time_ = 0.0;
  int mode_ = 0;
  int num_axes_ = 0;
  int last_complete_ = 0;
  std::deque<double> completed_at_;  // when the last few repetitions completed [s]
  std::vector<AxisFigures> axes_;
  plant_status_t plant_{};
  bool plant_heard_ = false;
  std::set<std::string> unverified_;
  std::string rejected_ = "none";
  long undecodable_ = 0;
};

/// `values` as a sparkline of ▁..█ on a log scale between their least and largest ("" for
/// none); a value that is not finite or not > 0 is drawn as '?'.
std::string Sparkline(const std::vector<double>& values);

}  // namespace dlc
