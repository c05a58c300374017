#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <optional>

#include "dlc/app/command_line.h"
#include "dlc/protocol/role.h"
#include "dlc/transport/authenticating_bus.h"
#include "dlc/transport/bus.h"

namespace dlc {

/// What plant_server, axis_agent and coordinator share in main(): the options every process of
/// a run takes alike, how a run's end is reported and which exit code it gives. The exit codes,
/// the parsing and RunReportingErrors are those of every program (dlc/app/command_line.h).

/// The command-line options common to the run's processes. They must all be given the same
/// scenario and --set options (dlc launch does so).
struct ProcessOptions {
  std::string scenario_path;           ///< --scenario: the scenario file (the whole study)
  std::string config_path;             ///< --config: the process's file of a dlc split
  std::vector<std::string> overrides;  ///< --set key=value, in the order given
  std::string lcm_url;                 ///< empty: LCM's default (or $LCM_DEFAULT_URL)
  double peer_timeout_seconds = 10.0;  ///< --peer-timeout: how long a silent peer is waited for [s]
  /// --session: the run's id. The coordinator uses it; the plant and the agents accept no other.
  /// 0 (the default): the coordinator draws one, the others adopt the first they hear.
  int64_t session = 0;
  /// --keys: this process's key file of a `dlc keys` set; empty: nothing is signed or checked.
  std::string keys_path;

  /// Adds --scenario or --config (one of them; --set only with --scenario), --set
  /// (repeatable), --lcm-url, --peer-timeout, --session and --keys to `app`, bound to these
  /// fields.
  void AddTo(CLI::App& app);
  /// After parsing: "" when --scenario or --config was given, else the usage error's text
  /// saying what to give (ending "(see <program> --help)").
  std::string MissingInput(const std::string& program) const;

  /// The policy of --keys for a process of `role` in a run of `num_axes` axes (0: not known
  /// here), or nullopt without --keys. Throws std::runtime_error for a file that is missing,
  /// readable by others, malformed, another role's or another run size's.
  std::optional<AuthPolicy> KeysFor(const Role& role, int num_axes) const;

  /// --peer-timeout as the protocol clock's duration.
  BusClock::duration peer_timeout() const;
};

/// Tells the allocator to keep freed memory for reuse (glibc: no trimming below 64 MiB, no
/// mmap below 32 MiB) instead of giving it back to the kernel after every repetition. A
/// process that builds a file, a history or a report of p numbers each repetition otherwise
/// faults the same pages in again every time: at p = 1000 that was most of an agent's writes'
/// cost (bench/agent_store_bench). Call once, early in main().
void KeepFreedMemory();

/// Listens on the repetition channel beside the endpoint and says on stderr, once,
/// "<who>: two coordinators are writing DLC_REPETITION: ..." when a second coordinator writes
/// there (dlc/protocol/coordinator_census.h). Precondition: `bus` outlives its loop's last run.
void NameSecondCoordinator(Bus& bus, const std::string& who);

/// `failure` (an endpoint's failure(), "<who>: WHY") in the form of every program's error line,
/// "<who>: error: WHY" (docs/cli.md); a failure not starting with "<who>: " gets it in front.
std::string ErrorLine(const std::string& who, const std::string& failure);

/// Reports on stderr how an endpoint's run ended: one line with `summary`, the bus's count of
/// undecodable messages, the messages its keys refused (by reason) and any receive faults
/// injected by $DLC_LCM_FAULTS; then
/// "<who>: interrupted" or `failure` as ErrorLine(who, failure), if either. Returns kExitInterrupted, kExitFailed, or 0
/// when the endpoint finished without failure.
int ReportEndOfRun(const std::string& who, const Bus& bus, const std::string& summary,
                   bool interrupted, const std::string& failure);

}  // namespace dlc
