#include "cli/command_line.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <vector>

#include "core/scenario_error.h"

#ifndef DLC_PROJECT_VERSION
#error "DLC_PROJECT_VERSION must be defined (cli/CMakeLists.txt passes PROJECT_VERSION)"
#endif

namespace dlc {
namespace {

/// An argument CLI11 would read as an option ("-x", "--name", "--name=value"), not a number.
bool LooksLikeOption(const std::string& argument) {
  if (argument.size() < 2 || argument[0] != '-') return false;
  const unsigned char second = static_cast<unsigned char>(argument[1]);
  return !(std::isdigit(second) || second == '.');
}

/// "a", "a or b", "a, b or c".
std::string Alternatives(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += names[i];
  }
  return text;
}

/// The message for a failed parse: an unrecognised argument before CLI11's own complaint, since
/// CLI11 reports a missing required option first although a misspelt one is usually the cause.
std::string UsageMessage(CLI::App& app, const CLI::ParseError& error) {
  std::vector<std::string> subcommands;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    subcommands.push_back(sub->get_name());
  }
  const bool no_subcommand_given = !subcommands.empty() && app.get_subcommands().empty();
  const std::vector<std::string> top_level_extras = app.remaining(false);
  if (no_subcommand_given && !top_level_extras.empty() &&
      !LooksLikeOption(top_level_extras.front())) {
    return "unknown subcommand '" + top_level_extras.front() + "'; use " +
           Alternatives(subcommands);
  }
  const std::vector<std::string> extras = app.remaining(true);
  for (const std::string& extra : extras) {
    if (LooksLikeOption(extra)) return "unknown option '" + extra.substr(0, extra.find('=')) + "'";
  }
  if (!extras.empty()) return "unexpected argument '" + extras.front() + "'";
  if (no_subcommand_given) return "a subcommand is required; use " + Alternatives(subcommands);
  return OneLine(error.what());
}

CLI::Validator NumberValidator(const std::string& description, const std::string& name,
                               const std::string& bound, bool (*accept)(double)) {
  return CLI::Validator(
      [bound, accept](std::string& input) -> std::string {
        const char* begin = input.c_str();
        char* end = nullptr;
        const double value = std::strtod(begin, &end);
        if (end == begin || *end != '\0' || !std::isfinite(value)) {
          return "must be a number " + bound + " (got " + input + ")";
        }
        if (!accept(value)) return "must be " + bound + " (got " + input + ")";
        return std::string();
      },
      description, name);
}

}  // namespace

const char* ProjectVersion() { return DLC_PROJECT_VERSION; }

void ConfigureCommandLine(CLI::App& app, const std::string& program) {
  app.name(program);
  app.set_version_flag("--version", program + " " + ProjectVersion(),
                       "print \"" + program + " VERSION\" and exit");
  app.option_defaults()->always_capture_default();
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string program = app.get_name();
    return ReportError(program, UsageMessage(app, e) + " (see " + program + " --help)",
                       kExitBadUsage);
  }
  return std::nullopt;
}

CLI::Validator PositiveNumber() {
  return NumberValidator("POSITIVE", "positive", "> 0", [](double x) { return x > 0; });
}

CLI::Validator NonNegativeNumber() {
  return NumberValidator("NONNEGATIVE", "non-negative", ">= 0", [](double x) { return x >= 0; });
}

std::string OneLine(std::string message) {
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message;
}

int ReportError(const std::string& who, const std::string& message, int exit_code) {
  std::cerr << who << ": error: " << OneLine(message) << std::endl;
  return exit_code;
}

int RunReportingErrors(const std::string& who, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ScenarioError& e) {
    return ReportError(who, e.what(), kExitBadUsage);
  } catch (const std::exception& e) {
    return ReportError(who, e.what(), kExitFailed);
  } catch (...) {
    return ReportError(who, "unknown exception", kExitFailed);
  }
}

}  // namespace dlc
