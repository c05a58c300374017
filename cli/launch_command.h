#pragma once

#include <string>
#include <vector>

namespace dlc {

/// What `dlc launch` runs and where it leaves the results.
struct LaunchOptions {
  std::string scenario_path;           ///< scenario YAML file
  std::vector<std::string> overrides;  ///< `--set key=value`, in order
  std::string out_dir;                 ///< results, memory/ and logs/ go here
  std::string lcm_url;                 ///< LCM provider URL; empty: LCM's default
  /// When not empty, the real `lcm-logger` records every channel of the run to this file: it
  /// starts (and is subscribed) before any dlc process and stops (SIGINT) after the last one.
  std::string lcm_log;
  /// False (--no-plots): the coordinator writes only the CSVs.
  bool plots = true;
  /// > 0: plant_server --realtime-priority (SCHED_FIFO, locked memory) for a clocked plant.
  int realtime_priority = 0;
  /// When not empty, a key set's folder (`dlc keys`): each process gets --keys DIR/<role>.key.
  std::string keys_dir;
  /// --resume: continue the interrupted run in out_dir (its journal's session, the agents'
  /// memory kept) instead of starting afresh.
  bool resume = false;
  /// --force: an out_dir holding an earlier run's results (or an interrupted one) is cleared in
  /// full and the run starts afresh; without it such a folder is refused.
  bool force = false;
};

/// `dlc launch SCENARIO [--set ...] --out DIR [--lcm-url URL] [--lcm-log FILE] [--no-plots]
/// [--realtime-priority N] [--keys DIR] [--resume | --force]`:
/// starts
/// plant_server, one axis_agent per axis and the coordinator as separate processes on this host
/// (inside a private network namespace when the host has no multicast route), waits for them and
/// leaves the coordinator's results in DIR. DIR is claimed (FolderLock) for the whole run. A
/// DIR holding an earlier run is refused, or cleared in full with --force, saying which;
/// --resume continues an interrupted one. Returns the process exit code.
int RunLaunch(const LaunchOptions& options);

}  // namespace dlc
