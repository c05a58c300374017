#pragma once

#include <string>
#include <vector>

namespace dlc {

/// `dlc launch SCENARIO [--set ...] --out DIR [--lcm-url URL]`: starts plant_server, one
/// axis_agent per axis and the coordinator as separate processes on this host (inside a private
/// network namespace when the host has no multicast route), waits for them and leaves the
/// coordinator's results in DIR. Returns the process exit code.
int RunLaunch(const std::string& scenario_path, const std::vector<std::string>& overrides,
              const std::string& out_dir, const std::string& lcm_url);

}  // namespace dlc
