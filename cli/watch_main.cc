// dlc_watch [--lcm-url URL] [--keys FILE] [--session S] [--repetitions N] [--lines]
//
// `dlc watch`: a live, read-only view of a running session (cli/watch_board.h). It subscribes
// to DLC_REPETITION, PLANT_STATUS and every AXIS<i>_REPORT and publishes nothing: it never
// constructs a message to send. On a terminal it redraws in place; otherwise (or with --lines)
// it prints one line per repetition. It ends when the session's coordinator says STOP or ABORT,
// or on SIGINT/SIGTERM. A program of its own because it needs LCM, which `dlc` never links:
// `dlc watch` runs it.
#include <unistd.h>

#include <cstdint>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/lcm_url.h"
#include "cli/watch_board.h"
#include "dlc/app/command_line.h"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/key_set.h"
#include "dlc/transport/authenticating_bus.h"
#include "dlc/transport/lcm_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"
#include "dlc/transport/private_netns.h"

namespace dlc {
namespace {

// Report channels listened to: beyond any run dlc launch starts (its --axes reach 1000 only for
// generated chains, whose reports the board shows from axis 0 up to this).
constexpr int kWatchedAxes = 256;
constexpr auto kRedrawPeriod = std::chrono::milliseconds(250);

// "checked: A, B; unverified: C" over the channels of a run of `num_axes` axes (0: no key file).
std::string CheckedChannels(const std::function<bool(const std::string&)>& checked,
                            int num_axes) {
  if (num_axes == 0) return "no --keys: nothing is checked, every value shown is unverified";
  std::vector<std::string> channels = {RepetitionChannel(), PlantStatusChannel()};
  for (int axis = 0; axis < num_axes; ++axis) channels.push_back(AxisReportChannel(axis));
  std::string yes, no;
  for (const std::string& channel : channels) {
    std::string& list = checked(channel) ? yes : no;
    list += (list.empty() ? "" : ", ") + channel;
  }
  return "checked: " + (yes.empty() ? std::string("none") : yes) +
         "; unverified: " + (no.empty() ? std::string("none") : no);
}

int Main(int argc, char** argv) {
  CLI::App app{"dlc watch: a live, read-only view of a running session (it never publishes)"};
  ConfigureCommandLine(app, "dlc watch");
  std::string lcm_url, keys_path;
  std::int64_t session = 0;
  int repetitions = 0;
  bool lines = false;
  app.add_option("--lcm-url", lcm_url, "LCM provider URL of the run; empty: LCM's default");
  app.add_option("--keys", keys_path,
                 "a key file of the run's key set (dlc keys): the channels it has a key for are "
                 "checked, the rest shown as unverified");
  app.add_option("--session", session, "watch this session only; 0: the latest started");
  app.add_option("--repetitions", repetitions,
                 "the run's repetitions, for the time left (the messages do not carry it)")
      ->check(NonNegativeNumber());
  app.add_flag("--lines", lines, "one line per repetition even on a terminal");
  if (const std::optional<int> exit = ParseCommandLine(app, argc, argv)) return *exit;

  std::unique_ptr<AuthenticatingBus> auth;
  int file_axes = 0;
  std::optional<KeyFile> file;
  if (!keys_path.empty()) {
    file = ReadKeyFile(keys_path);  // a bad file is named before anything else
    file_axes = file->num_axes;
  }
  if (IsMulticastUrl(lcm_url) && !InsidePrivateNetworkNamespace() && !HasMulticastRoute()) {
    // LCM would join the run's group on the host's external interface.
    throw std::runtime_error(
        "this host has no multicast route for LCM (ip route show 224.0.0.0/4 is empty); watch "
        "from inside the run's network namespace, or add the route the run uses: sudo ip route "
        "add 224.0.0.0/4 dev lo (a dlc launch without one runs in a namespace of its own, "
        "which nothing outside it hears)");
  }
  LcmBus lcm(lcm_url);
  if (file) auth = std::make_unique<AuthenticatingBus>(lcm, PolicyFor(*file));

  // A channel the key file can check goes through the authenticating bus; any other is heard
  // unchecked and marked so.
  auto checked = [&](const std::string& channel) {
    return auth != nullptr && auth->policy().channels.count(channel) > 0;
  };
  auto bus_for = [&](const std::string& channel) -> Bus& {
    if (checked(channel)) return *auth;
    return lcm;
  };

  WatchBoard board({session, repetitions, 12});
  const bool redraw = !lines && ::isatty(STDOUT_FILENO);
  const std::string repetition = RepetitionChannel();
  bus_for(repetition).Subscribe<repetition_t>(repetition, [&](const repetition_t& message) {
    board.OnRepetition(message, checked(repetition), lcm.Now());
    if (board.ended()) lcm.Stop();
  });
  const std::string status = PlantStatusChannel();
  bus_for(status).Subscribe<plant_status_t>(status, [&](const plant_status_t& message) {
    board.OnPlantStatus(message, checked(status));
  });
  for (int axis = 0; axis < kWatchedAxes; ++axis) {
    const std::string channel = AxisReportChannel(axis);
    const bool verified = checked(channel);
    bus_for(channel).Subscribe<axis_report_t>(
        channel, [&board, verified](const axis_report_t& message) {
          board.OnReport(message, verified);
        });
  }

  auto rejected = [&] {
    std::string text = auth ? auth->auth_rejections()->ToString() : "none checked (no --keys)";
    if (lcm.decode_failures() > 0) {
      text += ", " + std::to_string(lcm.decode_failures()) + " undecodable";
    }
    return text;
  };
  auto show = [&] {
    if (redraw) {
      std::cout << "\x1b[H\x1b[2J" << board.Screen(lcm.Now(), rejected()) << std::flush;
    }
    for (const std::string& line : board.TakeLines()) {
      if (!redraw) std::cout << line << "\n";
    }
    std::cout << std::flush;
  };
  std::function<void()> tick = [&] {
    show();
    lcm.ScheduleAt(lcm.Now() + kRedrawPeriod, tick);
  };
  if (!redraw) {
    std::cout << "dlc watch: listening on " << (lcm_url.empty() ? "LCM's default URL" : lcm_url)
              << (session != 0 ? ", session " + std::to_string(session) : std::string())
              << std::endl;
    std::cout << "dlc watch: " << CheckedChannels(checked, file_axes) << std::endl;
  }
  tick();
  const bool interrupted = lcm.Run();
  show();
  if (redraw) {
    std::cout << "\n";
  } else {
    std::cout << "dlc watch: rejected here: " << rejected() << "; "
              << board.other_session_messages() << " messages of other sessions" << std::endl;
  }
  return interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) {
  return dlc::RunReportingErrors("dlc watch", [&] { return dlc::Main(argc, argv); });
}
