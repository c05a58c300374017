// coordinator --config coordinator.yaml --out DIR [--no-plots] [--lcm-url URL] [--peer-timeout S]
// coordinator --scenario S [--set key=value]... --out DIR [--no-plots] [...]
//
// Says when each repetition starts and ends, collects the agents' reports, prints one progress
// line per repetition and writes DIR/errors.csv, DIR/history.csv and the plots, like
// `dlc simulate` (with --no-plots only the CSVs). Knows nothing of
// dynamics or learning (see repetition_coordinator.h).
//
// Crash-proof: each repetition's reports go to DIR/coordinator.journal (durably) and its rows
// to the CSVs before the next repetition starts. Killed and started again with the same
// arguments (--session too, or none), it resumes the run from the first repetition not fully
// recorded (run_journal.h). Once the run has ended and its results are written, the journal
// gives way to DIR/coordinator.completed: started again then, the coordinator says the run is
// complete and leaves its results alone (exit 0); --force deletes them and runs again.
//
// One process per folder: DIR is claimed (dlc/storage/folder_lock.h) before anything is read or
// written there, so a second coordinator on it is refused at start, naming the first's PID,
// and a read-only folder or a full disk is found before repetition 1.
//
// coordinator --replay LOG --config coordinator.yaml --out DIR [--keys coordinator.key] [--session S]
// (what `dlc replay` runs) rebuilds DIR from an LCM log of the run instead: the same coordinator,
// driven by the messages the log holds in the log's own time (replay_bus.h), writes the same
// records. Exit 0 when the log holds the whole run, kExitPartial (3) when it ends before.
#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "coordinator/repetition_coordinator.h"
#include "coordinator/replay_bus.h"
#include "coordinator/serial_worker.h"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/protocol_mode_wire.h"
#include "dlc/records/run_folder.h"
#include "dlc/records/run_record.h"
#include "dlc/scenario/yaml_view.h"  // Join
#include "dlc/scenario/process_config.h"
#include "dlc/common/run_limits.h"
#include "dlc/scenario/scenario.h"
#include "dlc/scenario/scenario_readers.h"
#include "dlc/common/text_format.h"
#include "dlc/plot/figure_file.h"
#include "dlc/protocol/outboxes.h"
#include "dlc/common/session.h"
#include "dlc/protocol/wiring.h"
#include "dlc/transport/endpoint_driver.h"
#include "dlc/transport/process_bus.h"
#include "dlc/app/process_main.h"

namespace dlc {
namespace {

// What the plant said of the whole run on its last PLANT_STATUS, with the run's protocol.
PlantRunStats PlantRunStatsOf(const plant_status_t& plant, const ProtocolSpec& protocol) {
  PlantRunStats stats;
  stats.mode = ToString(protocol.mode);
  stats.time_scale = protocol.time_scale;
  stats.retransmissions = plant.retransmissions;
  stats.restarts = plant.restarts;
  stats.misses = plant.total_misses;
  stats.overruns = plant.overruns;
  stats.steps_timed = plant.steps_timed;
  stats.lateness_p50 = plant.lateness_p50;
  stats.lateness_p99 = plant.lateness_p99;
  stats.lateness_max = plant.lateness_max;
  stats.ignored = plant.ignored_messages;
  return stats;
}

// The run the coordinator announces: its file's (or scenario's) figures, and `session` (0: the
// journal's, or a new one).
RunSpec RunSpecOf(const CoordinatorConfig& config, int64_t session) {
  RunSpec run;
  run.session = session;
  run.num_axes = config.num_axes;
  run.steps = config.steps();
  run.repetitions = config.repetitions;
  run.tolerance = config.tolerance;
  run.sample_time = config.sample_time;
  run.mode = config.protocol.mode;
  run.limits = config.limits;
  return run;
}

// The plant clock's figures, after a clocked run.
std::string PlantClockLine(const PlantRunStats& stats) {
  return "plant clock: " + std::to_string(stats.steps_timed) + " steps timed, lateness p50 " +
         FormatNumber(stats.lateness_p50 * 1e6, 4) + " us, p99 " +
         FormatNumber(stats.lateness_p99 * 1e6, 4) + " us, max " +
         FormatNumber(stats.lateness_max * 1e6, 4) + " us, overruns " +
         std::to_string(stats.overruns) + "; inputs missed " + std::to_string(stats.misses);
}

// A session of the log for --replay: --session's, or the only one; else an error naming those
// found (with their repetitions) and how to pick one. The log's p, T and mode must be `run`'s.
int64_t ReplayedSession(const std::string& log, const std::optional<AuthPolicy>& keys,
                        const RunSpec& run) {
  const std::vector<LoggedSession> sessions = SessionsInLog(log, keys);
  const std::string keyed = keys ? " authentic (signed in the key set of --keys)" : "";
  if (sessions.empty()) {
    throw std::runtime_error(log + ": no" + keyed + " message of a coordinator on " +
                             RepetitionChannel() +
                             ": not the recording of a run (record one with dlc launch --lcm-log)");
  }
  const LoggedSession* chosen = nullptr;
  for (const LoggedSession& s : sessions) {
    if (run.session == 0 ? sessions.size() == 1 : s.session == run.session) chosen = &s;
  }
  if (chosen == nullptr) {
    throw std::runtime_error(
        log + (run.session == 0 ? " holds " + std::to_string(sessions.size()) + " sessions: "
                                : " holds no session " + std::to_string(run.session) + ", only ") +
        DescribeSessions(sessions) + "; pick one with --session");
  }
  if (chosen->steps != run.steps || chosen->sample_time != run.sample_time ||
      chosen->mode != WireMode(run.mode)) {
    throw std::runtime_error(
        log + ": session " + std::to_string(chosen->session) + " runs p = " +
        std::to_string(chosen->steps) + ", T = " + FormatShortest(chosen->sample_time) + " s, " +
        WireModeName(chosen->mode) + ", not this file's p = " + std::to_string(run.steps) +
        ", T = " + FormatShortest(run.sample_time) + " s, " + ToString(run.mode) +
        ": give the coordinator file (or scenario) of the run that was recorded");
  }
  return chosen->session;
}

// The run on `bus` into `folder`, from the folder's start to its results: the coordinator's
// whole life once it knows what to run and where. `replay` is set when the bus plays a log back
// (--replay): the same records are built from the messages it holds, and a log that ends before
// the run did gives partial results (kExitPartial).
int Coordinate(const CoordinatorConfig& config, Bus& bus, RunFolder& folder, const RunSpec& asked,
               const RepetitionCoordinator::Options& options, bool force, bool no_plots,
               ReplayBus* replay) {
  const std::string who = replay != nullptr ? "dlc replay" : "coordinator";
  const std::string& out_dir = folder.dir();
  const std::string errors_csv = folder.errors_csv();
  const std::string history_csv = folder.history_csv();
  BusCoordinatorOutbox outbox(bus);
  if (force) {
    const std::vector<std::string> deleted = folder.Clear();
    std::cerr << who << ": --force: "
              << (deleted.empty() ? "no earlier results in " + out_dir
                                  : "deleted " + Join(deleted) + " in " + out_dir)
              << std::endl;
  }
  RunFolder::Beginning beginning = folder.Begin(asked, config.axis_labels);
  if (beginning.completed) {
    std::cerr << who << ": " << folder.CompletedNote(*beginning.completed, asked.repetitions)
              << std::endl;
    return beginning.completed->exit_code;
  }
  const RepetitionCoordinator::Run& run = folder.run();
  RunRecord& record = beginning.record;

  EndpointDriver<RepetitionCoordinator> driver(bus);
  WireCoordinator(driver, run.num_axes);
  std::cerr << who << ": " << config.name << ", session " << run.session << ", " << run.num_axes
            << " axes, p = " << run.steps << ", T = " << run.sample_time << " s, "
            << ToString(run.mode) << ", LCM " << bus.url() << '\n';
  // The guard dlc split computed (the coordinator knows nothing of the plant).
  if (!config.forecast.empty()) std::cerr << who << ": " << config.forecast << '\n';
  if (!config.forecast_warning.empty()) {
    std::cerr << who << ": " << config.forecast_warning << '\n';
  }
  if (folder.recorded() > 0) {
    std::cerr << who << ": resuming from " << folder.journal_path() << ": " << folder.recorded()
              << " of " << run.repetitions << " repetitions recorded" << std::endl;
  }
  MissWarning miss_warning;
  // Off the critical path: repetition j is recorded in the journal (its block and the block's
  // fdatasync) on a thread of its own once START(j + 1) is out, while the event loop goes on
  // with j + 1, and it is durable before START(j + 2) (docs/protocol.md §5.4: what a crash or a
  // power cut takes of it meanwhile, the agents answer again). Its CSV rows and progress line
  // follow on a second thread, which the journal's waits for only before handing it j + 1's:
  // the rows need not be durable (a resumed coordinator writes them again from the journal),
  // so formatting them holds up no START.
  SerialWorker row_writer;      // first: the journal's jobs hand it theirs
  SerialWorker journal_writer;
  RepetitionCoordinator::Options recording = options;
  recording.before_end_or_next_start = [&journal_writer] { journal_writer.Wait(); };
  RepetitionCoordinator coordinator(
      run, outbox, recording,
      [&](const std::vector<AxisRepetitionReport>& done) {
        journal_writer.Post([&, reports = done]() mutable {
          folder.RecordInJournal(reports);
          row_writer.Wait();  // j - 1's rows: at most one repetition's rows behind
          row_writer.Post([&, reports = std::move(reports)] {
            folder.AppendRows(reports);
            std::cout << ProgressLine(reports, config.repetitions, config.axis_labels)
                      << std::endl;
            // On stdout, beside the progress lines: dlc launch shows the coordinator's stdout.
            if (const std::string warning = miss_warning.Check(reports); !warning.empty()) {
              std::cout << who << ": " << warning << std::endl;
            }
          });
        });
      },
      bus.Now(), std::move(record.repetitions));
  driver.Attach(&coordinator);
  if (replay != nullptr) {
    // A report the coordinator refuses for what it says is named like one the keys refuse.
    replay->AlsoNameRefusalsOf([&coordinator, rejected = int64_t{0}]() mutable -> std::string {
      if (coordinator.ignored().rejected == rejected) return "";
      rejected = coordinator.ignored().rejected;
      return "its figures are not those of its own samples or its inputs not those the plant "
             "applied";
    });
  }
  bool interrupted = false;
  try {
    interrupted = driver.Run();
    journal_writer.Wait();  // the last repetition recorded
    row_writer.Wait();      // and its rows appended
  } catch (const std::exception& e) {
    // What they hold is the journal's, counted below (the rows may be behind it).
    journal_writer.WaitQuietly();
    row_writer.WaitQuietly();
    // A write that failed mid-run (a full disk, a folder made read-only: the error names its
    // errno) or a lost LCM connection: say where the repetitions done are. The journal is
    // ahead of the CSVs or level.
    ReportError(who, e.what(), kExitFailed);
    std::cerr << who << ": partial results: " << folder.recorded() << " of "
              << config.repetitions << " repetitions recorded in " << folder.journal_path()
              << " (" << errors_csv << " and " << history_csv
              << " hold them up to the failure); once what the error names is mended, "
              << folder.ResumeHint() << std::endl;
    return kExitFailed;
  }
  // A replay is never interrupted: its bus returns when the log ran out.
  const bool log_ran_out = replay != nullptr && interrupted && !coordinator.finished();
  if (replay != nullptr) interrupted = false;
  int exit_code = ReportEndOfRun(who, bus, coordinator.Summary(), interrupted,
                                 coordinator.failure());
  if (replay != nullptr) {
    std::cerr << who << ": " << replay->log().path() << ": " << replay->log().events_read()
              << " events read, " << replay->refused() << " refused and left out" << std::endl;
    if (log_ran_out) exit_code = kExitPartial;
  }

  record.repetitions = coordinator.repetitions();
  const PlantRunStats stats = PlantRunStatsOf(coordinator.plant_status(), config.protocol);
  // A run the plant stopped is over too: resuming it would only repeat the failure, so its
  // journal is completed (dlc launch --resume then says so) and the line says what to change.
  const bool finished = coordinator.phase() == RepetitionCoordinator::Phase::kFinished ||
                        coordinator.plant_failed();
  folder.End(stats, finished, exit_code);
  if (exit_code != 0) {
    // Interrupted or failed: keep what was done, said to be partial, and no plots.
    if (log_ran_out) {
      const LcmLogBus& log = replay->log();
      std::cerr << who << ": partial results: " << log.path()
                << (log.cut_short() ? " is cut short (no whole event after byte " +
                                          std::to_string(log.cut_at()) + " of " +
                                          std::to_string(log.file_size()) + ")"
                                    : " ends")
                << " in repetition " << coordinator.rep() << " of session " << run.session
                << ": " << record.repetitions.size() << " of " << config.repetitions
                << " repetitions in " << errors_csv << ", " << history_csv << std::endl;
      return exit_code;
    }
    if (record.repetitions.empty()) return exit_code;
    std::cerr << who << ": partial results: " << record.repetitions.size() << " of "
              << config.repetitions << " repetitions in " << errors_csv << ", " << history_csv
              << (coordinator.plant_failed() ? "; " + PlantFailureHint()
                  : !finished                ? "; " + folder.ResumeHint()
                                             : std::string())
              << std::endl;
    return exit_code;
  }
  const std::string early = record.repetitions.empty()
                                ? std::string()
                                : StoppedAtTolerance(record.repetitions.back(),
                                                     config.repetitions, config.tolerance);
  if (!early.empty()) std::cout << who << ": " << early << std::endl;
  std::cout << "results: " << errors_csv << ", " << history_csv << ", "
            << folder.plant_stats_csv() << std::endl;
  if (config.protocol.clocked()) std::cout << PlantClockLine(stats) << std::endl;
  if (no_plots) return 0;
  // The same title as dlc simulate's plots.
  const std::vector<int> plotted =
      PlotRepetitionsOfRun(config.plot_repetitions, config.repetitions,
                           static_cast<int>(record.repetitions.size()));
  for (const std::string& plot :
       WritePlots(record, plotted, out_dir, config.title, config.plot_format)) {
    std::cout << "plot: " << plot << '\n';
  }
  return 0;
}

int Main(int argc, char** argv) {
  KeepFreedMemory();
  CLI::App app{"dlc coordinator: repetition start/end of a dlc run, and its results"};
  ConfigureCommandLine(app, "coordinator");
  ProcessOptions common;
  common.AddTo(app);
  std::string out_dir;
  app.add_option("--out", out_dir,
                 "folder for errors.csv, history.csv, plots and coordinator.journal (a run "
                 "killed and started again with the same arguments resumes from it)")
      ->required();
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, kNoPlotsHelp);
  bool force = false;
  app.add_flag("--force", force,
               "delete the results, journal and plots of an earlier run in --out and run afresh "
               "(without it, a completed run's results are kept and a foreign one's refused)");
  std::string replay_log;
  app.add_option("--replay", replay_log,
                 "rebuild --out from this LCM log of the run (lcm-logger's, dlc launch "
                 "--lcm-log) instead of running it: nothing is published (dlc replay)");
  if (const std::optional<int> exit_code = ParseCommandLine(app, argc, argv)) return *exit_code;
  const std::string who = replay_log.empty() ? "coordinator" : "dlc replay";
  if (const std::string missing = common.MissingInput("coordinator"); !missing.empty()) {
    return ReportError(who, missing, kExitBadUsage);
  }

  return RunReportingErrors(who, [&] {
    CoordinatorConfig config;
    if (!common.config_path.empty()) {
      config = LoadCoordinatorConfig(common.config_path);
    } else {
      const Scenario scenario = LoadScenario(common.scenario_path, common.overrides);
      config = CoordinatorConfigOf(scenario, StudyTitle(scenario.name, common.overrides));
    }
    if (!no_plots) RequirePlotRenderer(config.plot_format);  // now, not after the whole run
    RepetitionCoordinator::Options options;
    options.peer_timeout = common.peer_timeout();
    // Every repetition is on disk (journal, CSVs) once recorded: memory keeps only what the
    // plots draw, so a long run's stays flat.
    options.whole_repetitions = config.plot_repetitions;
    RunSpec asked = RunSpecOf(config, common.session);
    if (replay_log.empty()) {
      RunFolder folder(out_dir);  // claimed before anything of it is read or written
      ProcessBus process_bus(common.lcm_url, "coordinator",
                             common.KeysFor(Role::Coordinator(), config.num_axes));
      NameSecondCoordinator(process_bus.bus(), "coordinator");
      return Coordinate(config, process_bus.bus(), folder, asked, options, force, no_plots,
                        nullptr);
    }
    std::optional<AuthPolicy> keys = common.KeysFor(Role::Coordinator(), config.num_axes);
    asked.session = ReplayedSession(replay_log, keys, asked);
    RunFolder folder(out_dir);
    ReplayBus replay(replay_log, std::move(keys), std::cerr);
    // The recorded run's silences were the live coordinator's to judge: a replay never gives
    // up on a peer (a log of several sessions holds long ones), it reads to the log's end.
    options.peer_timeout = std::chrono::hours(24 * 365);
    return Coordinate(config, replay.bus(), folder, asked, options, force, no_plots, &replay);
  });
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) { return dlc::Main(argc, argv); }
