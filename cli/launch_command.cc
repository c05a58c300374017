#include "cli/launch_command.h"

#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli/launch_plan.h"
#include "cli/launched_processes.h"
#include "cli/lcm_url.h"
#include "dlc/common/session.h"
#include "dlc/plot/figure_file.h"
#include "dlc/scenario/process_config.h"
#include "dlc/scenario/trajectory_note.h"
#include "dlc/storage/folder_lock.h"
#include "dlc/study/study.h"
#include "dlc/transport/private_netns.h"

namespace dlc {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_signal = 0;
void RememberSignal(int signal) { g_signal = signal; }

// Multicast needs a multicast route; without one, keep the run inside a private namespace.
void KeepMulticastLocal(const std::string& lcm_url) {
  if (!IsMulticastUrl(lcm_url) || InsidePrivateNetworkNamespace() || HasMulticastRoute()) return;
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

}  // namespace

int RunLaunch(const LaunchOptions& options) {
  // Every process gets only its own file of the split, as on separate machines: the agents
  // their own axis and C_i B_i (which only the plant knows), the coordinator p, T and counts.
  const PreparedStudy study = PrepareStudy(LoadScenario(options.scenario_path, options.overrides),
                                           RefuseUnstable::kAsScenarioSays,
                                           StudyForecast::kCompute);
  const Scenario& resolved = study.scenario;
  for (const std::string& note : SparseTableNotes(resolved)) {
    std::cerr << "dlc launch: note: " << note << '\n';
  }
  if (options.plots) RequirePlotRenderer(resolved.plot_format);  // before any process starts
  // The guard, before any process starts; the coordinator gets it in its file.
  const LearningForecast& forecast = *study.forecast;
  std::cout << ForecastLine(forecast) << std::endl;
  if (forecast.diverges()) std::cerr << "dlc launch: " << ForecastWarning(forecast) << std::endl;
  KeepMulticastLocal(options.lcm_url);
  if (!options.keys_dir.empty()) CheckKeySet(options.keys_dir, resolved.num_axes());
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  RequirePrograms(bin);

  const fs::path out = fs::absolute(options.out_dir);
  // Claimed before anything in it is read or deleted (a second launch, a coordinator or dlc
  // simulate on it is refused), and handed down to this run's coordinator.
  FolderLock out_lock(out.string(), "--out");
  // The run's session, given to every process up front: nothing of another session, not even a
  // message heard before the coordinator's first START, can open the run. Resumed, it is the
  // interrupted run's (its journal's), and the agents' memory and the journal are kept.
  std::string session;
  if (options.resume) {
    const std::optional<std::string> resumed = ResumedSession(out, std::cout);
    if (!resumed) return 0;  // a completed run: nothing to resume
    session = *resumed;
  } else {
    ClearForFreshRun(out, options.force, std::cout);  // a fresh run learns from scratch
    session = std::to_string(NewSessionId());
  }
  fs::create_directories(out / "memory");
  fs::create_directories(out / "logs");
  const SplitFiles split =
      WriteSplit(options.scenario_path, options.overrides, resolved, (out / "config").string(),
                 forecast);

  std::signal(SIGINT, RememberSignal);
  std::signal(SIGTERM, RememberSignal);
  LaunchedProcesses run(PlanLaunch(options, bin, split, session));
  run.Start(out_lock);
  const LaunchOutcome outcome = run.Watch(g_signal, std::cout, std::cerr);
  const bool recorded = run.StopRecorder();
  if (outcome.how != LaunchOutcome::How::kCoordinatorEnded) {
    std::cerr << PartialResultsNote(out, run.plan().coordinator().log);
    return outcome.exit_code;
  }
  if (outcome.exit_code == 0) {
    std::cout << "dlc launch: results in " << out.string()
              << " (errors.csv, history.csv, plant_stats.csv"
              << (options.plots ? ", the plots); " : "); ") << "logs in "
              << run.plan().logs.string() << std::endl;
    if (!run.plan().lcm_log.empty() && recorded) {
      std::cout << "dlc launch: LCM log of every channel in " << run.plan().lcm_log.string()
                << " (play it again: lcm-logplayer " << run.plan().lcm_log.string()
                << "; rebuild the results from it: dlc replay " << run.plan().lcm_log.string()
                << " --config " << split.coordinator
                << (options.keys_dir.empty() ? "" : " --keys " + options.keys_dir)
                << " --out DIR)" << std::endl;
    }
  }
  return outcome.exit_code == 0 && !recorded ? 1 : outcome.exit_code;
}

}  // namespace dlc
