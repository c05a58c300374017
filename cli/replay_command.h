#pragma once

#include <string>
#include <vector>

namespace dlc {

/// What `dlc replay` rebuilds, and from what.
struct ReplayOptions {
  std::string log;                     ///< the LCM log (lcm-logger's, dlc launch --lcm-log)
  std::string out_dir;                 ///< the run folder to write
  std::string config_path;             ///< the run's coordinator.yaml (dlc split, dlc launch)
  std::string scenario_path;           ///< or its scenario
  std::vector<std::string> overrides;  ///< `--set key=value` with the scenario, in order
  /// A key set's folder (its coordinator.key is used) or the coordinator's key file: every
  /// record's tag is checked.
  std::string keys_dir;
  std::string session;                 ///< the session to rebuild; empty: the log's only one
  bool plots = true;                   ///< false (--no-plots): only the CSVs
  bool force = false;                  ///< clear an earlier run's results in out_dir first
};

/// `dlc replay LOG --out DIR (--config FILE | --scenario S [--set ...]) [--keys DIR]
/// [--session S] [--no-plots] [--force]`: rebuilds a run's folder (errors.csv, history.csv,
/// plant_stats.csv, the plots) from an LCM log of it, by running the run's own coordinator on the
/// log instead of on LCM (coordinator --replay, in the folder of this dlc): the same code writes
/// the same records. With --keys, every record's tag is checked with DIR/coordinator.key; what
/// is refused is named with its place in the log and left out. Replaces this process by the
/// coordinator, whose exit code is dlc replay's: 0, kExitPartial when the log ends before the
/// run did, 1 or 2 as every program. Throws std::runtime_error when the coordinator is missing
/// or neither --config nor --scenario is given.
[[noreturn]] void RunReplay(const ReplayOptions& options);

/// The coordinator's command line for `options`, with the coordinator at `coordinator`.
std::vector<std::string> ReplayCommand(const ReplayOptions& options,
                                       const std::string& coordinator);

}  // namespace dlc
