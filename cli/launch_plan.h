#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cli/launch_command.h"
#include "dlc/scenario/process_config.h"

namespace dlc {

/// One program `dlc launch` starts: its name, command line and log.
struct LaunchedProgram {
  std::string name;               ///< plant_server, axis_agent<i>, coordinator
  std::vector<std::string> argv;  ///< argv[0] the program's path
  std::string log;                ///< <out>/logs/<name>.log
};

/// What `dlc launch` starts, decided before anything starts: every program's command line,
/// from the options, the split files and the run's session. The plant first, then the agents by
/// axis, the coordinator last (it writes the results; its --out is handed down to it).
struct LaunchPlan {
  std::filesystem::path out;      ///< --out, absolute
  std::filesystem::path memory;   ///< out/memory: the agents' --memory
  std::filesystem::path logs;     ///< out/logs: every program's log
  std::filesystem::path lcm_log;  ///< --lcm-log, absolute; empty: no recording
  std::string lcm_url;            ///< the LCM provider; empty: LCM's default
  std::string session;            ///< given to every program with --session
  std::vector<LaunchedProgram> programs;

  const LaunchedProgram& coordinator() const { return programs.back(); }
};

/// The plan for `options` (its out_dir made absolute) with the programs in `bin`, the files of
/// `split` and `session`. Every program gets --config, --session, --lcm-url (when given) and
/// --keys <keys_dir>/<role>.key (when given); the plant --realtime-priority (when > 0), each
/// agent --memory, the coordinator --out and --no-plots (without plots).
LaunchPlan PlanLaunch(const LaunchOptions& options, const std::filesystem::path& bin,
                      const SplitFiles& split, const std::string& session);

/// Checks that plant_server, axis_agent and coordinator are in `bin`; throws
/// std::runtime_error naming the missing one and the build command otherwise.
void RequirePrograms(const std::filesystem::path& bin);

/// Checks every role's key in `keys_dir` (the coordinator, the plant, `num_axes` axes): each
/// must load and be of one key set, so that a wrong set fails in one line before anything
/// starts, not as processes that cannot hear each other. Throws std::runtime_error (or the
/// loader's error) naming the file.
void CheckKeySet(const std::string& keys_dir, int num_axes);

/// Makes the claimed folder `out` ready for a fresh run, saying what it did on `say`. An empty
/// folder is. One holding only a dlc run's files (results, plots, memory/, logs/, config/) is
/// cleared in full, but one holding results (or an interrupted run's journal) only with
/// `force`: else it is refused, naming --resume or --force. Anything else in it is refused:
/// nothing is deleted that dlc did not write. Throws std::runtime_error for a refusal.
void ClearForFreshRun(const std::filesystem::path& out, bool force, std::ostream& say);

/// The session of the interrupted run in `out` (its journal's), for --resume, saying so on
/// `say`; nullopt, saying so, when `out` holds a completed run (nothing to resume). Throws
/// std::runtime_error when `out` holds no interrupted run, RunJournalError for a damaged
/// journal.
std::optional<std::string> ResumedSession(const std::filesystem::path& out, std::ostream& say);

/// What a run that did not finish leaves, for the user: where the partial results (the
/// repetitions done) are, or that there are none, and how to continue when the journal is there.
std::string PartialResultsNote(const std::filesystem::path& out,
                               const std::string& coordinator_log);

}  // namespace dlc
