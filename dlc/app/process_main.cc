#include "dlc/app/process_main.h"

#include <malloc.h>

#include <chrono>
#include <iostream>
#include <memory>

#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/coordinator_census.h"
#include "dlc/protocol/key_set.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace dlc {

void KeepFreedMemory() {
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 64 << 20);
}

void ProcessOptions::AddTo(CLI::App& app) {
  CLI::Option* scenario =
      app.add_option("--scenario", scenario_path, "scenario YAML file (the whole study)");
  CLI::Option* config = app.add_option(
      "--config", config_path, "this process's file of a dlc split (instead of --scenario)");
  scenario->excludes(config);
  app.add_option("--set", overrides, "override a scenario key: key=value (repeatable)")
      ->default_str("")  // none: not "[]"
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->excludes(config);
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: LCM's, or $LCM_DEFAULT_URL)");
  app.add_option("--peer-timeout", peer_timeout_seconds, "seconds to wait for a silent peer")
      ->check(PositiveNumber());
  app.add_option("--session", session,
                 "the run's session id, the same for every process (dlc launch draws one); "
                 "0: the coordinator draws one, the others adopt the first they hear")
      ->check(NonNegativeNumber());
  app.add_option("--keys", keys_path,
                 "this process's key file of a `dlc keys` set (mode 0600): sign what it sends, "
                 "accept only what its writer signed; without it nothing is authenticated");
}

std::optional<AuthPolicy> ProcessOptions::KeysFor(const Role& role, int num_axes) const {
  if (keys_path.empty()) return std::nullopt;
  return LoadAuthPolicy(keys_path, role, num_axes);
}

std::string ProcessOptions::MissingInput(const std::string& program) const {
  if (scenario_path.empty() && config_path.empty()) {
    return "--scenario or --config is required: the whole study, or this process's file of a "
           "dlc split (see " + program + " --help)";
  }
  return "";
}

BusClock::duration ProcessOptions::peer_timeout() const {
  return std::chrono::duration_cast<BusClock::duration>(
      std::chrono::duration<double>(peer_timeout_seconds));
}

void NameSecondCoordinator(Bus& bus, const std::string& who) {
  auto census = std::make_shared<CoordinatorCensus>(RepetitionChannel());
  // Raw: the endpoint's own subscription counts (and decodes) what arrives; this one only
  // looks, so that no count doubles.
  bus.SubscribeRaw(RepetitionChannel(), [census, who](const std::uint8_t* data, std::size_t size) {
    repetition_t message{};
    if (!WireBounds<repetition_t>::Check(data, size) ||
        message.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) {
      return;
    }
    const std::string notice = census->Hear(message.session, message.auth.instance);
    if (!notice.empty()) std::cerr << who << ": " << notice << '\n';
  });
}

std::string ErrorLine(const std::string& who, const std::string& failure) {
  const std::string prefix = who + ": ";
  const bool named = failure.compare(0, prefix.size(), prefix) == 0;
  return prefix + "error: " + (named ? failure.substr(prefix.size()) : failure);
}

int ReportEndOfRun(const std::string& who, const Bus& bus, const std::string& summary,
                   bool interrupted, const std::string& failure) {
  std::cerr << summary << ", undecodable " << bus.decode_failures();
  if (const AuthRejections* rejected = bus.auth_rejections()) {
    std::cerr << ", unauthenticated " << rejected->total() << " (" << rejected->ToString() << ")";
  }
  const InjectedFaults faults = bus.injected_faults();
  if (faults.total() > 0) {  // $DLC_LCM_FAULTS of a test
    std::cerr << ", injected receive faults: delayed " << faults.delayed << ", dropped "
              << faults.dropped << ", duplicated " << faults.duplicated;
  }
  std::cerr << '\n';
  if (interrupted) {
    std::cerr << who << ": interrupted\n";
    return kExitInterrupted;
  }
  if (!failure.empty()) {
    std::cerr << ErrorLine(who, failure) << '\n';
    // A peer given another key set (or none) looks dead from here: say what was refused.
    const AuthRejections* rejected = bus.auth_rejections();
    if (rejected != nullptr && rejected->total() > 0) {
      std::cerr << who << ": " << rejected->total()
                << " messages were refused for their authentication, most on "
                << rejected->WorstChannel() << " (" << rejected->ToString()
                << "): " << RejectionHint(*rejected) << '\n';
    }
    return kExitFailed;
  }
  return 0;
}

}  // namespace dlc
