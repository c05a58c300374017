// The built `dlc` command, run as a user would: files, exit codes and one-line errors; and the
// command-line behaviour every program shares (dlc/app/command_line.h): exit codes, --version,
// --help with the defaults and errors of exactly one line.

#include <sys/wait.h>

#include <algorithm>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dlc/protocol/key_set.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using dlc::test::FreshDir;
using dlc::test::IsSvg;
using dlc::test::Lines;

const std::string kBin = std::string(DLC_BINARY_DIR) + "/bin/";
const std::string kDlc = kBin + "dlc";
const std::string kExample1 = std::string(DLC_SOURCE_DIR) + "/scenarios/example1.yaml";
const std::string kExample2 = std::string(DLC_SOURCE_DIR) + "/scenarios/example2.yaml";

struct Outcome {
  int exit_code = -1;
  std::vector<std::string> out, err;
};

// Runs `PROGRAM ARGS` with stdout and stderr captured in `dir`. Arguments are single-quoted.
Outcome RunProgram(const std::string& program, const std::vector<std::string>& args,
                   const fs::path& dir) {
  std::string command = program;
  for (const std::string& arg : args) command += " '" + arg + "'";
  command += " > '" + (dir / "stdout.txt").string() + "' 2> '" + (dir / "stderr.txt").string() +
             "' < /dev/null";
  const int status = std::system(command.c_str());
  Outcome outcome;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  outcome.out = Lines(dir / "stdout.txt");
  outcome.err = Lines(dir / "stderr.txt");
  return outcome;
}

Outcome RunDlc(const std::vector<std::string>& args, const fs::path& dir) {
  return RunProgram(kDlc, args, dir);
}

TEST(DlcCliTest, SimulateWritesErrorsHistoryAndPlots) {
  const FreshDir dir("simulate");
  const fs::path out = dir / "out";
  const Outcome run = RunDlc({"simulate", kExample1, "--set", "plant.coupling=5", "--out",
                              out.string()},
                             dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  EXPECT_TRUE(run.err.empty());

  // One progress line per repetition, in order.
  std::vector<std::string> progress;
  for (const std::string& line : run.out) {
    if (line.rfind("rep ", 0) == 0) progress.push_back(line);
  }
  ASSERT_EQ(progress.size(), 51u);
  EXPECT_EQ(progress.front().substr(0, 10), "rep  1/51 ");
  EXPECT_EQ(progress.back().substr(0, 10), "rep 51/51 ");

  const std::vector<std::string> errors = Lines(out / "errors.csv");
  ASSERT_EQ(errors.size(), 1u + 51 * 2);
  EXPECT_EQ(errors.front(), "rep,axis,max_abs_error,rms_error,misses");
  // The issue's acceptance: every axis below 1e-3 at repetition 51.
  for (size_t row = errors.size() - 2; row < errors.size(); ++row) {
    std::stringstream fields(errors[row]);
    std::string rep, axis, max_abs;
    std::getline(fields, rep, ',');
    std::getline(fields, axis, ',');
    std::getline(fields, max_abs, ',');
    EXPECT_EQ(rep, "51");
    EXPECT_LT(std::stod(max_abs), 1e-3) << errors[row];
  }

  const std::vector<std::string> history = Lines(out / "history.csv");
  ASSERT_EQ(history.size(), 1u + 51 * 2 * (50 + 1));
  EXPECT_EQ(history.front(), "rep,axis,k,t,y_desired,y,error,u,held");
  EXPECT_EQ(history.back().substr(0, 10), "51,1,50,1,");
  EXPECT_EQ(history.back().substr(history.back().size() - 2), ",,");  // no u, no held at k = p

  for (const char* svg : {"error_history_axis0.svg", "error_history_axis1.svg",
                          "error_per_repetition.svg"}) {
    EXPECT_TRUE(IsSvg(out / svg)) << svg;
  }
  // It says where the results are.
  bool named_errors_csv = false;
  for (const std::string& line : run.out) {
    named_errors_csv = named_errors_csv || line == "wrote " + (out / "errors.csv").string();
  }
  EXPECT_TRUE(named_errors_csv);
}

// The plots are drawn in-process: with nothing on PATH, simulate still writes all of them.
TEST(DlcCliTest, SimulatePlotsWithoutAnyPlottingProgram) {
  const FreshDir dir("plots_in_process");
  const fs::path out = dir / "out";
  const fs::path empty_bin = dir / "bin";
  fs::create_directories(empty_bin);
  const Outcome run = RunProgram("PATH='" + empty_bin.string() + "' " + kDlc,
                                 {"simulate", kExample2, "--out", out.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  for (const char* svg : {"error_history_axis0.svg", "error_history_axis1.svg",
                          "error_per_repetition.svg"}) {
    EXPECT_TRUE(IsSvg(out / svg)) << svg;
    EXPECT_NE(std::find(run.out.begin(), run.out.end(), "wrote " + (out / svg).string()),
              run.out.end())
        << svg << " is not among what simulate says it wrote";
  }
}

// Example 2's axes are r in m and θ in rad: the progress lines and every plot say so, and the
// two units get a panel each.
TEST(DlcCliTest, SimulateNamesEachAxisAndItsUnit) {
  const FreshDir dir("units");
  const fs::path out = dir / "out";
  const Outcome run =
      RunDlc({"simulate", kExample2, "--set", "repetitions=2", "--out", out.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  const std::regex progress(
      "rep [ 0-9]+/2  axis0 r max\\|e\\| [-+.e0-9]+ m  axis1 θ max\\|e\\| [-+.e0-9]+ rad");
  EXPECT_EQ(std::count_if(run.out.begin(), run.out.end(),
                          [&](const std::string& line) { return std::regex_match(line, progress); }),
            2)
      << (run.out.empty() ? "" : run.out.front());
  auto text = [](const fs::path& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_NE(text(out / "error_history_axis0.svg").find(">error r* − r [m]<"), std::string::npos);
  EXPECT_NE(text(out / "error_history_axis1.svg").find(">error θ* − θ [rad]<"), std::string::npos);
  const std::string per_repetition = text(out / "error_per_repetition.svg");
  EXPECT_NE(per_repetition.find(">max_k |e(k)| [m]<"), std::string::npos);
  EXPECT_NE(per_repetition.find(">max_k |e(k)| [rad]<"), std::string::npos);
  EXPECT_EQ(Lines(out / "axes.csv"), (std::vector<std::string>{"axis,name,unit", "0,r,m", "1,θ,rad"}));
}

// plots.format png without rsvg-convert: refused before the study runs, naming the package,
// and no drawing (*.png.svg) left behind.
TEST(DlcCliTest, PngWithoutTheRendererFailsAtOnceNamingThePackage) {
  const FreshDir dir("png_no_renderer");
  const fs::path empty_bin = dir / "bin";
  fs::create_directories(empty_bin);
  const std::string without = "PATH='" + empty_bin.string() + "' " + kDlc;
  const std::string expected =
      "dlc: error: rsvg-convert not found: apt-get install librsvg2-bin (or plots.format: svg)";
  const fs::path out = dir / "out";
  const Outcome simulate = RunProgram(
      without, {"simulate", kExample2, "--set", "plots.format=png", "--out", out.string()}, dir);
  EXPECT_EQ(simulate.exit_code, 1);
  EXPECT_EQ(simulate.err, std::vector<std::string>{expected});
  EXPECT_TRUE(simulate.out.empty()) << "no repetition ran: " << simulate.out.front();
  EXPECT_FALSE(fs::exists(out / "errors.csv"));
  const Outcome analyze = RunProgram(
      without, {"analyze", kExample2, "--set", "plots.format=png", "--out", out.string()}, dir);
  EXPECT_EQ(analyze.exit_code, 1);
  EXPECT_EQ(analyze.err, std::vector<std::string>{expected});
  EXPECT_FALSE(fs::exists(out / "analysis.json"));
  // dlc launch and the coordinator: before any process starts, before the folder is made.
  const Outcome launch = RunProgram(
      without, {"launch", kExample2, "--set", "plots.format=png", "--out", out.string()}, dir);
  EXPECT_EQ(launch.exit_code, 1);
  EXPECT_EQ(launch.err, std::vector<std::string>{expected});
  const Outcome coordinator = RunProgram(
      "PATH='" + empty_bin.string() + "' " + kBin + "coordinator",
      {"--scenario", kExample2, "--set", "plots.format=png", "--out", out.string()}, dir);
  EXPECT_EQ(coordinator.exit_code, 1);
  EXPECT_EQ(coordinator.err,
            std::vector<std::string>{"coordinator: error: rsvg-convert not found: apt-get install "
                                     "librsvg2-bin (or plots.format: svg)"});
  EXPECT_FALSE(fs::exists(out)) << "nothing written";
  // dlc plot of a run: refused before reading it.
  ASSERT_EQ(RunDlc({"simulate", kExample2, "--set", "repetitions=1", "--no-plots", "--out",
                    out.string()},
                   dir)
                .exit_code,
            0);
  const Outcome plot = RunProgram(without, {"plot", out.string(), "--format", "png"}, dir);
  EXPECT_EQ(plot.exit_code, 1);
  EXPECT_EQ(plot.err, std::vector<std::string>{expected});
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().string().find(".png"), std::string::npos)
        << "left behind: " << entry.path();
  }
}

// A reused --out: simulate clears the earlier run's files in full and says so (no plot of a
// third axis stays beside a two-axis run); a coordinator's results are refused untouched
// unless --force.
TEST(DlcCliTest, SimulateClearsAReusedOutAndKeepsADistributedRun) {
  const FreshDir dir("reused_out");
  const fs::path out = dir / "out";
  const std::string chain = std::string(DLC_SOURCE_DIR) + "/scenarios/three_axis_chain.yaml";
  ASSERT_EQ(RunDlc({"simulate", chain, "--set", "repetitions=3", "--out", out.string()}, dir)
                .exit_code,
            0);
  ASSERT_TRUE(fs::exists(out / "error_history_axis2.svg"));
  std::ofstream(out / "notes.txt") << "mine\n";  // not dlc's: kept

  const Outcome again = RunDlc({"simulate", kExample1, "--set", "repetitions=3", "--out",
                                out.string()},
                               dir);
  ASSERT_EQ(again.exit_code, 0) << (again.err.empty() ? "" : again.err.front());
  ASSERT_FALSE(again.out.empty());
  EXPECT_EQ(again.out.front(),
            "dlc simulate: cleared " + out.string() +
                " of an earlier run (deleted axes.csv, error_history_axis0.svg, "
                "error_history_axis1.svg, "
                "error_history_axis2.svg, error_per_repetition.svg, errors.csv, history.csv)");
  EXPECT_FALSE(fs::exists(out / "error_history_axis2.svg"));
  EXPECT_TRUE(fs::exists(out / "error_history_axis1.svg"));
  EXPECT_EQ(Lines(out / "notes.txt"), std::vector<std::string>{"mine"});

  // A coordinator's completed run: refused, every file as it was.
  std::ofstream(out / "coordinator.completed") << "completed 3 exit 0\n";
  const std::vector<std::string> errors_before = Lines(out / "errors.csv");
  const Outcome refused = RunDlc({"simulate", chain, "--set", "repetitions=2", "--out",
                                  out.string()},
                                 dir);
  EXPECT_EQ(refused.exit_code, 1);
  ASSERT_EQ(refused.err.size(), 1u);
  EXPECT_EQ(refused.err.front(),
            "dlc: error: --out " + out.string() +
                " holds a distributed run's results (coordinator.completed): give another --out, "
                "or add --force to delete them (nothing was deleted)");
  EXPECT_EQ(Lines(out / "errors.csv"), errors_before);
  EXPECT_TRUE(fs::exists(out / "coordinator.completed"));

  const Outcome forced = RunDlc({"simulate", chain, "--set", "repetitions=2", "--force",
                                 "--out", out.string()},
                                dir);
  ASSERT_EQ(forced.exit_code, 0) << (forced.err.empty() ? "" : forced.err.front());
  EXPECT_EQ(forced.out.front().rfind("dlc simulate: --force: cleared ", 0), 0u);
  EXPECT_FALSE(fs::exists(out / "coordinator.completed"));
  EXPECT_EQ(Lines(out / "errors.csv").size(), 1u + 2 * 3);  // header, 2 repetitions x 3 axes
}

// dlc plot draws a run's plots again from its CSVs: after --no-plots, the very files simulate
// draws; with other repetitions, those.
TEST(DlcCliTest, PlotRedrawsARunsPlotsFromItsCsvs) {
  const FreshDir dir("plot_again");
  const fs::path drawn = dir / "drawn", plain = dir / "example2";
  ASSERT_EQ(RunProgram(kDlc, {"simulate", kExample2, "--out", drawn.string()}, dir).exit_code, 0);
  ASSERT_EQ(
      RunProgram(kDlc, {"simulate", kExample2, "--no-plots", "--out", plain.string()}, dir)
          .exit_code,
      0);
  const Outcome plot = RunProgram(kDlc, {"plot", plain.string()}, dir);
  ASSERT_EQ(plot.exit_code, 0) << (plot.err.empty() ? "" : plot.err.front());
  for (const char* svg : {"error_history_axis0.svg", "error_history_axis1.svg",
                          "error_per_repetition.svg"}) {
    EXPECT_EQ(Lines(plain / svg), Lines(drawn / svg)) << svg;
  }
  const Outcome chosen = RunProgram(
      kDlc, {"plot", plain.string(), "--repetitions", "4,last", "--out", (dir / "two").string()},
      dir);
  ASSERT_EQ(chosen.exit_code, 0) << (chosen.err.empty() ? "" : chosen.err.front());
  const std::vector<std::string> svg = Lines(dir / "two" / "error_history_axis0.svg");
  auto has = [&svg](const std::string& text) {
    return std::any_of(svg.begin(), svg.end(),
                       [&](const std::string& line) { return line.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(has(">rep 4<") && has(">rep 51<")) << "the repetitions asked for";
  EXPECT_FALSE(has(">rep 1<")) << "and no other";
}

// dlc plot of several runs compares them: one plot per axis, a line per run named by its
// folder, from errors.csv alone (history.csv removed); without --out, or with --repetitions, or
// with runs of other axes, one line says why.
TEST(DlcCliTest, PlotOfSeveralRunsComparesThemPerAxis) {
  const FreshDir dir("plot_compare");
  const fs::path slow = dir / "slow", fast = dir / "fast", other = dir / "other";
  ASSERT_EQ(RunProgram(kDlc, {"simulate", kExample2, "--set", "repetitions=4", "--no-plots",
                              "--out", slow.string()}, dir).exit_code, 0);
  ASSERT_EQ(RunProgram(kDlc, {"simulate", kExample2, "--set", "repetitions=6", "--set",
                              "learning.eigenvalue=0.3", "--no-plots", "--out", fast.string()},
                       dir).exit_code, 0);
  fs::remove(slow / "history.csv");
  fs::remove(fast / "history.csv");
  const fs::path plots = dir / "compared";
  const Outcome compared = RunProgram(
      kDlc, {"plot", slow.string(), fast.string(), "--out", plots.string(), "--title", "two"}, dir);
  ASSERT_EQ(compared.exit_code, 0) << (compared.err.empty() ? "" : compared.err.front());
  EXPECT_EQ(compared.out, (std::vector<std::string>{
                              "wrote " + (plots / "error_per_repetition_axis0.svg").string(),
                              "wrote " + (plots / "error_per_repetition_axis1.svg").string()}));
  for (const char* name : {"error_per_repetition_axis0.svg", "error_per_repetition_axis1.svg"}) {
    const std::vector<std::string> svg = Lines(plots / name);
    auto count = [&svg](const std::string& text) {
      return std::count_if(svg.begin(), svg.end(), [&](const std::string& line) {
        return line.find(text) != std::string::npos;
      });
    };
    EXPECT_EQ(count(">slow<"), 2) << name << ": in the max|e| and the rms panel";
    EXPECT_EQ(count(">fast<"), 2) << name;
    EXPECT_EQ(count("<polyline "), 4) << name;
  }
  EXPECT_EQ(Lines(plots / "error_per_repetition_axis1.svg")[0].substr(0, 5), "<?xml");

  const Outcome no_out = RunProgram(kDlc, {"plot", slow.string(), fast.string()}, dir);
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_EQ(no_out.err, std::vector<std::string>{
                            "dlc: error: comparing 2 runs needs --out DIR for the plots (no run's "
                            "folder is theirs)"});
  const Outcome chosen = RunProgram(
      kDlc, {"plot", slow.string(), fast.string(), "--repetitions", "1", "--out", plots.string()},
      dir);
  EXPECT_EQ(chosen.exit_code, 2);
  ASSERT_EQ(chosen.err.size(), 1u);
  EXPECT_NE(chosen.err[0].find("--repetitions chooses a run's error histories"), std::string::npos)
      << chosen.err[0];
  ASSERT_EQ(RunProgram(kDlc, {"simulate", kExample1, "--set", "repetitions=2", "--no-plots",
                              "--out", other.string()}, dir).exit_code, 0);
  const Outcome mixed =
      RunProgram(kDlc, {"plot", slow.string(), other.string(), "--out", plots.string()}, dir);
  EXPECT_EQ(mixed.exit_code, 1);
  EXPECT_EQ(mixed.err, std::vector<std::string>{
                           "dlc: error: axis 0 is y0 in run other but r [m] in run slow: only runs "
                           "of the same axes can be compared"});
}

TEST(DlcCliTest, PlotOfAFolderThatIsNoRunSaysWhatItNeeds) {
  const FreshDir dir("plot_no_run");
  const Outcome run = RunProgram(kDlc, {"plot", dir.string()}, dir);
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_EQ(run.err.size(), 1u);
  EXPECT_EQ(run.err[0], "dlc: error: " + (dir / "errors.csv").string() +
                            ": not found; give the --out folder of a dlc simulate or dlc launch "
                            "run (it holds errors.csv and history.csv)");
  const Outcome bad = RunProgram(kDlc, {"plot", dir.string(), "--repetitions", "first"}, dir);
  EXPECT_EQ(bad.exit_code, 2);
}

// --no-plots: the CSVs (axes.csv's labels too, for a later `dlc plot`) and nothing else.
TEST(DlcCliTest, SimulateWithNoPlotsWritesOnlyTheCsvs) {
  const FreshDir dir("no_plots");
  const fs::path out = dir / "out";
  const Outcome run =
      RunProgram(kDlc, {"simulate", kExample1, "--no-plots", "--out", out.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  EXPECT_TRUE(run.err.empty()) << run.err.front();
  EXPECT_EQ(Lines(out / "errors.csv").size(), 1u + 51 * 2);
  EXPECT_EQ(Lines(out / "history.csv").size(), 1u + 51 * 2 * (50 + 1));
  std::vector<std::string> others;
  for (const fs::directory_entry& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename();
    if (name != "errors.csv" && name != "history.csv" && name != "axes.csv") {
      others.push_back(name);
    }
  }
  EXPECT_TRUE(others.empty()) << "also wrote " << others.front();
}

TEST(DlcCliTest, NoPlotsIsInTheHelpOfEveryProgramThatPlots) {
  const FreshDir dir("no_plots_help");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{kDlc, "simulate", "--help"},
        std::vector<std::string>{kDlc, "launch", "--help"},
        std::vector<std::string>{kBin + "coordinator", "--help"}}) {
    if (!fs::exists(args[0])) continue;  // coordinator not built
    const Outcome run =
        RunProgram(args[0], std::vector<std::string>(args.begin() + 1, args.end()), dir);
    EXPECT_EQ(run.exit_code, 0) << args[0] << " " << args[1];
    bool listed = false;
    for (const std::string& line : run.out) {
      listed = listed || line.find("--no-plots") != std::string::npos;
    }
    EXPECT_TRUE(listed) << args[0] << " " << args[1] << " --help lists no --no-plots";
  }
}

// A bad invocation exits non-zero with exactly one error line containing `needle`.
void ExpectOneLineError(const Outcome& run, int exit_code, const std::string& needle) {
  EXPECT_EQ(run.exit_code, exit_code);
  ASSERT_EQ(run.err.size(), 1u) << "stderr has " << run.err.size() << " lines";
  EXPECT_EQ(run.err.front().rfind("dlc: error: ", 0), 0u) << run.err.front();
  EXPECT_NE(run.err.front().find(needle), std::string::npos) << run.err.front();
}

TEST(DlcCliTest, UnknownKeyIsOneErrorLineNamingIt) {
  const FreshDir dir("unknown_key");
  const Outcome run = RunDlc(
      {"simulate", kExample1, "--set", "plant.bogus_key=1", "--out", (dir / "out").string()},
      dir);
  ExpectOneLineError(run, 2, "plant.bogus_key");
  EXPECT_FALSE(fs::exists(dir / "out" / "errors.csv"));
}

TEST(DlcCliTest, NegativeSampleTimeIsOneErrorLineNamingIt) {
  const FreshDir dir("negative_t");
  const Outcome run = RunDlc(
      {"simulate", kExample1, "--set", "sample_time=-0.1", "--out", (dir / "out").string()},
      dir);
  ExpectOneLineError(run, 2, "sample_time");
}

TEST(DlcCliTest, RefusedUnstableLearningIsOneErrorLine) {
  // Two --set options, both applied: refusal needs both.
  const FreshDir dir("unstable");
  const Outcome run =
      RunDlc({"simulate", kExample1, "--set", "learning.eigenvalue=2.5", "--set",
              "learning.refuse_unstable=true", "--out", (dir / "out").string()},
             dir);
  ExpectOneLineError(run, 2, "learning.eigenvalue: learning diverges (spectral radius 2.5 >= 1)");
}

TEST(DlcCliTest, ALearningRunningAwayStopsAtItsLimitWithExit1KeepingTheRepetitionsDone) {
  const FreshDir dir("limit");
  const fs::path out = dir / "out";
  const Outcome run =
      RunDlc({"simulate", kExample1, "--set", "learning.eigenvalue=1.5", "--set",
              "limits.max_error=1000", "--out", out.string()},
             dir);
  // The forecast's warning first (issue 16), then the one error line.
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_EQ(run.err.size(), 2u) << "stderr has " << run.err.size() << " lines";
  EXPECT_EQ(run.err[0].rfind("dlc simulate: warning: learning will diverge: spectral radius 1.5 "
                             ">= 1 because of learning.eigenvalue",
                             0),
            0u)
      << run.err[0];
  EXPECT_EQ(run.err[1].rfind("dlc: error: ", 0), 0u) << run.err[1];
  EXPECT_NE(run.err[1].find("is beyond limits.max_error 1000"), std::string::npos) << run.err[1];
  const std::vector<std::string> errors = Lines(out / "errors.csv");
  EXPECT_GT(errors.size(), 3u);
  EXPECT_LT(errors.size(), 1u + 51 * 2) << "it ran on past the limit";
  EXPECT_FALSE(fs::exists(out / "error_per_repetition.svg")) << "a stopped run is not plotted";
}

// The max|e| of each axis in repetition `rep` of a run's errors.csv.
std::vector<double> MaxErrorsOf(const fs::path& errors_csv, const std::string& rep) {
  std::vector<double> max_errors;
  for (const std::string& line : Lines(errors_csv)) {
    const std::vector<std::string> fields = dlc::test::Fields(line);
    if (fields.size() >= 3 && fields[0] == rep) max_errors.push_back(std::stod(fields[2]));
  }
  return max_errors;
}

// Example 2 with the robot as a MuJoCo model converges as the built-in plant does: the final
// errors agree with example2.yaml's to 5e-6 (measured: the plants agree to 7e-11, the gains
// from C·B(0) by finite differences to 7e-7).
TEST(DlcCliTest, SimulateOfTheMujocoPolarRobotConvergesAsExample2Does) {
  const FreshDir dir("mujoco_simulate");
  const Outcome run = RunDlc({"simulate", std::string(DLC_SOURCE_DIR) +
                                              "/scenarios/mujoco_polar_robot.yaml",
                              "--out", (dir / "mujoco").string()},
                             dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  const Outcome builtin = RunDlc({"simulate", kExample2, "--out", (dir / "builtin").string()}, dir);
  ASSERT_EQ(builtin.exit_code, 0);
  const std::vector<double> first = MaxErrorsOf(dir / "mujoco" / "errors.csv", "1");
  const std::vector<double> last = MaxErrorsOf(dir / "mujoco" / "errors.csv", "51");
  const std::vector<double> want = MaxErrorsOf(dir / "builtin" / "errors.csv", "51");
  ASSERT_EQ(first.size(), 2u);
  ASSERT_EQ(last.size(), 2u);
  ASSERT_EQ(want.size(), 2u);
  for (size_t axis = 0; axis < 2; ++axis) {
    EXPECT_LT(last[axis], 0.01 * first[axis]) << "axis " << axis;  // learned: 0.23 -> 2e-4 m
    EXPECT_NEAR(last[axis], want[axis], 5e-6 * want[axis]) << "axis " << axis;
  }
}

// `dlc simulate` of a shipped scenario: it forecasts convergence, and every axis's max|e| is
// above `first_above` at repetition 1 and below `last_below` at 51.
void ExpectShippedScenarioConverges(const std::string& scenario, double first_above,
                                    double last_below) {
  const FreshDir dir(scenario);
  const Outcome run = RunDlc({"simulate", std::string(DLC_SOURCE_DIR) + "/scenarios/" + scenario +
                                              ".yaml",
                              "--no-plots", "--out", (dir / "out").string()},
                             dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  bool forecast_converges = false;
  for (const std::string& line : run.out) {
    forecast_converges = forecast_converges ||
                         line.find("learning converges") != std::string::npos;
  }
  EXPECT_TRUE(forecast_converges);
  const std::vector<double> first = MaxErrorsOf(dir / "out" / "errors.csv", "1");
  const std::vector<double> last = MaxErrorsOf(dir / "out" / "errors.csv", "51");
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(last.size(), first.size());
  for (size_t axis = 0; axis < first.size(); ++axis) {
    EXPECT_GT(first[axis], first_above) << "axis " << axis;
    EXPECT_LT(last[axis], last_below) << "axis " << axis;
  }
}

// The two-link planar arm (capsule links): from max|e| ~0.1 rad at repetition 1 to below 1e-4
// rad at 51 (measured: 1.2e-5 and 2.5e-5 rad); forecast spectral radius 0.77 < 1.
TEST(DlcCliTest, SimulateOfTheMujocoTwoLinkArmConverges) {
  ExpectShippedScenarioConverges("mujoco_two_link_arm", 0.05, 1e-4);
}

// The six-joint UR5e-class arm with gravity: from 5e-4 to 0.1 rad at repetition 1 to below 1e-6
// rad at 51 (measured: 1.1e-8 to 3.4e-7 rad); forecast spectral radius 0.71 < 1.
TEST(DlcCliTest, SimulateOfTheMujocoUr5eClassArmConverges) {
  ExpectShippedScenarioConverges("mujoco_ur5e_class_arm", 4e-4, 1e-6);
}

TEST(DlcCliTest, AMissingMujocoModelIsExit2WithOneLineNamingIt) {
  const FreshDir dir("mujoco_missing_model");
  const Outcome run = RunDlc({"simulate", std::string(DLC_SOURCE_DIR) +
                                              "/scenarios/mujoco_polar_robot.yaml",
                              "--set", "plant.model=nowhere.xml", "--out", (dir / "out").string()},
                             dir);
  ExpectOneLineError(run, 2, "plant.model: MuJoCo cannot load ");
  ASSERT_EQ(run.err.size(), 1u);
  EXPECT_NE(run.err.front().find("scenarios/nowhere.xml"), std::string::npos) << run.err.front();
  EXPECT_NE(run.err.front().find("XML_ERROR_FILE_NOT_FOUND"), std::string::npos);  // MuJoCo's
}

// A learning gain so large that a later repetition's input makes the MuJoCo simulation
// unstable: the run stops there (exit 1, one line naming the repetition, sample and joint) and
// keeps the repetitions done in errors.csv.
TEST(DlcCliTest, AnUnstableMujocoSimulationStopsTheRunKeepingTheRepetitionsDone) {
  const FreshDir dir("mujoco_unstable");
  const fs::path out = dir / "out";
  const Outcome run = RunDlc({"simulate", std::string(DLC_SOURCE_DIR) +
                                              "/scenarios/mujoco_polar_robot.yaml",
                              "--set", "axes.0.gain=1e12", "--out", out.string()},
                             dir);
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_FALSE(run.err.empty());
  const std::string& error = run.err.back();
  std::smatch match;
  ASSERT_TRUE(std::regex_search(
      error, match,
      std::regex("^dlc: error: stopped at repetition ([0-9]+), sample [0-9]+: the MuJoCo "
                 "simulation went unstable at t = [0-9.e-]+ s, joint 'r': MuJoCo warning: .*"
                 "\\(the ([0-9]+) repetitions done are in errors.csv and history.csv\\)$")))
      << error;
  const int stopped_at = std::stoi(match[1]);
  EXPECT_GE(stopped_at, 2);  // repetition 1 is feedback only
  EXPECT_EQ(std::stoi(match[2]), stopped_at - 1);
  EXPECT_EQ(MaxErrorsOf(out / "errors.csv", std::to_string(stopped_at - 1)).size(), 2u);
  EXPECT_TRUE(MaxErrorsOf(out / "errors.csv", std::to_string(stopped_at)).empty());
}

TEST(DlcCliTest, MissingOutIsAUsageError) {
  const FreshDir dir("missing_out");
  ExpectOneLineError(RunDlc({"simulate", kExample1}, dir), 2, "--out");
}

TEST(DlcCliTest, MissingScenarioFileIsAUsageError) {
  const FreshDir dir("missing_file");
  ExpectOneLineError(
      RunDlc({"analyze", (dir / "nope.yaml").string(), "--out", dir.string()}, dir), 2,
      "nope.yaml");
}

TEST(DlcCliTest, AnalyzeExample1WritesTheLiftedFigures) {
  const FreshDir dir("analyze1");
  const Outcome run = RunDlc(
      {"analyze", kExample1, "--set", "plant.coupling=5", "--out", (dir / "out").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  std::ifstream in(dir / "out" / "analysis.json");
  const nlohmann::json analysis = nlohmann::json::parse(in);
  // Example 1: λ = 0.66 on every axis and step, whatever the coupling (Result 1).
  EXPECT_NEAR(analysis.at("spectral_radius").get<double>(), 0.66, 1e-12);
  EXPECT_NEAR(analysis.at("decoupled_condition_max").get<double>(), 0.66, 1e-12);
  EXPECT_NEAR(analysis.at("coupled_condition_max").get<double>(), 0.66, 1e-12);
  // Strong coupling: the error norm is not monotone although learning converges.
  EXPECT_GT(analysis.at("max_singular_value").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(analysis.at("input_influence").at(0).get<double>(), 0.099);
  EXPECT_DOUBLE_EQ(analysis.at("input_influence").at(1).get<double>(), 0.077);
  EXPECT_EQ(analysis.at("coupled_condition").size(), 50u);
  EXPECT_EQ(analysis.at("axes").at(1).at("decoupled_condition").size(), 50u);
  EXPECT_FALSE(analysis.contains("sample_time_sweep"));  // not a sampled continuous plant
}

TEST(DlcCliTest, AnalyzeMethodIsChosenOrRefused) {
  const FreshDir dir("analyze_method");
  ExpectOneLineError(RunDlc({"analyze", kExample1, "--out", (dir / "out").string(), "--method",
                             "fast"}, dir),
                     2, "--method: fast not in {auto,dense,matrix-free}");
  const Outcome run = RunDlc(
      {"analyze", kExample1, "--method", "matrix-free", "--out", (dir / "out").string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  std::ifstream in(dir / "out" / "analysis.json");
  EXPECT_EQ(nlohmann::json::parse(in).at("method"), "matrix-free");
}

TEST(DlcCliTest, AnalyzeRobotSweepsSampleTimesAndPlots) {
  const FreshDir dir("analyze2");
  const fs::path out = dir / "out";
  const Outcome run = RunDlc({"analyze", kExample2, "--out", out.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  std::ifstream in(out / "analysis.json");
  const nlohmann::json analysis = nlohmann::json::parse(in);
  EXPECT_LT(analysis.at("spectral_radius").get<double>(), 1.0);  // T = 0.1 converges
  EXPECT_EQ(analysis.at("input_matrix").size(), 10u);
  EXPECT_EQ(analysis.at("step_eigenvalues").size(), 10u);
  const nlohmann::json& sweep = analysis.at("sample_time_sweep");
  ASSERT_EQ(sweep.size(), 6u);
  EXPECT_DOUBLE_EQ(sweep.at(0).at("sample_time").get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(sweep.at(1).at("sample_time").get<double>(), 0.05);
  // Result 2 / Figs. 6-7: halving T roughly halves the input coupling.
  const double halved = sweep.at(1).at("max_coupling_ratio").get<double>() /
                        sweep.at(0).at("max_coupling_ratio").get<double>();
  EXPECT_GT(halved, 0.35);
  EXPECT_LT(halved, 0.65);
  for (const auto& row : sweep) {
    EXPECT_EQ(row.at("steps").get<int>(),
              static_cast<int>(std::lround(1.0 / row.at("sample_time").get<double>())));
    EXPECT_LT(row.at("spectral_radius").get<double>(), 1.0);
  }
  EXPECT_TRUE(IsSvg(out / "input_matrix.svg"));
  EXPECT_TRUE(IsSvg(out / "step_eigenvalues.svg"));
}

// --- The behaviour every program shares, one table row per program ---------------------------

// One program and the arguments that provoke each behaviour. "@DIR@" stands for the test's
// scratch folder; an empty list: the program has no such case.
struct ProgramCli {
  std::string program;
  std::vector<std::string> unknown_option;  // has --bogus, and lacks a required option too
  std::vector<std::string> bad_number;      // a number out of range
  std::string bad_number_message;           // what the error line says about it
  std::vector<std::string> missing_scenario;  // a scenario file that does not exist
  std::string help_option, help_default;      // --help shows this option with this default
};

// ctest lists a case by its program, not by gtest's dump of the struct's bytes.
void PrintTo(const ProgramCli& cli, std::ostream* out) { *out << cli.program; }

const std::vector<ProgramCli>& Programs() {
  static const std::vector<ProgramCli> programs = {
      {"dlc", {"simulate", "--bogus"}, {}, "", {"simulate", "@DIR@/nope.yaml", "--out", "@DIR@/out"},
       "", ""},
      {"plant_server", {"--bogus"}, {"--scenario", kExample1, "--peer-timeout", "-1"},
       "--peer-timeout: must be > 0 (got -1)", {"--scenario", "@DIR@/nope.yaml"},
       "--retransmit-ms", "20"},
      {"axis_agent", {"--bogus", "--axis", "0"},
       {"--scenario", kExample1, "--axis", "0", "--peer-timeout", "-1"},
       "--peer-timeout: must be > 0 (got -1)", {"--scenario", "@DIR@/nope.yaml", "--axis", "0"},
       "--peer-timeout", "10"},
      {"coordinator", {"--bogus", "--out", "@DIR@/out"},
       {"--scenario", kExample1, "--out", "@DIR@/out", "--session", "-3"},
       "--session: must be >= 0 (got -3)", {"--scenario", "@DIR@/nope.yaml", "--out", "@DIR@/out"},
       "--peer-timeout", "10"},
      {"nfqueue_delay", {"--bogus"}, {"--delay-ms", "-5"}, "--delay-ms: must be >= 0 (got -5)", {},
       "--seed", "1"},
  };
  return programs;
}

class ProgramCliTest : public ::testing::TestWithParam<ProgramCli> {
 protected:
  void SetUp() override {
    if (!fs::exists(binary())) GTEST_SKIP() << binary() << " is not built";
  }
  std::string binary() const { return kBin + GetParam().program; }
  Outcome RunIt(std::vector<std::string> args) const {
    for (std::string& arg : args) {
      const std::size_t at = arg.find("@DIR@");
      if (at != std::string::npos) arg.replace(at, 5, dir_.string());
    }
    return RunProgram(binary(), args, dir_);
  }
  // A usage error: exit 2, exactly one line on stderr, "<program>: error: ... (see <command>
  // --help)" containing `needle`, nothing on stdout; <command> is the program, or the program
  // and the subcommand the usage error is of ("dlc simulate").
  void ExpectUsageError(const Outcome& run, const std::string& needle,
                        const std::string& command = "") const {
    const std::string& program = GetParam().program;
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_TRUE(run.out.empty()) << run.out.front();
    ASSERT_EQ(run.err.size(), 1u) << "stderr has " << run.err.size() << " lines";
    const std::string& line = run.err.front();
    EXPECT_EQ(line.rfind(program + ": error: ", 0), 0u) << line;
    const std::string see = " (see " + (command.empty() ? program : command) + " --help)";
    EXPECT_TRUE(line.size() > see.size() && line.compare(line.size() - see.size(), see.size(),
                                                         see) == 0)
        << line;
    EXPECT_NE(line.find(needle), std::string::npos) << line;
  }

  // "HelpShowsTheDefaults/dlc" -> "HelpShowsTheDefaults_dlc": one folder, removed whole.
  static std::string FolderName() {
    std::string name = dlc::test::CurrentTestName();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    return name;
  }
  const FreshDir dir_{FolderName()};
};

TEST_P(ProgramCliTest, NoArgumentsIsOneUsageErrorLine) {
  const std::string& program = GetParam().program;
  const std::string needle = program == "dlc"             ? "a subcommand is required"
                             : program == "nfqueue_delay" ? "--delay-ms is required"
                             : program == "coordinator"   ? "--out is required"
                                                          : "--scenario or --config is required";
  ExpectUsageError(RunIt({}), needle);
}

TEST_P(ProgramCliTest, UnknownOptionIsNamedBeforeTheMissingRequiredOne) {
  const Outcome run = RunIt(GetParam().unknown_option);
  // dlc's case is of a subcommand, whose own --help the line points to (issue 16).
  ExpectUsageError(run, "unknown option '--bogus'",
                   GetParam().program == "dlc" ? "dlc " + GetParam().unknown_option.front()
                                               : std::string());
  if (!run.err.empty()) {
    EXPECT_EQ(run.err.front().find("required"), std::string::npos) << run.err.front();
  }
}

TEST_P(ProgramCliTest, BadNumberIsAShortLine) {
  if (GetParam().bad_number.empty()) GTEST_SKIP() << "no numeric option";
  const Outcome run = RunIt(GetParam().bad_number);
  ExpectUsageError(run, GetParam().bad_number_message);
  // Not CLI11's "Value -1 not in range 0.000000 to 1797693134862315708...".
  if (!run.err.empty()) {
    EXPECT_LT(run.err.front().size(), 120u) << run.err.front();
  }
}

TEST_P(ProgramCliTest, MissingScenarioFileIsExit2WithOneLine) {
  if (GetParam().missing_scenario.empty()) GTEST_SKIP() << "takes no scenario";
  const Outcome run = RunIt(GetParam().missing_scenario);
  EXPECT_EQ(run.exit_code, 2);
  ASSERT_EQ(run.err.size(), 1u) << "stderr has " << run.err.size() << " lines";
  EXPECT_EQ(run.err.front().rfind(GetParam().program, 0), 0u) << run.err.front();
  EXPECT_NE(run.err.front().find(": error: "), std::string::npos) << run.err.front();
  EXPECT_NE(run.err.front().find((dir_ / "nope.yaml").string()), std::string::npos)
      << run.err.front();
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_P(ProgramCliTest, VersionPrintsTheProjectVersion) {
  const Outcome run = RunIt({"--version"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_TRUE(run.err.empty()) << run.err.front();
  ASSERT_EQ(run.out.size(), 1u);
  EXPECT_EQ(run.out.front(), GetParam().program + " " + DLC_PROJECT_VERSION);
}

TEST_P(ProgramCliTest, HelpShowsTheDefaults) {
  const Outcome run = RunIt({"--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_TRUE(run.err.empty()) << run.err.front();
  ASSERT_FALSE(run.out.empty());
  EXPECT_NE(run.out.front().find(GetParam().program), std::string::npos) << run.out.front();
  if (GetParam().help_option.empty()) return;
  bool found = false;
  for (const std::string& line : run.out) {
    if (line.find("  " + GetParam().help_option + " ") == std::string::npos) continue;
    found = true;
    // CLI11 shows a default as "--peer-timeout FLOAT:POSITIVE=10".
    const std::string shown = "=" + GetParam().help_default;
    const std::size_t at = line.find(shown);
    ASSERT_NE(at, std::string::npos) << line;
    const std::size_t after = at + shown.size();
    EXPECT_TRUE(after == line.size() || line[after] == ' ') << line;
  }
  EXPECT_TRUE(found) << "no line for " << GetParam().help_option;
}

INSTANTIATE_TEST_SUITE_P(AllPrograms, ProgramCliTest, ::testing::ValuesIn(Programs()),
                         [](const ::testing::TestParamInfo<ProgramCli>& info) {
                           return info.param.program;
                         });

TEST(DlcCliTest, UnknownSubcommandListsTheSubcommands) {
  const FreshDir dir("frob");
  const Outcome run = RunDlc({"frob"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  ASSERT_EQ(run.err.size(), 1u);
  EXPECT_EQ(run.err.front(),
            "dlc: error: unknown subcommand 'frob'; use simulate, analyze, split, launch, replay, "
            "spy, plot, keys, watch or scenario (see dlc --help)");
}

// dlc watch runs dlc_watch with its arguments, which answers as every program does, in the
// name the user typed.
TEST(DlcCliTest, WatchTakesItsOptionsLikeEveryProgram) {
  const FreshDir dir("watch_options");
  const Outcome bogus = RunDlc({"watch", "--bogus"}, dir);
  EXPECT_EQ(bogus.exit_code, 2);
  ASSERT_EQ(bogus.err.size(), 1u);
  EXPECT_EQ(bogus.err.front(),
            "dlc watch: error: unknown option '--bogus' (see dlc watch --help)");
  const Outcome negative = RunDlc({"watch", "--repetitions", "-1"}, dir);
  EXPECT_EQ(negative.exit_code, 2);
  ASSERT_EQ(negative.err.size(), 1u);
  EXPECT_EQ(negative.err.front(),
            "dlc watch: error: --repetitions: must be >= 0 (got -1) (see dlc watch --help)");
  const Outcome version = RunDlc({"watch", "--version"}, dir);
  EXPECT_EQ(version.exit_code, 0);
  ASSERT_EQ(version.out.size(), 1u);
  EXPECT_EQ(version.out.front(), std::string("dlc watch ") + DLC_PROJECT_VERSION);
  const Outcome help = RunDlc({"watch", "--help"}, dir);
  EXPECT_EQ(help.exit_code, 0);
  ASSERT_FALSE(help.out.empty());
  EXPECT_NE(help.out.front().find("it never publishes"), std::string::npos) << help.out.front();
  const Outcome missing_keys = RunDlc({"watch", "--keys", (dir.path() / "none.key").string()}, dir);
  EXPECT_EQ(missing_keys.exit_code, 1);
  ASSERT_EQ(missing_keys.err.size(), 1u);
  EXPECT_EQ(missing_keys.err.front().rfind("dlc watch: error: ", 0), 0u) << missing_keys.err.front();
  EXPECT_NE(missing_keys.err.front().find("none.key"), std::string::npos) << missing_keys.err.front();
}

// Reads errors.csv's max_abs_error of `rep` per axis.
std::vector<double> MaxErrorsOf(const std::vector<std::string>& errors_csv, int rep) {
  std::vector<double> max_errors;
  for (size_t row = 1; row < errors_csv.size(); ++row) {
    std::stringstream fields(errors_csv[row]);
    std::string rep_text, axis, max_abs;
    std::getline(fields, rep_text, ',');
    std::getline(fields, axis, ',');
    std::getline(fields, max_abs, ',');
    if (std::stoi(rep_text) == rep) max_errors.push_back(std::stod(max_abs));
  }
  return max_errors;
}

TEST(DlcCliTest, ScenarioChainWritesAScenarioThatAnalyzesAndConverges) {
  const FreshDir dir("scenario_chain");
  const std::string scenario = (dir / "chain.yaml").string();
  const Outcome generate = RunDlc({"scenario", "chain", "--axes", "3", "--eigenvalue", "0.5",
                                   "--repetitions", "40", "--out", scenario},
                                  dir);
  ASSERT_EQ(generate.exit_code, 0) << (generate.err.empty() ? "" : generate.err.front());
  ASSERT_EQ(generate.out.size(), 1u);
  EXPECT_EQ(generate.out.front().rfind("dlc scenario: wrote " + scenario + ": 3 axes", 0), 0u)
      << generate.out.front();

  const Outcome analyze = RunDlc({"analyze", scenario, "--out", (dir / "analysis").string()}, dir);
  ASSERT_EQ(analyze.exit_code, 0) << (analyze.err.empty() ? "" : analyze.err.front());
  std::ifstream in(dir / "analysis" / "analysis.json");
  const nlohmann::json analysis = nlohmann::json::parse(in);
  EXPECT_EQ(analysis.at("num_axes").get<int>(), 3);
  // Result 1: the spectral radius is the λ asked for, below 1: learning converges.
  EXPECT_NEAR(analysis.at("spectral_radius").get<double>(), 0.5, 1e-12);

  const fs::path out = dir / "simulate";
  const Outcome simulate = RunDlc({"simulate", scenario, "--no-plots", "--out", out.string()}, dir);
  ASSERT_EQ(simulate.exit_code, 0) << (simulate.err.empty() ? "" : simulate.err.front());
  const std::vector<std::string> errors = Lines(out / "errors.csv");
  ASSERT_EQ(errors.size(), 1u + 40 * 3);
  const std::vector<double> first = MaxErrorsOf(errors, 1), last = MaxErrorsOf(errors, 40);
  ASSERT_EQ(first.size(), 3u);
  ASSERT_EQ(last.size(), 3u);
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(last[axis], 1e-3 * first[axis]) << axis;
}

TEST(DlcCliTest, ScenarioChainWithoutOutPrintsTheScenario) {
  const FreshDir dir("scenario_chain_stdout");
  const Outcome run = RunDlc({"scenario", "chain", "--axes", "2"}, dir);
  ASSERT_EQ(run.exit_code, 0);
  ASSERT_FALSE(run.out.empty());
  EXPECT_EQ(run.out.front().rfind("# Generated by: dlc scenario chain --axes 2 ", 0), 0u);
  EXPECT_TRUE(run.err.empty());
}

TEST(DlcCliTest, ScenarioChainOutOfRangeIsOneErrorLineNamingTheOption) {
  const FreshDir dir("scenario_chain_bad");
  const Outcome axes = RunDlc({"scenario", "chain", "--axes", "0"}, dir);
  EXPECT_EQ(axes.exit_code, 2);
  ASSERT_EQ(axes.err.size(), 1u);
  EXPECT_EQ(axes.err.front().rfind("dlc: error: --axes: must be >= 1 (got 0)", 0), 0u);
  const Outcome order = RunDlc({"scenario", "chain", "--axes", "2", "--order", "third"}, dir);
  EXPECT_EQ(order.exit_code, 2);
  ASSERT_EQ(order.err.size(), 1u);
  EXPECT_EQ(order.err.front(),
            "dlc: error: --order: unknown order 'third'; use first, second or mixed");
}

}  // namespace

namespace dlc {
namespace {

TEST(DlcCliTest, KeysMakesOneSecretFilePerRoleAndNeverOverwrites) {
  const FreshDir dir("keys");
  const std::string keys = (dir.path() / "set").string();
  const Outcome run = RunDlc({"keys", "--out", keys, "--axes", "2"}, dir);
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out.size(), 5u);  // one line per file, then the summary
  for (const char* role : {"coordinator", "plant", "axis0", "axis1"}) {
    const fs::path file = fs::path(keys) / (std::string(role) + ".key");
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(fs::status(file).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
    EXPECT_EQ(ReadKeyFile(file.string()).role, Role::Parse(role));
  }
  EXPECT_EQ(fs::status(keys).permissions() & fs::perms::all, fs::perms::owner_all);
  const Outcome again = RunDlc({"keys", "--out", keys, "--axes", "2"}, dir);
  EXPECT_EQ(again.exit_code, 1);
  ASSERT_EQ(again.err.size(), 1u);
  EXPECT_NE(again.err.front().find("never overwritten"), std::string::npos) << again.err.front();
}

// --- issue 16: each diagnosis names the real cause (the line before each fix in a comment) ----

// Was: "plant_server: error: key file DIR is incomplete (it needs dlc-keys, ...): make a new
// key set with dlc keys", exit 1.
TEST(DlcCliTest, AKeySetFolderGivenToAProcessNamesItsFileOfIt) {
  const FreshDir dir("keys_folder");
  const std::string keys = (dir.path() / "set").string();
  ASSERT_EQ(RunDlc({"keys", "--out", keys, "--axes", "2"}, dir).exit_code, 0);
  const Outcome plant =
      RunProgram(kBin + "plant_server", {"--scenario", kExample1, "--keys", keys}, dir);
  EXPECT_EQ(plant.exit_code, 1);
  ASSERT_EQ(plant.err.size(), 1u);
  EXPECT_EQ(plant.err.front(), "plant_server: error: --keys " + keys + " is a folder (a key set, "
                               "what dlc launch --keys takes); this process takes its own file "
                               "of it: --keys " + keys + "/plant.key");
  const Outcome agent = RunProgram(
      kBin + "axis_agent", {"--scenario", kExample1, "--axis", "1", "--set",
                            "axes.1.input_influence=0.1", "--keys", keys + "/"}, dir);
  EXPECT_EQ(agent.exit_code, 1);
  ASSERT_EQ(agent.err.size(), 1u);
  EXPECT_NE(agent.err.front().find("this process takes its own file of it: --keys " + keys +
                                   "/axis1.key"),
            std::string::npos)
      << agent.err.front();
  const Outcome coordinator = RunProgram(
      kBin + "coordinator",
      {"--scenario", kExample1, "--out", (dir.path() / "out").string(), "--keys", keys}, dir);
  EXPECT_EQ(coordinator.exit_code, 1);
  ASSERT_FALSE(coordinator.err.empty());
  EXPECT_NE(coordinator.err.back().find("--keys " + keys + "/coordinator.key"),
            std::string::npos)
      << coordinator.err.back();
}

// Was: "axis_agent: error: --axis -1: the scenario has axes 0..1", exit 2.
TEST(DlcCliTest, AnAgentWithoutAxisSaysAxisIsRequired) {
  const FreshDir dir("agent_without_axis");
  const Outcome run = RunProgram(kBin + "axis_agent", {"--scenario", kExample1}, dir);
  EXPECT_EQ(run.exit_code, 2);
  ASSERT_EQ(run.err.size(), 1u);
  EXPECT_EQ(run.err.front(), "axis_agent: error: --axis is required with --scenario: which axis "
                             "this agent runs (the scenario has axes 0..1); a --config file of "
                             "dlc split names its own (see axis_agent --help)");
}

// Was: "dlc: error: unknown option '--axes' (see dlc --help)" and "dlc: error: A subcommand is
// required (see dlc --help)", both exit 2.
TEST(DlcCliTest, ANestedSubcommandIsListedLikeTheProgramsOwn) {
  const FreshDir dir("scenario_subcommands");
  const Outcome ring = RunDlc({"scenario", "ring", "--axes", "4"}, dir);
  EXPECT_EQ(ring.exit_code, 2);
  ASSERT_EQ(ring.err.size(), 1u);
  EXPECT_EQ(ring.err.front(), "dlc: error: unknown subcommand 'ring' of dlc scenario; use chain "
                              "(see dlc scenario --help)");
  const Outcome none = RunDlc({"scenario"}, dir);
  EXPECT_EQ(none.exit_code, 2);
  ASSERT_EQ(none.err.size(), 1u);
  EXPECT_EQ(none.err.front(),
            "dlc: error: dlc scenario needs a subcommand; use chain (see dlc scenario --help)");
}

// Was: "dlc: error: dlc keys: DIR/coordinator.key exists; ..." (exit 1) and "dlc: error:
// --axes: Value 0 not in range 1 to 1000 (see dlc --help)" (exit 2).
TEST(DlcCliTest, ASubcommandsErrorsSayItOnceAndPointToItsHelp) {
  const FreshDir dir("subcommand_errors");
  const std::string keys = (dir.path() / "set").string();
  ASSERT_EQ(RunDlc({"keys", "--out", keys, "--axes", "2"}, dir).exit_code, 0);
  const Outcome again = RunDlc({"keys", "--out", keys, "--axes", "2"}, dir);
  EXPECT_EQ(again.exit_code, 1);
  ASSERT_EQ(again.err.size(), 1u);
  EXPECT_EQ(again.err.front(), "dlc: error: " + keys + "/coordinator.key exists; a key set is "
                               "never overwritten: remove the old set or choose another --out");
  const Outcome zero = RunDlc({"keys", "--out", keys, "--axes", "0"}, dir);
  EXPECT_EQ(zero.exit_code, 2);
  ASSERT_EQ(zero.err.size(), 1u);
  EXPECT_EQ(zero.err.front(), "dlc: error: --axes: must be an integer in 1..1000 (got 0) (see "
                              "dlc keys --help)");
}

// Was: "--axes INT:INT in [1 - 1000]=0 REQUIRED", "--repetitions TEXT=[]",
// "--peer-timeout FLOAT:POSITIVE=10", "--config TEXT Excludes: --scenario --set".
TEST(DlcCliTest, HelpReadsAsText) {
  const FreshDir dir("help_text");
  const auto line_of = [&](const std::vector<std::string>& args, const std::string& option) {
    const Outcome help = RunProgram(args.front(), {args.begin() + 1, args.end()}, dir);
    EXPECT_EQ(help.exit_code, 0);
    for (const std::string& line : help.out) {
      if (line.rfind("  " + option + " ", 0) == 0) return line;
    }
    return std::string("no line for ") + option;
  };
  const auto starts = [](const std::string& line, const std::string& head) {
    EXPECT_EQ(line.rfind(head, 0), 0u) << line;
  };
  starts(line_of({kDlc, "keys", "--help"}, "--axes"), "  --axes INT (in 1..1000) REQUIRED");
  starts(line_of({kDlc, "scenario", "chain", "--help"}, "--axes"), "  --axes INT REQUIRED");
  starts(line_of({kDlc, "plot", "--help"}, "--repetitions"), "  --repetitions TEXT");
  starts(line_of({kDlc, "plot", "--help"}, "--format"), "  --format {svg,png}=svg");
  starts(line_of({kBin + "plant_server", "--help"}, "--peer-timeout"),
         "  --peer-timeout FLOAT=10 (> 0)");
  starts(line_of({kBin + "plant_server", "--help"}, "--config"),
         "  --config TEXT (not with --scenario or --set)");
}

// Was: "plant.coupling_matrix.1: every row needs 2 numbers, like row 0 (got a list)", and with a
// short row 0 "every row needs 1 numbers, like row 0"; exit 2 both.
TEST(DlcCliTest, AShortMatrixRowSaysItsCountAndTheExpectedOne) {
  const FreshDir dir("short_row");
  const Outcome short_row = RunDlc({"simulate", kExample1, "--set",
                                    "plant.coupling_matrix=[[0, 1], [1]]", "--out",
                                    (dir.path() / "out").string()}, dir);
  EXPECT_EQ(short_row.exit_code, 2);
  ASSERT_EQ(short_row.err.size(), 1u);
  EXPECT_EQ(short_row.err.front(), "dlc: error: " + kExample1 + ": plant.coupling_matrix.1: "
                                   "row 1 has 1 number, expected 2 (the total state dimension)");
  const Outcome short_first = RunDlc({"simulate", kExample1, "--set",
                                      "plant.coupling_matrix=[[0], [1, 0]]", "--out",
                                      (dir.path() / "out").string()}, dir);
  EXPECT_EQ(short_first.exit_code, 2);
  ASSERT_EQ(short_first.err.size(), 1u);
  EXPECT_NE(
      short_first.err.front().find("plant.coupling_matrix.0: row 0 has 1 number, expected 2"),
      std::string::npos)
      << short_first.err.front();
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "errors.csv"));
}

// Was: nothing; the 3 rows were interpolated linearly in silence (exit 0). Now one note, and
// the same results.
TEST(DlcCliTest, ASparseTrajectoryTableIsSaidToBeInterpolated) {
  const FreshDir dir("sparse_table");
  std::ofstream(dir.path() / "tri.csv") << "t,position\n0,0\n0.5,0.5\n1,0\n";
  std::ifstream in(kExample1);
  std::stringstream text;
  text << in.rdbuf();
  std::string scenario = text.str();
  const std::string s1 = "- {trajectory: s1}";
  ASSERT_NE(scenario.find(s1), std::string::npos);
  scenario.replace(scenario.find(s1), s1.size(), "- {trajectory_csv: tri.csv}");
  const fs::path path = dir.path() / "tri.yaml";
  std::ofstream(path) << scenario;
  const Outcome run = RunDlc({"simulate", path.string(), "--no-plots", "--out",
                              (dir.path() / "out").string()}, dir);
  EXPECT_EQ(run.exit_code, 0);
  ASSERT_EQ(run.err.size(), 1u);
  EXPECT_EQ(run.err.front(), "dlc simulate: note: axes.0.trajectory_csv: 48 of the 51 samples "
                             "y*(kT) fall between the table's 3 rows and are interpolated "
                             "linearly (velocity and acceleration likewise); give a row at "
                             "every t = kT to set each sample");
  // A table with a row at every sample gets no note.
  std::ofstream every(dir.path() / "every.csv");
  every << "t,position\n";
  for (int k = 0; k <= 50; ++k) every << k * 0.02 << "," << 0.01 * k << "\n";
  every.close();
  scenario.replace(scenario.find("tri.csv"), 7, "every.csv");
  std::ofstream(path) << scenario;
  const Outcome quiet = RunDlc({"simulate", path.string(), "--no-plots", "--out",
                                (dir.path() / "quiet").string()}, dir);
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_TRUE(quiet.err.empty()) << quiet.err.front();
}

TEST(DlcCliTest, LaunchRefusesAKeySetThatIsNotOneBeforeStartingAnything) {
  const FreshDir dir("launch_keys");
  const std::string a = (dir.path() / "a").string(), b = (dir.path() / "b").string();
  ASSERT_EQ(RunDlc({"keys", "--out", a, "--axes", "2"}, dir).exit_code, 0);
  ASSERT_EQ(RunDlc({"keys", "--out", b, "--axes", "2"}, dir).exit_code, 0);
  fs::remove(fs::path(a) / "axis1.key");
  fs::copy_file(fs::path(b) / "axis1.key", fs::path(a) / "axis1.key");
  const Outcome run = RunDlc({"launch", kExample1, "--keys", a, "--out",
                              (dir.path() / "out").string()}, dir);
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_FALSE(run.err.empty());
  EXPECT_NE(run.err.back().find("axis1.key is of another key set"), std::string::npos)
      << run.err.back();
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "logs")) << "started processes anyway";
}

// --- The guard against runaway learning (issue 16): what dlc simulate prints, and its exit.

// `dlc scenario chain --axes 4` written into `dir` (the issue's chain).
std::string Chain4(const FreshDir& dir) {
  const std::string scenario = (dir / "chain4.yaml").string();
  const Outcome generate = RunDlc({"scenario", "chain", "--axes", "4", "--out", scenario}, dir);
  EXPECT_EQ(generate.exit_code, 0) << (generate.err.empty() ? "" : generate.err.front());
  return scenario;
}

// Was: 60 repetitions up to 4.6e38, exit 0, not a word. Now the forecast names axes.0.gain
// (not learning.eigenvalue, which is 0.66), and the generated file's limits stop the run.
TEST(DlcCliTest, SimulateOfADivergingGainWarnsNamingItAndStopsAtTheLimit) {
  const FreshDir dir("runaway_gain");
  const std::string scenario = Chain4(dir);
  const fs::path out = dir / "out";
  const Outcome run =
      RunDlc({"simulate", scenario, "--set", "axes.0.gain=20", "--out", out.string()}, dir);
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_FALSE(run.out.empty());
  EXPECT_EQ(run.out.front().rfind("predicted by the lifted analysis: spectral radius 2 >= 1: "
                                  "learning diverges (axes.0.gain); σ_max ",
                                  0),
            0u)
      << run.out.front();
  ASSERT_EQ(run.err.size(), 2u) << "the warning, then the stop";
  EXPECT_EQ(run.err[0].rfind("dlc simulate: warning: learning will diverge: spectral radius 2 "
                             ">= 1 because of axes.0.gain (axis 0's own loop",
                             0),
            0u)
      << run.err[0];
  EXPECT_EQ(run.err[1].rfind("dlc: error: stopped at repetition ", 0), 0u) << run.err[1];
  EXPECT_NE(run.err[1].find(", axis 0: max|e| "), std::string::npos) << run.err[1];
  EXPECT_NE(run.err[1].find(" is beyond limits.max_error 1000"), std::string::npos) << run.err[1];
  EXPECT_GT(Lines(out / "errors.csv").size(), 1u) << "the repetitions done are kept";
}

// Was: inf, then nan, exit 0, and dlc plot refused the folder. Now: exit 1 at the first
// repetition that is not finite, naming it and the axis, the ones before kept and plottable.
TEST(DlcCliTest, SimulateStopsAtTheFirstNumberThatIsNotFiniteAndPlotReadsTheRest) {
  const FreshDir dir("runaway_overflow");
  const fs::path out = dir / "out";
  const Outcome run = RunDlc({"simulate", kExample1, "--set", "axes.0.gain=1e6", "--set",
                              "limits.max_error=0", "--set", "limits.max_input=0", "--set",
                              "repetitions=100", "--out", out.string()},
                             dir);
  EXPECT_EQ(run.exit_code, 1);
  ASSERT_FALSE(run.err.empty());
  const std::string& stop = run.err.back();
  EXPECT_EQ(stop.rfind("dlc: error: stopped at repetition ", 0), 0u) << stop;
  EXPECT_NE(stop.find(", axis 0: rms(e) inf is not finite: learning runs away"),
            std::string::npos)
      << stop;
  EXPECT_NE(stop.find("repetitions done are in errors.csv and history.csv"), std::string::npos)
      << stop;
  const int stopped_at = std::stoi(stop.substr(std::string("dlc: error: stopped at repetition ").size()));
  EXPECT_EQ(Lines(out / "errors.csv").size(), 1u + 2 * (stopped_at - 1));
  for (const std::string& line : Lines(out / "errors.csv")) {
    EXPECT_EQ(line.find("inf"), std::string::npos) << line;
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
  }
  const Outcome plot = RunDlc({"plot", out.string()}, dir);
  EXPECT_EQ(plot.exit_code, 0) << (plot.err.empty() ? "" : plot.err.front());
  EXPECT_TRUE(IsSvg(out / "error_per_repetition.svg"));
}

// Was: an early stop at the tolerance printed nothing and the plots lacked `last`.
TEST(DlcCliTest, AnEarlyStopAtTheToleranceSaysWhereAndPlotsTheLastRepetitionRun) {
  const FreshDir dir("tolerance_stop");
  const fs::path out = dir / "out";
  const Outcome run =
      RunDlc({"simulate", kExample1, "--set", "tolerance=1e-3", "--out", out.string()}, dir);
  ASSERT_EQ(run.exit_code, 0) << (run.err.empty() ? "" : run.err.front());
  EXPECT_TRUE(run.err.empty()) << run.err.front();
  const std::vector<std::string> errors = Lines(out / "errors.csv");
  const int last = static_cast<int>((errors.size() - 1) / 2);
  ASSERT_GT(last, 10);
  ASSERT_LT(last, 51);
  std::string said;
  for (const std::string& line : run.out) {
    if (line.rfind("dlc simulate: stopped at", 0) == 0) said = line;
  }
  EXPECT_EQ(said.rfind("dlc simulate: stopped at repetition " + std::to_string(last) +
                           " of 51: every axis's max|e| is below tolerance 0.001 (the largest ",
                       0),
            0u)
      << said;
  std::ifstream svg(out / "error_history_axis0.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(">rep " + std::to_string(last) + "<"), std::string::npos)
      << "the last repetition run is drawn";
}

}  // namespace
}  // namespace dlc
