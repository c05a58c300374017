// dlc_watch [--lcm-url URL] [--keys FILE] [--repetitions N]: what `dlc watch` runs (dlc links no
// LCM; this program does). A live, read-only view of the session running on LCM (SessionView):
// redrawn in place five times a second on a terminal, one line per completed repetition when
// stdout is not one. It subscribes to DLC_REPETITION, PLANT_STATUS and AXIS<i>_REPORT and never
// publishes. With --keys (any process's key file of the run) it checks, with an
// AuthenticatingBus, the channels that file holds a key for, and marks the figures of the
// others unverified. Ends on SIGINT or SIGTERM (exit 0).
#include <unistd.h>

#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/session_view.h"
#include "dlc/app/command_line.h"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/key_set.h"
#include "dlc/transport/authenticating_bus.h"
#include "dlc/transport/lcm_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {
namespace {

double Seconds(Bus::TimePoint t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

int Main(int argc, char** argv) {
  CLI::App app{"dlc watch: a live, read-only view of a running dlc session"};
  ConfigureCommandLine(app, "dlc watch");
  std::string lcm_url, keys_path;
  int repetitions = 0;
  app.add_option("--lcm-url", lcm_url, "LCM provider URL of the run; default: LCM's own (udpm)");
  app.add_option("--keys", keys_path,
                 "a key file of the run (any process's): what it holds a key for is checked, "
                 "the rest shown unverified");
  app.add_option("--repetitions", repetitions,
                 "the run's repetitions, for the time left (the wire does not say)")
      ->check(NonNegativeNumber());
  if (const std::optional<int> exit_code = ParseCommandLine(app, argc, argv)) return *exit_code;

  return RunReportingErrors("dlc watch", [&] {
    LcmBus lcm(lcm_url);
    std::unique_ptr<AuthenticatingBus> auth;
    if (!keys_path.empty()) auth = std::make_unique<AuthenticatingBus>(lcm, PolicyFor(ReadKeyFile(keys_path)));
    SessionView view(repetitions);
    std::set<std::string> unverified;
    // The bus that checks `channel` when the key file can, else the plain one (marked).
    const auto bus_for = [&](const std::string& channel) -> Bus& {
      if (auth && auth->policy().channels.count(channel) != 0) return *auth;
      if (auth) {
        unverified.insert(channel);
        view.SetUnverified(unverified);
      }
      return lcm;
    };
    const bool terminal = ::isatty(STDOUT_FILENO) != 0;
    bool dirty = true;
    const auto now = [&lcm] { return Seconds(lcm.Now()); };
    const auto update_rejected = [&] {
      long undecodable = lcm.decode_failures() + (auth ? auth->decode_failures() : 0);
      view.SetRejected(auth ? auth->auth_rejections()->ToString() : "not checked (no --keys)",
                       undecodable);
    };
    bus_for(RepetitionChannel()).Subscribe<repetition_t>(RepetitionChannel(), [&](const repetition_t& m) {
      view.OnRepetition(m, now());
      dirty = true;
    });
    int subscribed_axes = 0;
    std::function<void()> subscribe_axes = [&] {
      // Outside LCM's dispatch (a timer): the axes the plant and the reports have named.
      for (; subscribed_axes < view.axes_seen(); ++subscribed_axes) {
        const int axis = subscribed_axes;
        const std::string channel = AxisReportChannel(axis);
        bus_for(channel).Subscribe<axis_report_t>(channel, [&, axis](const axis_report_t& m) {
          const std::optional<int> complete = view.OnReport(axis, m, now());
          dirty = true;
          if (complete && !terminal) {
            update_rejected();
            std::cout << view.RepetitionLine(*complete) << std::endl;
          }
        });
      }
    };
    bus_for(PlantStatusChannel()).Subscribe<plant_status_t>(PlantStatusChannel(), [&](const plant_status_t& m) {
      view.OnPlantStatus(m, now());
      dirty = true;
      if (view.axes_seen() > subscribed_axes) lcm.ScheduleAt(lcm.Now(), subscribe_axes);
    });
    std::function<void()> redraw = [&] {
      if (terminal && dirty) {
        update_rejected();
        std::string screen = "\x1b[H\x1b[J";
        for (const std::string& line : view.Screen()) screen += line + "\n";
        std::cout << screen << std::flush;
        dirty = false;
      }
      lcm.ScheduleAt(lcm.Now() + std::chrono::milliseconds(200), redraw);
    };
    redraw();
    if (!terminal) {
      std::cerr << "dlc watch: watching " << lcm.url() << " (one line per repetition; Ctrl-C ends)"
                << std::endl;
    }
    lcm.Run();  // until SIGINT or SIGTERM
    if (terminal) std::cout << std::endl;
    return kExitOk;
  });
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) { return dlc::Main(argc, argv); }
