#include "cli/launch_command.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/child_process.h"
#include "cli/lcm_recorder.h"
#include "cli/lcm_url.h"
#include "dlc/study/study.h"
#include "dlc/records/run_folder.h"
#include "dlc/records/run_journal.h"
#include "dlc/storage/folder_lock.h"
#include "dlc/scenario/yaml_view.h"  // Join
#include "dlc/scenario/process_config.h"
#include "dlc/scenario/trajectory_note.h"
#include "dlc/plot/figure_file.h"
#include "dlc/transport/private_netns.h"
#include "dlc/protocol/key_set.h"
#include "dlc/common/session.h"

namespace dlc {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_signal = 0;
void RememberSignal(int signal) { g_signal = signal; }

/// Echoes and logs what the coordinator printed; returns false at end of file.
bool Forward(ChildProcess& coordinator, std::ofstream& log) {
  char buffer[4096];
  const ssize_t n = ::read(coordinator.stdout_pipe, buffer, sizeof buffer);
  if (n <= 0) return false;
  std::cout.write(buffer, n);
  std::cout.flush();
  log.write(buffer, n);
  log.flush();
  return true;
}

/// After a run that did not finish: the coordinator keeps the repetitions done (errors.csv,
/// history.csv, no plots) when it is stopped; say so, or that there are none, and how to go on.
void SayWhereThePartialResultsAre(const fs::path& out, const std::string& coordinator_log) {
  if (fs::exists(out / "errors.csv")) {
    std::cerr << "dlc launch: partial results (the repetitions done) in "
              << (out / "errors.csv").string() << " and " << (out / "history.csv").string()
              << "; see " << coordinator_log << "\n";
  } else {
    std::cerr << "dlc launch: no repetition completed, no results\n";
  }
  if (fs::exists(out / kRunJournalFileName)) {
    std::cerr << "dlc launch: to continue the run where it stopped: dlc launch --resume with the "
                 "same arguments (--out " << out.string() << ")\n";
  }
}

/// Makes the claimed folder `out` ready for a fresh run, saying what it did. An empty folder
/// is. One holding only a dlc run's files (results, plots, memory/, logs/, config/) is cleared
/// in full, but one holding results (or an interrupted run's journal) only with `force`: else it
/// is refused, naming --resume or --force. Anything else in it is refused: nothing is deleted
/// that dlc did not write.
void ClearForFreshRun(const fs::path& out, bool force) {
  std::vector<std::string> ours;
  std::vector<std::string> foreign;
  for (const fs::directory_entry& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    const bool of_a_run = entry.is_directory()
                              ? name == "memory" || name == "logs" || name == "config"
                              : entry.is_regular_file() && IsRunResultName(name);
    (of_a_run ? ours : foreign).push_back(name);
  }
  std::sort(ours.begin(), ours.end());
  std::sort(foreign.begin(), foreign.end());
  const std::string where = "dlc launch: --out " + out.string();
  if (!foreign.empty()) {
    throw std::runtime_error(where + " holds " + Join(foreign) +
                             ", not of a dlc run: give an empty or new folder (nothing was "
                             "deleted)");
  }
  if (ours.empty()) return;
  if (!force && fs::exists(out / kRunJournalFileName)) {
    throw std::runtime_error(where + " holds an interrupted run (" + kRunJournalFileName +
                             "): continue it with dlc launch --resume and the same arguments, "
                             "or add --force to delete it and run afresh");
  }
  if (!force && HoldsRunResults(out.string())) {
    throw std::runtime_error(where + " holds the results of an earlier run (" + Join(ours) +
                             "): give another --out, or add --force to delete them and run "
                             "afresh");
  }
  for (const std::string& name : ours) fs::remove_all(out / name);
  std::cout << "dlc launch: " << (force ? "--force: " : "") << "cleared " << out.string()
            << " of an earlier run (deleted " << Join(ours) << ")" << std::endl;
}

}  // namespace

int RunLaunch(const LaunchOptions& options) {
  const std::string& lcm_url = options.lcm_url;
  // Every process gets only its own file of the split, as on separate machines: the agents
  // their own axis and C_i B_i (which only the plant knows), the coordinator p, T and counts.
  const PreparedStudy study = PrepareStudy(LoadScenario(options.scenario_path, options.overrides));
  const Scenario& resolved = study.scenario;
  for (const std::string& note : SparseTableNotes(resolved)) {
    std::cerr << "dlc launch: note: " << note << '\n';
  }
  if (options.plots) RequirePlotRenderer(resolved.plot_format);  // before any process starts
  // The guard, before any process starts; the coordinator gets it in its file.
  const LearningForecast forecast = ForecastStudy(resolved, *study.plant);
  std::cout << ForecastLine(forecast) << std::endl;
  if (forecast.diverges()) std::cerr << "dlc launch: " << ForecastWarning(forecast) << std::endl;

  // Multicast needs a multicast route; without one, keep the run inside a private namespace.
  if (IsMulticastUrl(lcm_url) && !InsidePrivateNetworkNamespace() && !HasMulticastRoute()) {
    const std::string why = EnterPrivateNetworkNamespace();
    if (!why.empty()) {
      throw std::runtime_error(
          "this host has no multicast route for LCM (ip route show 224.0.0.0/4 is "
          "empty) and " + why + "; fix: run as root, or add one: sudo ip route add 224.0.0.0/4 "
          "dev lo");
    }
    std::cout << "dlc launch: no multicast route on this host: running inside a private network "
                 "namespace" << std::endl;
  }

  // Every role's key, checked before anything starts: a wrong set fails here in one line, not
  // as processes that cannot hear each other.
  if (!options.keys_dir.empty()) {
    std::vector<Role> roles = {Role::Coordinator(), Role::Plant()};
    for (int i = 0; i < resolved.num_axes(); ++i) roles.push_back(Role::Axis(i));
    const std::int64_t key_set =
        LoadAuthPolicy(KeyPath(options.keys_dir, roles.front()), roles.front(),
                       resolved.num_axes()).key_set;
    for (const Role& role : roles) {
      const std::string path = KeyPath(options.keys_dir, role);
      if (LoadAuthPolicy(path, role, resolved.num_axes()).key_set != key_set) {
        throw std::runtime_error(path + " is of another key set than " +
                                 KeyPath(options.keys_dir, roles.front()) +
                                 ": give every process a file of one `dlc keys` run");
      }
    }
  }

  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  for (const char* program : {"plant_server", "axis_agent", "coordinator"}) {
    if (!fs::exists(bin / program)) {
      throw std::runtime_error((bin / program).string() +
                               " not found; build it: cmake --build <build dir> --target " +
                               program);
    }
  }
  const fs::path out = fs::absolute(options.out_dir);
  // Claimed before anything in it is read or deleted (a second launch, a coordinator or dlc
  // simulate on it is refused), and handed down to this run's coordinator.
  FolderLock out_lock(out.string(), "--out");
  const fs::path memory = out / "memory";
  const fs::path logs = out / "logs";
  // The run's session, given to every process up front: nothing of another session, not even a
  // message heard before the coordinator's first START, can open the run. Resumed, it is the
  // interrupted run's (its journal's), and the agents' memory and the journal are kept.
  std::string session;
  if (options.resume) {
    const fs::path journal = out / kRunJournalFileName;
    if (!fs::exists(journal) && fs::exists(out / kRunCompletedFileName)) {
      std::cout << "dlc launch: " << out.string() << " holds a completed run ("
                << kRunCompletedFileName << "): nothing to resume; its results are left as they "
                << "are" << std::endl;
      return 0;
    }
    if (!fs::exists(journal)) {
      throw std::runtime_error("dlc launch --resume: " + out.string() +
                               " holds no interrupted run (no " + kRunJournalFileName +
                               "): run without --resume to start one");
    }
    session = std::to_string(RunJournal::RecordedRun(journal.string()).session);
    std::cout << "dlc launch: resuming the run in " << out.string() << " (session " << session
              << ")" << std::endl;
  } else {
    ClearForFreshRun(out, options.force);  // a fresh run learns from scratch
    session = std::to_string(NewSessionId());
  }
  fs::create_directories(memory);
  fs::create_directories(logs);
  const SplitFiles split =
      WriteSplit(options.scenario_path, options.overrides, resolved, (out / "config").string(),
                 forecast);

  auto common = [&](const std::string& program, const std::string& config, const Role& role) {
    std::vector<std::string> argv = {(bin / program).string(), "--config", config, "--session",
                                     session};
    if (!lcm_url.empty()) {
      argv.push_back("--lcm-url");
      argv.push_back(lcm_url);
    }
    if (!options.keys_dir.empty()) {
      argv.push_back("--keys");
      argv.push_back(KeyPath(options.keys_dir, role));
    }
    return argv;
  };

  std::signal(SIGINT, RememberSignal);
  std::signal(SIGTERM, RememberSignal);
  // The recorder first, subscribed before any dlc process publishes; it is stopped last.
  std::vector<ChildProcess> recorder;
  const fs::path lcm_log =
      options.lcm_log.empty() ? fs::path() : fs::absolute(options.lcm_log).lexically_normal();
  if (!lcm_log.empty()) {
    recorder.push_back({"lcm-logger", (logs / "lcm-logger.log").string()});
    StartRecorder(recorder.front(), lcm_url, lcm_log);
  }
  std::vector<ChildProcess> children;
  children.reserve(resolved.num_axes() + 2);
  children.push_back({"plant_server", (logs / "plant_server.log").string()});
  std::vector<std::string> plant_argv = common("plant_server", split.plant, Role::Plant());
  if (options.realtime_priority > 0) {
    plant_argv.insert(plant_argv.end(),
                      {"--realtime-priority", std::to_string(options.realtime_priority)});
  }
  Spawn(children.back(), plant_argv, false);
  for (int i = 0; i < resolved.num_axes(); ++i) {
    const std::string name = "axis_agent" + std::to_string(i);
    children.push_back({name, (logs / (name + ".log")).string()});
    std::vector<std::string> argv = common("axis_agent", split.axes[i], Role::Axis(i));
    argv.insert(argv.end(), {"--memory", memory.string()});
    Spawn(children.back(), argv, false);
  }
  children.push_back({"coordinator", (logs / "coordinator.log").string()});
  std::vector<std::string> coordinator_argv =
      common("coordinator", split.coordinator, Role::Coordinator());
  coordinator_argv.insert(coordinator_argv.end(), {"--out", out.string()});
  if (!options.plots) coordinator_argv.push_back("--no-plots");
  out_lock.HandDown(true);  // to the coordinator only, which writes the results
  Spawn(children.back(), coordinator_argv, true);
  out_lock.HandDown(false);
  const size_t coordinator_index = children.size() - 1;

  std::ofstream coordinator_log(children[coordinator_index].log, std::ios::app);
  bool pipe_open = true;
  int result = -1;
  while (result < 0) {
    if (g_signal != 0) {
      std::cerr << "dlc launch: interrupted; stopping every process\n";
      StopAll(children);
      StopRecorder(recorder);
      SayWhereThePartialResultsAre(out, children[coordinator_index].log);
      return 130;
    }
    if (pipe_open) {
      pollfd fd{children[coordinator_index].stdout_pipe, POLLIN, 0};
      if (::poll(&fd, 1, 100) > 0) pipe_open = Forward(children[coordinator_index], coordinator_log);
    } else {
      ::usleep(50000);
    }
    ChildProcess* ended = nullptr;
    while (Reap(children, &ended)) {
      ChildProcess& coordinator = children[coordinator_index];
      if (ended == &coordinator) {
        while (pipe_open) pipe_open = Forward(coordinator, coordinator_log);
        result = ExitCode(coordinator.status);
        if (result != 0) {
          std::cerr << "dlc launch: coordinator " << DescribeExitStatus(coordinator.status) << "; see "
                    << coordinator.log << ":\n" << Tail(coordinator.log, 5);
        }
        break;
      }
      if (ended->status != 0) {
        std::cerr << "dlc launch: " << ended->name << " " << DescribeExitStatus(ended->status)
                  << "; stopping the others. See " << ended->log << ":\n"
                  << Tail(ended->log, 5);
        StopAll(children);
        StopRecorder(recorder);
        SayWhereThePartialResultsAre(out, children[coordinator_index].log);
        return ExitCode(ended->status) != 0 ? ExitCode(ended->status) : 1;
      }
    }
  }
  // The coordinator's STOP ends the others; give them a moment, then make sure.
  WaitAll(children, 3);
  StopAll(children);
  ::close(children[coordinator_index].stdout_pipe);
  const bool recorded = StopRecorder(recorder);
  if (result == 0) {
    std::cout << "dlc launch: results in " << out.string() << " (errors.csv, history.csv, plant_stats.csv"
              << (options.plots ? ", the plots); " : "); ")
              << "logs in " << logs.string() << std::endl;
    if (!lcm_log.empty() && recorded) {
      std::cout << "dlc launch: LCM log of every channel in " << lcm_log.string()
                << " (replay: lcm-logplayer " << lcm_log.string() << ")" << std::endl;
    }
  }
  return result == 0 && !recorded ? 1 : result;
}

}  // namespace dlc
