// `dlc`: simulate, analyze, split and launch decentralized learning-control studies, plot their
// results again, make their key sets, and generate scenarios.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/analyze_command.h"
#include "dlc/app/command_line.h"
#include "cli/keys_command.h"
#include "cli/launch_command.h"
#include "cli/plot_command.h"
#include "cli/replay_command.h"
#include "cli/scenario_command.h"
#include "cli/simulate_command.h"
#include "cli/spy_command.h"
#include "cli/split_command.h"
#include "cli/watch_command.h"
#include "dlc/records/run_record.h"
#include "dlc/common/scenario_error.h"

namespace {

struct CommonArguments {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string out_dir;
};

void AddCommonArguments(CLI::App* command, CommonArguments* arguments) {
  command->add_option("scenario", arguments->scenario, "scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--set", arguments->overrides,
                      "override a scenario key, e.g. --set plant.coupling=5 (repeatable)")
      ->default_str("")  // none: not "[]"
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->add_option("--out", arguments->out_dir, "output directory")->required();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dlc: decentralized iterative learning control (simulate, analyze, split, launch, "
               "replay, spy, plot, keys, scenario)"};
  dlc::ConfigureCommandLine(app, "dlc");
  app.require_subcommand(1);

  CommonArguments simulate_args, analyze_args, split_args, launch_args;
  std::string lcm_url, lcm_log;
  bool simulate_no_plots = false, simulate_force = false, launch_no_plots = false;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "run the study in one process; writes errors.csv, history.csv and plots");
  AddCommonArguments(simulate, &simulate_args);
  simulate->add_flag("--no-plots", simulate_no_plots, dlc::kNoPlotsHelp);
  simulate->add_flag("--force", simulate_force,
                     "also delete a distributed run's results (its journal or completed record) "
                     "found in --out");
  CLI::App* analyze = app.add_subcommand(
      "analyze", "lifted-system analysis (spectral radius, conditions); writes analysis.json");
  AddCommonArguments(analyze, &analyze_args);
  std::string analyze_method = "auto";
  const std::map<std::string, dlc::AnalyzeMethod> analyze_methods = {
      {"auto", dlc::AnalyzeMethod::kAuto},
      {"dense", dlc::AnalyzeMethod::kDense},
      {"matrix-free", dlc::AnalyzeMethod::kMatrixFree}};
  analyze->add_option("--method", analyze_method,
                      "lifted analysis: dense (the p x p matrices, cubic in p), matrix-free "
                      "(their products, linear in p), or auto: dense up to p*m = " +
                          std::to_string(dlc::kDenseLiftedSizeMax) + ", matrix-free beyond")
      ->check(CLI::IsMember({"auto", "dense", "matrix-free"}))
      ->capture_default_str();
  CLI::App* split = app.add_subcommand(
      "split", "write each process's own file (plant.yaml, axis<i>.yaml, coordinator.yaml) "
               "for a run on separate machines");
  AddCommonArguments(split, &split_args);
  CLI::App* launch = app.add_subcommand(
      "launch", "run plant_server, one axis_agent per axis and the coordinator over LCM");
  AddCommonArguments(launch, &launch_args);
  launch->add_option("--lcm-url", lcm_url,
                     "LCM provider URL: udpm://GROUP:PORT?ttl=0, mpudpm://GROUP:PORT?ttl=0 (one "
                     "port per channel: faster with many axes), tcpq://HOST:PORT (LCM's relay "
                     "java lcm.lcm.TCPService must run there); default: LCM's own (udpm)");
  launch->add_option("--lcm-log", lcm_log,
                     "also record every channel with lcm-logger to this LCM log file");
  launch->add_flag("--no-plots", launch_no_plots, dlc::kNoPlotsHelp);
  int realtime_priority = 0;
  launch->add_option("--realtime-priority", realtime_priority,
                     "give plant_server SCHED_FIFO at this priority 1..99 and locked memory "
                     "(realtime, clocked batch; root or CAP_SYS_NICE); 0: normal")
      ->check(dlc::IntegerRange(0, 99));
  bool launch_resume = false, launch_force = false;
  launch->add_flag("--resume", launch_resume,
                   "continue the interrupted run in --out (stopped by Ctrl-C, a kill, a failure) "
                   "from its coordinator journal, with the same arguments");
  launch->add_flag("--force", launch_force,
                   "clear an --out that holds an earlier run's results and run afresh")
      ->excludes("--resume");
  std::string launch_keys;
  launch->add_option("--keys", launch_keys,
                     "a key set's folder (dlc keys): every process signs what it sends and "
                     "accepts only what its writer signed");
  dlc::ReplayOptions replay_options;
  CLI::App* replay = app.add_subcommand(
      "replay", "rebuild a run's folder (errors.csv, history.csv, plant_stats.csv, plots) from "
                "an LCM log of it (dlc launch --lcm-log, lcm-logger)");
  replay->add_option("log", replay_options.log, "the LCM log")
      ->required()
      ->check(CLI::ExistingFile);
  replay->add_option("--out", replay_options.out_dir, "the run folder to write")->required();
  replay->add_option("--config", replay_options.config_path,
                     "the run's coordinator file (dlc launch leaves it in OUT/config/"
                     "coordinator.yaml; dlc split writes it)")
      ->check(CLI::ExistingFile);
  replay->add_option("--scenario", replay_options.scenario_path,
                     "or the run's scenario (with the --set options it was launched with)")
      ->check(CLI::ExistingFile)
      ->excludes("--config");
  replay->add_option("--set", replay_options.overrides,
                     "a --set of the launch, with --scenario (repeatable)")
      ->default_str("")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  replay->add_option("--keys", replay_options.keys_dir,
                     "the run's key set folder (dlc keys), or its coordinator.key: every "
                     "record's tag is checked, and what fails is named with its place in the log "
                     "and left out");
  replay->add_option("--session", replay_options.session,
                     "the session to rebuild, for a log of several (without it such a log's "
                     "sessions are named)");
  bool replay_no_plots = false;
  replay->add_flag("--no-plots", replay_no_plots, dlc::kNoPlotsHelp);
  replay->add_flag("--force", replay_options.force,
                   "delete an earlier run's results in --out first");
  std::string spy_url;
  bool spy_print_classpath = false;
  CLI::App* spy = app.add_subcommand(
      "spy", "start lcm-spy with dlc's types (its classpath and Java options set) to watch a run");
  spy->add_option("--lcm-url", spy_url, "LCM provider URL of the run; default: LCM's own (udpm)");
  spy->add_flag("--print-classpath", spy_print_classpath,
                "print the classpath lcm-spy would get (lcm.jar, jchart2d, dlc's types) and exit");
  dlc::PlotOptions plot_options;
  std::string plot_format = dlc::ToString(plot_options.format);
  CLI::App* plot = app.add_subcommand(
      "plot", "draw a finished run's plots again from its errors.csv and history.csv, or "
              "compare several runs' error per repetition");
  plot->add_option("run", plot_options.run_dirs,
                   "the run's folder (the --out of dlc simulate or dlc launch); several: one "
                   "plot per axis comparing their errors.csv (needs --out)")
      ->required()
      ->check(CLI::ExistingDirectory);
  plot->add_option("--repetitions", plot_options.repetitions,
                   "repetitions of the error-history plots: numbers from 1 or last, e.g. "
                   "1,2,last (default 1,2,3,5,10,last)")
      ->delimiter(',')
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  plot->add_option("--format", plot_format, "svg (drawn here) or png (by rsvg-convert)")
      ->check(CLI::IsMember(dlc::PlotFormatNames()))
      ->capture_default_str();
  plot->add_option("--title", plot_options.title,
                   "the plots' title (default: the folder's name; comparing: \"comparison\")");
  plot->add_option("--out", plot_options.out_dir, "folder for the plots (default: the run's)");
  std::string keys_out;
  int keys_axes = 0;
  CLI::App* keys = app.add_subcommand(
      "keys", "make a key set: one secret key file per process (coordinator, plant, each axis)");
  keys->add_option("--out", keys_out, "folder for the key files (created mode 0700)")->required();
  keys->add_option("--axes", keys_axes, "number of axes of the run")
      ->required()
      ->check(dlc::IntegerRange(1, 1000));
  CLI::App* watch = app.add_subcommand(
      "watch", "a live, read-only view of a running session (dlc watch --help for its options)");
  watch->prefix_command();  // its options are dlc_watch's, which parses them
  watch->set_help_flag();
  CLI::App* scenario = app.add_subcommand("scenario", "generate a scenario file");
  scenario->require_subcommand(1);
  dlc::ChainScenarioOptions chain_options;
  std::string chain_order = dlc::ToString(chain_options.order), chain_out;
  CLI::App* chain = scenario->add_subcommand(
      "chain", "N coupled subsystems in a chain, axis i+1 driving axis i; learning converges");
  chain->add_option("--axes", chain_options.axes, "number of subsystems (axes), N >= 1")
      ->required();
  chain->add_option("--coupling", chain_options.coupling,
                    "steady-state gain of each link, in (-1, 1)");
  chain->add_option("--order", chain_order, "subsystem order: first, second or mixed");
  chain->add_option("--repetitions", chain_options.repetitions, "repetitions, >= 1");
  chain->add_option("--eigenvalue", chain_options.eigenvalue,
                    "lambda of the alternating rule, in (-1, 1)");
  chain->add_option("--out", chain_out, "scenario file to write (default: print it)");

  if (const std::optional<int> exit_code = dlc::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }

  // A dlc::ScenarioError exits 2, any other failure 1; either is one line "dlc: error: ...".
  return dlc::RunReportingErrors("dlc", [&] {
    if (*simulate) {
      dlc::RunSimulate(simulate_args.scenario, simulate_args.overrides, simulate_args.out_dir,
                       !simulate_no_plots, simulate_force);
    } else if (*analyze) {
      dlc::RunAnalyze(analyze_args.scenario, analyze_args.overrides, analyze_args.out_dir,
                      analyze_methods.at(analyze_method));
    } else if (*split) {
      dlc::RunSplit(split_args.scenario, split_args.overrides, split_args.out_dir);
    } else if (*chain) {
      try {
        chain_options.order = dlc::ParseChainOrder(chain_order);
      } catch (const std::invalid_argument& bad_order) {
        throw dlc::ScenarioError(bad_order.what());
      }
      dlc::RunScenarioChain(chain_options, chain_out);
    } else if (*launch) {
      return dlc::RunLaunch({launch_args.scenario, launch_args.overrides, launch_args.out_dir,
                             lcm_url, lcm_log, !launch_no_plots, realtime_priority,
                             launch_keys, launch_resume, launch_force});
    } else if (*plot) {
      plot_options.format = dlc::ParsePlotFormat(plot_format);
      dlc::RunPlot(plot_options);
    } else if (*replay) {
      replay_options.plots = !replay_no_plots;
      dlc::RunReplay(replay_options);
    } else if (*spy) {
      return dlc::RunSpy(spy_url, spy_print_classpath);
    } else if (*keys) {
      dlc::RunKeys(keys_out, keys_axes);
    } else if (*watch) {
      dlc::RunWatch(watch->remaining());
    }
    return dlc::kExitOk;
  });
}
