#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"

namespace dlc {

/// What `dlc watch` knows of one session from the messages it heard: per axis the latest
/// max|e| and rms with a short history, the plant's misses, retransmissions, restarts, ignored
/// messages and lateness, the repetition and the pace. A plain value fed decoded messages (the
/// command wires it to LCM), so that a test drives it without a network.
///
/// Which session: the one given (Options::session), else the latest that a START opened; a
/// START of another session starts the board afresh. Messages of any other session are
/// counted, never shown. Every message arrives with whether its tag was checked (`verified`):
/// an axis or the plant is marked unverified while any of its messages was not.
class WatchBoard {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    std::int64_t session = 0;   ///< the session to watch; 0: the latest started
    int total_repetitions = 0;  ///< the run's repetitions, for the time left; 0: unknown
    int history = 12;           ///< max|e| values kept per axis for the sparkline (> 0)
  };

  /// Precondition: options.history > 0 and options.total_repetitions >= 0.
  explicit WatchBoard(Options options);

  void OnRepetition(const repetition_t& message, bool verified, Clock::time_point now);
  void OnReport(const axis_report_t& message, bool verified);
  void OnPlantStatus(const plant_status_t& message, bool verified);

  /// One line per repetition finished since the last call (its reports, the plant's misses and
  /// lateness), in order, for a log or a pipe. A repetition's line is written once every axis
  /// reported it, or, for reports lost (or still travelling: they come from other senders than
  /// the coordinator's START), once the repetition after the next has started, or the run ended;
  /// the run's end adds a last line saying how it ended.
  std::vector<std::string> TakeLines();

  /// The whole view, for a terminal redrawn in place. `rejected` names the messages refused
  /// before they reached the board (by reason), e.g. "none" or "3 bad tag".
  std::string Screen(Clock::time_point now, const std::string& rejected) const;

  /// The session watched; 0 before any.
  std::int64_t session() const { return session_; }
  /// True once the watched session's coordinator said STOP or ABORT.
  bool ended() const { return ended_; }
  /// Messages of another session than the one watched (none is counted before the first START:
  /// until then there is no session to tell them from).
  long other_session_messages() const { return other_session_; }

 private:
  struct Axis {
    int rep = 0;  // the latest repetition reported
    double max_abs_error = 0.0;
    double rms_error = 0.0;
    int held = 0;                   // of that repetition
    std::deque<double> history;     // max|e|, oldest first
    bool unverified = false;
  };

  struct Reported {
    double max_abs_error = 0.0;
    double rms_error = 0.0;
    int held = 0;
  };

  bool Watches(std::int64_t session);
  void WriteFinishedLines();
  int KnownAxes() const;
  void Reset(std::int64_t session);
  std::string RepetitionLine(int rep, const std::map<int, Reported>& reports) const;
  std::string TimeLeft(Clock::time_point now) const;
  std::string Sparkline(const std::deque<double>& values) const;

  Options options_;
  std::int64_t session_ = 0;
  int rep_ = 0;           // the repetition started last
  int line_rep_ = 0;      // the last repetition a line was written for
  std::int8_t phase_ = 0;
  std::int8_t mode_ = 0;
  int steps_ = 0;
  double sample_time_ = 0.0;
  bool ended_ = false;
  bool coordinator_unverified_ = false;
  // When each repetition started, for the pace: (rep, time) of the first and the latest.
  int first_timed_rep_ = 0;
  Clock::time_point first_start_{}, latest_start_{};
  std::map<int, Axis> axes_;
  std::map<int, std::map<int, Reported>> unwritten_;  // by repetition, by axis
  bool have_status_ = false;
  plant_status_t status_{};
  bool plant_unverified_ = false;
  long other_session_ = 0;
  std::vector<std::string> lines_;
};

}  // namespace dlc
