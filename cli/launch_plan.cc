#include "cli/launch_plan.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "dlc/common/session.h"
#include "dlc/protocol/key_set.h"
#include "dlc/records/run_folder.h"
#include "dlc/records/run_journal.h"
#include "dlc/scenario/yaml_view.h"  // Join

namespace dlc {

namespace fs = std::filesystem;

LaunchPlan PlanLaunch(const LaunchOptions& options, const fs::path& bin, const SplitFiles& split,
                      const std::string& session) {
  LaunchPlan plan;
  plan.out = fs::absolute(options.out_dir);
  plan.memory = plan.out / "memory";
  plan.logs = plan.out / "logs";
  plan.lcm_log =
      options.lcm_log.empty() ? fs::path() : fs::absolute(options.lcm_log).lexically_normal();
  plan.lcm_url = options.lcm_url;
  plan.session = session;

  // Every process gets only its own file of the split, as on separate machines.
  const auto program = [&](const std::string& name, const std::string& binary,
                           const std::string& config, const Role& role) {
    LaunchedProgram launched;
    launched.name = name;
    launched.log = (plan.logs / (name + ".log")).string();
    launched.argv = {(bin / binary).string(), "--config", config, "--session", session};
    if (!options.lcm_url.empty()) {
      launched.argv.insert(launched.argv.end(), {"--lcm-url", options.lcm_url});
    }
    if (!options.keys_dir.empty()) {
      launched.argv.insert(launched.argv.end(), {"--keys", KeyPath(options.keys_dir, role)});
    }
    return launched;
  };
  plan.programs.push_back(program("plant_server", "plant_server", split.plant, Role::Plant()));
  if (options.realtime_priority > 0) {
    plan.programs.back().argv.insert(
        plan.programs.back().argv.end(),
        {"--realtime-priority", std::to_string(options.realtime_priority)});
  }
  for (std::size_t i = 0; i < split.axes.size(); ++i) {
    plan.programs.push_back(program("axis_agent" + std::to_string(i), "axis_agent", split.axes[i],
                                    Role::Axis(static_cast<int>(i))));
    plan.programs.back().argv.insert(plan.programs.back().argv.end(),
                                     {"--memory", plan.memory.string()});
  }
  plan.programs.push_back(
      program("coordinator", "coordinator", split.coordinator, Role::Coordinator()));
  plan.programs.back().argv.insert(plan.programs.back().argv.end(), {"--out", plan.out.string()});
  if (!options.plots) plan.programs.back().argv.push_back("--no-plots");
  return plan;
}

void RequirePrograms(const fs::path& bin) {
  for (const char* program : {"plant_server", "axis_agent", "coordinator"}) {
    if (!fs::exists(bin / program)) {
      throw std::runtime_error((bin / program).string() +
                               " not found; build it: cmake --build <build dir> --target " +
                               program);
    }
  }
}

void CheckKeySet(const std::string& keys_dir, int num_axes) {
  std::vector<Role> roles = {Role::Coordinator(), Role::Plant()};
  for (int i = 0; i < num_axes; ++i) roles.push_back(Role::Axis(i));
  const std::int64_t key_set =
      LoadAuthPolicy(KeyPath(keys_dir, roles.front()), roles.front(), num_axes).key_set;
  for (const Role& role : roles) {
    const std::string path = KeyPath(keys_dir, role);
    if (LoadAuthPolicy(path, role, num_axes).key_set != key_set) {
      throw std::runtime_error(path + " is of another key set than " +
                               KeyPath(keys_dir, roles.front()) +
                               ": give every process a file of one `dlc keys` run");
    }
  }
}

void ClearForFreshRun(const fs::path& out, bool force, std::ostream& say) {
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
  say << "dlc launch: " << (force ? "--force: " : "") << "cleared " << out.string()
      << " of an earlier run (deleted " << Join(ours) << ")" << std::endl;
}

std::optional<std::string> ResumedSession(const fs::path& out, std::ostream& say) {
  const fs::path journal = out / kRunJournalFileName;
  if (!fs::exists(journal) && fs::exists(out / kRunCompletedFileName)) {
    say << "dlc launch: " << out.string() << " holds a completed run (" << kRunCompletedFileName
        << "): nothing to resume; its results are left as they are" << std::endl;
    return std::nullopt;
  }
  if (!fs::exists(journal)) {
    throw std::runtime_error("dlc launch --resume: " + out.string() +
                             " holds no interrupted run (no " + kRunJournalFileName +
                             "): run without --resume to start one");
  }
  const std::string session = std::to_string(RunJournal::RecordedRun(journal.string()).session);
  say << "dlc launch: resuming the run in " << out.string() << " (session " << session << ")"
      << std::endl;
  return session;
}

std::string PartialResultsNote(const fs::path& out, const std::string& coordinator_log) {
  std::string note;
  if (fs::exists(out / "errors.csv")) {
    note = "dlc launch: partial results (the repetitions done) in " +
           (out / "errors.csv").string() + " and " + (out / "history.csv").string() + "; see " +
           coordinator_log + "\n";
  } else {
    note = "dlc launch: no repetition completed, no results\n";
  }
  if (fs::exists(out / kRunJournalFileName)) {
    note += "dlc launch: to continue the run where it stopped: dlc launch --resume with the "
            "same arguments (--out " + out.string() + ")\n";
  }
  return note;
}

}  // namespace dlc
