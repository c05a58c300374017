// `dlc`: simulate, analyze, split and launch decentralized learning-control studies.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/analyze_command.h"
#include "cli/command_line.h"
#include "cli/launch_command.h"
#include "cli/simulate_command.h"
#include "cli/split_command.h"
#include "coordinator/run_record.h"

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
  CLI::App app{"dlc: decentralized iterative learning control (simulate, analyze, split, launch)"};
  dlc::ConfigureCommandLine(app, "dlc");
  app.require_subcommand(1);

  CommonArguments simulate_args, analyze_args, split_args, launch_args;
  std::string lcm_url, lcm_log;
  bool simulate_no_plots = false, launch_no_plots = false;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "run the study in one process; writes errors.csv, history.csv and plots");
  AddCommonArguments(simulate, &simulate_args);
  simulate->add_flag("--no-plots", simulate_no_plots, dlc::kNoPlotsHelp);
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
  launch->add_option("--lcm-url", lcm_url, "LCM provider URL (default: LCM's own)");
  launch->add_option("--lcm-log", lcm_log,
                     "also record every channel with lcm-logger to this LCM log file");
  launch->add_flag("--no-plots", launch_no_plots, dlc::kNoPlotsHelp);
  int realtime_priority = 0;
  launch->add_option("--realtime-priority", realtime_priority,
                     "give plant_server SCHED_FIFO at this priority 1..99 and locked memory "
                     "(realtime, clocked batch; root or CAP_SYS_NICE); 0: normal")
      ->check(CLI::Range(0, 99));

  if (const std::optional<int> exit_code = dlc::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }

  // A dlc::ScenarioError exits 2, any other failure 1; either is one line "dlc: error: ...".
  return dlc::RunReportingErrors("dlc", [&] {
    if (*simulate) {
      dlc::RunSimulate(simulate_args.scenario, simulate_args.overrides, simulate_args.out_dir,
                       !simulate_no_plots);
    } else if (*analyze) {
      dlc::RunAnalyze(analyze_args.scenario, analyze_args.overrides, analyze_args.out_dir,
                      analyze_methods.at(analyze_method));
    } else if (*split) {
      dlc::RunSplit(split_args.scenario, split_args.overrides, split_args.out_dir);
    } else if (*launch) {
      return dlc::RunLaunch({launch_args.scenario, launch_args.overrides, launch_args.out_dir,
                             lcm_url, lcm_log, !launch_no_plots, realtime_priority});
    }
    return dlc::kExitOk;
  });
}
