#include "dlc/app/command_line.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <vector>

#include "dlc/common/scenario_error.h"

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

/// The deepest subcommand the command line named (`app` itself when it named none): the one
/// whose usage went wrong, and whose --help to point at.
CLI::App* Selected(CLI::App& app) {
  CLI::App* selected = &app;
  while (!selected->get_subcommands().empty()) selected = selected->get_subcommands().front();
  return selected;
}

/// "dlc", "dlc scenario", "dlc scenario chain".
std::string CommandPath(const CLI::App* app) {
  std::string path = app->get_name();
  for (const CLI::App* parent = app->get_parent(); parent != nullptr;
       parent = parent->get_parent()) {
    path = parent->get_name() + " " + path;
  }
  return path;
}

/// The message for a failed parse: an unrecognised argument before CLI11's own complaint, since
/// CLI11 reports a missing required option first although a misspelt one is usually the cause.
/// A subcommand's own subcommands are listed like the program's (`dlc scenario ring`).
std::string UsageMessage(CLI::App& app, const CLI::ParseError& error) {
  CLI::App* selected = Selected(app);
  std::vector<std::string> subcommands;
  for (const CLI::App* sub : selected->get_subcommands([](CLI::App*) { return true; })) {
    subcommands.push_back(sub->get_name());
  }
  const bool nested = selected != &app;
  // Selected() has no subcommand given: if it has any, one was needed.
  const bool no_subcommand_given = !subcommands.empty();
  const std::vector<std::string> own_extras = selected->remaining(false);
  if (no_subcommand_given && !own_extras.empty() && !LooksLikeOption(own_extras.front())) {
    return "unknown subcommand '" + own_extras.front() + "'" +
           (nested ? " of " + CommandPath(selected) : std::string()) + "; use " +
           Alternatives(subcommands);
  }
  const std::vector<std::string> extras = app.remaining(true);
  for (const std::string& extra : extras) {
    if (LooksLikeOption(extra)) return "unknown option '" + extra.substr(0, extra.find('=')) + "'";
  }
  if (!extras.empty()) return "unexpected argument '" + extras.front() + "'";
  if (no_subcommand_given) {
    return (nested ? CommandPath(selected) + " needs a subcommand"
                   : std::string("a subcommand is required")) +
           "; use " + Alternatives(subcommands);
  }
  return OneLine(error.what());
}

/// --help lines that read as text: "--axes INT (in [1 - 1000]) REQUIRED",
/// "--peer-timeout FLOAT=10 (> 0)", "--set TEXT ...", not CLI11's "INT:INT in [1 - 1000]=0
/// REQUIRED" and "TEXT=[]": a validator's description follows the type in parentheses (or
/// names it, for text), and no default is shown for a required option or an empty list.
class ReadableFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* option) const override {
    if (!option->get_option_text().empty()) return " " + option->get_option_text();
    std::string out;
    if (option->get_type_size() != 0) {
      // get_type_name() is "TYPE[:VALIDATOR]...".
      const std::string full = option->get_type_name();
      std::string type = full.substr(0, full.find(':'));
      std::vector<std::string> constraints;
      for (std::size_t at = full.find(':'); at != std::string::npos;) {
        const std::size_t next = full.find(':', at + 1);
        std::string constraint =
            full.substr(at + 1, next == std::string::npos ? next : next - at - 1);
        if (constraint.rfind(type + " ", 0) == 0) constraint.erase(0, type.size() + 1);
        if (!constraint.empty()) constraints.push_back(constraint);
        at = next;
      }
      if (type == "TEXT" && constraints.size() == 1) {
        type = constraints.front();  // FILE, DIR, {svg,png}: a name says more than TEXT
        constraints.clear();
      }
      if (!type.empty()) out += " " + type;
      const std::string shown = option->get_default_str();
      if (!option->get_required() && !shown.empty() && shown != "[]") out += "=" + shown;
      for (const std::string& constraint : constraints) out += " (" + constraint + ")";
      if (option->get_expected_max() == CLI::detail::expected_max_vector_size) {
        out += " ...";
      } else if (option->get_expected_min() > 1) {
        out += " x " + std::to_string(option->get_expected());
      }
      if (option->get_required()) out += " REQUIRED";
    }
    for (const CLI::Option* needed : option->get_needs()) {
      out += " (needs " + needed->get_name() + ")";
    }
    std::vector<std::string> excluded;
    for (const CLI::Option* other : option->get_excludes()) excluded.push_back(other->get_name());
    if (!excluded.empty()) out += " (not with " + Alternatives(excluded) + ")";
    return out;
  }
};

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
  app.formatter(std::make_shared<ReadableFormatter>());  // subcommands added later inherit it
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return ReportError(app.get_name(),
                       UsageMessage(app, e) + " (see " + CommandPath(Selected(app)) + " --help)",
                       kExitBadUsage);
  }
  return std::nullopt;
}

CLI::Validator PositiveNumber() {
  return NumberValidator("> 0", "positive", "> 0", [](double x) { return x > 0; });
}

CLI::Validator IntegerRange(int min, int max) {
  const std::string range = std::to_string(min) + ".." + std::to_string(max);
  return CLI::Validator(
      [min, max, range](std::string& input) -> std::string {
        const char* begin = input.c_str();
        char* end = nullptr;
        const long value = std::strtol(begin, &end, 10);
        if (end == begin || *end != '\0' || value < min || value > max) {
          return "must be an integer in " + range + " (got " + input + ")";
        }
        return std::string();
      },
      "in " + range, "integer range");
}

CLI::Validator NonNegativeNumber() {
  return NumberValidator(">= 0", "non-negative", ">= 0", [](double x) { return x >= 0; });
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
