#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cli/child_process.h"

namespace dlc {

/// Starts the real lcm-logger as `recorder` (its name and log set by the caller), recording
/// every channel of `lcm_url` to `log_file`, at the lowest real-time priority so that it keeps
/// up on a busy host. On udpm it waits (at most 10 s) until lcm-logger is subscribed, so that it
/// sees the run's first message. Throws std::runtime_error, saying how to fix it, when
/// lcm-logger is missing, cannot write `log_file`, ends or does not subscribe in time.
void StartRecorder(ChildProcess& recorder, const std::string& lcm_url,
                   const std::filesystem::path& log_file);

/// Stops lcm-logger the way a user does (SIGINT: it writes what it holds and closes the log),
/// to be called after every dlc process has ended. `recorder` holds the lcm-logger started with
/// StartRecorder(), or nothing (no recording: returns true). Returns false, saying why on
/// stderr, if it did not end cleanly.
bool StopRecorder(std::vector<ChildProcess>& recorder);

}  // namespace dlc
