#pragma once

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace dlc {

/// What every program of the project (dlc, plant_server, axis_agent, coordinator, nfqueue_delay)
/// does alike on its command line: exit codes, --version, --help with the defaults, short range
/// messages and errors of exactly one line, "<program>: error: <message>".

/// Exit codes of every program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;         ///< a runtime failure; one line on stderr says why
inline constexpr int kExitBadUsage = 2;       ///< bad usage or a bad scenario; one line says why
/// The input ended before the run did (dlc replay of a log cut short): the results hold what it
/// held, said to be partial.
inline constexpr int kExitPartial = 3;
inline constexpr int kExitInterrupted = 130;  ///< SIGINT/SIGTERM ended it first

/// The project's version (CMake's PROJECT_VERSION), e.g. "0.1.0".
const char* ProjectVersion();

/// Sets up `app` as `program`: its name in --help, --version printing "<program> <version>", and
/// the default of every option added afterwards shown in --help. Call before adding options.
void ConfigureCommandLine(CLI::App& app, const std::string& program);

/// Parses the command line. Returns nothing when the program should go on; otherwise the exit
/// code main() returns: kExitOk after --help or --version (printed on stdout), kExitBadUsage
/// after a usage error, reported as one line "<program>: error: <message> (see <program>
/// --help)", or "(see <program> <subcommand> --help)" for a subcommand's. An argument that is
/// not recognised is named first, even when a required option is missing too; a first
/// positional of a program (or subcommand) with subcommands that is none of them is an unknown
/// subcommand.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv);

/// Validators whose message is short, e.g. "--peer-timeout: must be > 0 (got -1)".
CLI::Validator PositiveNumber();
/// Likewise for a number >= 0, e.g. "must be >= 0 (got -1)".
CLI::Validator NonNegativeNumber();
/// An integer in [min, max], e.g. "--axes: must be an integer in 1..1000 (got 0)" (not CLI11's
/// "Value 0 not in range 1 to 1000"); --help shows "(in 1..1000)".
CLI::Validator IntegerRange(int min, int max);

/// `message` with line breaks turned into spaces.
std::string OneLine(std::string message);

/// Writes "<who>: error: <message>" as one line on stderr and returns `exit_code`.
int ReportError(const std::string& who, const std::string& message, int exit_code);

/// Runs `body` and returns its exit code. An exception escaping it becomes one line
/// "<who>: error: <what>" on stderr: a dlc::ScenarioError exits kExitBadUsage, anything else
/// kExitFailed.
int RunReportingErrors(const std::string& who, const std::function<int()>& body);

}  // namespace dlc
