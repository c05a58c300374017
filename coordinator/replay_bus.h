#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "dlc/transport/authenticating_bus.h"
#include "dlc/transport/bus.h"
#include "dlc/transport/lcm_log_bus.h"

namespace dlc {

/// A recorded run (an lcm-logger log) as the bus the coordinator runs on for `dlc replay`: the
/// log played back in its own time (LcmLogBus), and with a key set every message's tag checked
/// as the live coordinator checked it (AuthenticatingBus, its clock the log's, so that a
/// message is judged against the moment it was recorded). Every message refused, for its
/// authentication or because it does not decode, is named with its place in the log on `say`
/// ("LOG: event N at byte B on CHANNEL: refused (bad tag), left out") and counted; it never
/// reaches the coordinator.
class ReplayBus {
 public:
  /// Opens `log_path` (throws as LcmLogBus does); `policy` the coordinator's keys, or none.
  /// `say` must outlive the bus.
  ReplayBus(const std::string& log_path, std::optional<AuthPolicy> policy, std::ostream& say);

  /// The bus to subscribe and publish on (what is published goes nowhere).
  Bus& bus() { return *outer_; }
  const Bus& bus() const { return *outer_; }
  /// The log underneath: where it is, whether it ran out or was cut short.
  const LcmLogBus& log() const { return log_; }

  /// Messages refused so far, every reason.
  long refused() const { return refused_; }

  /// Asked after each event, once the bus's own checks passed it: why the endpoint refused the
  /// event's message ("" when it did not), so that it is named and counted like the others.
  /// E.g. the coordinator's check that a report's figures are those of its samples, which is
  /// all that stands between a log without keys and a tampered report.
  void AlsoNameRefusalsOf(std::function<std::string()> refusal) { endpoint_refusal_ = std::move(refusal); }

 private:
  // After each event: names it when the checks above refused it.
  void NameRefusal(const LogEventPlace& place);

  LcmLogBus log_;
  std::unique_ptr<AuthenticatingBus> auth_;
  Bus* outer_ = nullptr;
  std::ostream& say_;
  AuthRejections seen_;  // the rejections counted up to the last event
  long undecodable_ = 0;
  long refused_ = 0;
  std::function<std::string()> endpoint_refusal_;
};

/// One session found in a log: its repetitions and what its coordinator announced.
struct LoggedSession {
  std::int64_t session = 0;
  int repetitions = 0;  ///< the highest repetition its coordinator ended (END)
  int steps = 0;        ///< p
  double sample_time = 0.0;  ///< T [s]
  std::int8_t mode = 0;      ///< repetition_t's
};

/// The sessions whose coordinator wrote on DLC_REPETITION in the log at `log_path`, in the order
/// first heard; with `policy` only what its key checks as authentic counts. Throws as
/// LcmLogBus does.
std::vector<LoggedSession> SessionsInLog(const std::string& log_path,
                                         const std::optional<AuthPolicy>& policy);

/// "session 123 (5 repetitions), session 456 (3 repetitions)".
std::string DescribeSessions(const std::vector<LoggedSession>& sessions);

}  // namespace dlc
