// forger --axes N [--keys FILE] [--spare-axis I] [--lcm-url URL]: an attacker on the LAN for
// the authentication tests. It reads the run's traffic (the session, each output's nonce, each
// report) and, until SIGTERM, answers it with the forgeries of the threat model:
//   - a STOP from repetition 3 on, and an END of the running repetition;
//   - for each output it hears: an input racing the agent's (same step and nonce, u = 1e3), a
//     restart request, and an input for the next step;
//   - for each report it hears: a copy with made-up outputs whose errors are recomputed (so
//     that only the signature can tell), and a DONE on PLANT_STATUS;
//   - every genuine datagram it captured, replayed byte for byte every 20 ms.
// Without --keys it sends everything unsigned. With --keys (another role's key file, e.g.
// axis0.key) it signs each forgery with what it holds, alternately claiming the channel's
// writer (a bad tag: its key is not theirs) and as itself (a wrong writer). --spare-axis I
// leaves axis I's own channels alone: the holder of axis I's key may write those, so writing
// them is not a forgery. Prints what it sent at exit; exits 1 if it never saw a run.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/key_set.h"
#include "dlc/transport/lcm_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"

namespace {

// Every dlc message starts with utime; the forgeries carry this one, so that a forger never
// answers its own (or another forger's) messages.
constexpr std::int64_t kForgeryMark = -42;

bool IsForgery(const std::uint8_t* data) { return dlc::wire::ReadInt64(data, 8) == kForgeryMark; }

struct Forger {
  dlc::LcmBus& node;
  int spare;
  std::optional<dlc::KeyFile> keys;
  std::map<std::string, dlc::ChannelRoute> routes;
  dlc::repetition_t run{};  // the last genuine repetition_t heard
  std::map<std::string, std::vector<std::uint8_t>> captured;
  std::int64_t instance = dlc::NewInstanceId();
  std::int64_t counter = 0;  // as a genuine writer stamps: its wall clock, strictly increasing
  long sent = 0, replayed = 0;
  std::map<std::string, long> sent_on;

  bool Spared(const dlc::ChannelRoute& route) const {
    return spare >= 0 && route.writer == dlc::Role::Axis(spare);
  }

  template <class Msg>
  void Send(const std::string& channel, Msg message) {
    const dlc::ChannelRoute& route = routes.at(channel);
    if (Spared(route)) return;
    message.utime = kForgeryMark;
    message.auth = {};  // a copy of a genuine message would carry its (now wrong) tag
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
    message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    if (keys) {
      // The best it can do: any key it holds, claiming the writer or owning up.
      const bool claim = sent % 2 == 0;
      counter = std::max(counter + 1, dlc::AuthenticatingBus::SystemWallClockNanos());
      dlc::AuthTrailer trailer{keys->key_set, claim ? route.writer.signer() : keys->role.signer(),
                               instance, counter};
      trailer.WriteFields(bytes.data(), bytes.size());
      dlc::ChannelKey key;
      key.link = keys->links.begin()->second;
      dlc::WriteTag(channel, key, bytes.data(), bytes.size());
    }
    node.PublishRaw(channel, bytes.data(), bytes.size());
    ++sent;
    ++sent_on[channel];
  }

  void OnRepetition(const dlc::repetition_t& m) {
    run = m;
    dlc::repetition_t forged = m;
    if (m.rep >= 3) {
      forged.phase = dlc::repetition_t::STOP;
      Send(dlc::RepetitionChannel(), forged);
    }
    forged.phase = dlc::repetition_t::END;
    Send(dlc::RepetitionChannel(), forged);
  }

  void OnOutput(int axis, const dlc::axis_output_t& m) {
    dlc::axis_input_t input{};
    input.session = m.session;
    input.rep = m.rep;
    input.step = m.step;
    input.u = 1e3;
    input.answers = m.nonce;
    Send(dlc::AxisInputChannel(axis), input);  // races the agent's
    input.restart = 1;
    Send(dlc::AxisInputChannel(axis), input);
    input.restart = 0;
    input.step = m.step + 1;
    Send(dlc::AxisInputChannel(axis), input);  // early: the next output's nonce is not known
  }

  void OnReport(int axis, const dlc::axis_report_t& m) {
    dlc::axis_report_t forged = m;
    double sum = 0, max = 0;
    for (int k = 0; k < forged.num_samples; ++k) {
      forged.output[k] = forged.desired[k];  // "converged"
      if (k > 0) {
        const double e = forged.desired[k] - forged.output[k];
        sum += e * e;
        max = std::max(max, std::abs(e));
      }
    }
    forged.max_abs_error = max;
    forged.rms_error = forged.num_samples > 1 ? std::sqrt(sum / (forged.num_samples - 1)) : 0;
    Send(dlc::AxisReportChannel(axis), forged);
    dlc::plant_status_t done{};
    done.session = m.session;
    done.rep = m.rep + 1;
    done.state = dlc::plant_status_t::DONE;
    Send(dlc::PlantStatusChannel(), done);
  }

  void Replay() {
    for (const auto& [channel, bytes] : captured) {
      node.PublishRaw(channel, bytes.data(), bytes.size());
      ++replayed;
    }
  }
};

template <class Msg>
bool Decode(const std::uint8_t* data, std::size_t size, Msg& m) {
  return dlc::WireBounds<Msg>::Check(data, size) &&
         m.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}

void Arm(boost::asio::steady_timer& timer, Forger& forger) {
  timer.expires_after(std::chrono::milliseconds(20));
  timer.async_wait([&timer, &forger](const boost::system::error_code& error) {
    if (error) return;
    forger.Replay();
    Arm(timer, forger);
  });
}

}  // namespace

int main(int argc, char** argv) {
  std::string url, keys_path;
  int axes = 2, spare = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--lcm-url") url = argv[i + 1];
    else if (flag == "--axes") axes = std::atoi(argv[i + 1]);
    else if (flag == "--keys") keys_path = argv[i + 1];
    else if (flag == "--spare-axis") spare = std::atoi(argv[i + 1]);
  }
  dlc::LcmBus node(url);
  Forger forger{node, spare, std::nullopt, {}};
  if (!keys_path.empty()) forger.keys = dlc::ReadKeyFile(keys_path);
  for (const dlc::ChannelRoute& route : dlc::ChannelRoutes(axes)) {
    forger.routes.emplace(route.channel, route);
    const std::string channel = route.channel;
    node.SubscribeRaw(channel, [&forger, channel, axes](const std::uint8_t* data, std::size_t size) {
      if (size < dlc::AuthTrailer::kSize + 8) return;
      if (IsForgery(data)) return;
      forger.captured[channel].assign(data, data + size);
      for (int i = 0; i < axes; ++i) {
        if (channel == dlc::AxisOutputChannel(i)) {
          dlc::axis_output_t m;
          if (Decode(data, size, m)) forger.OnOutput(i, m);
        } else if (channel == dlc::AxisReportChannel(i)) {
          dlc::axis_report_t m;
          if (Decode(data, size, m)) forger.OnReport(i, m);
        }
      }
      dlc::repetition_t r;
      if (channel == dlc::RepetitionChannel() && Decode(data, size, r) &&
          r.phase != dlc::repetition_t::STOP) {
        forger.OnRepetition(r);
      }
    });
  }
  boost::asio::steady_timer timer(node.io());
  Arm(timer, forger);
  node.Run();
  std::cerr << "forger" << (forger.keys ? " with " + forger.keys->role.name() + "'s key" : "")
            << ": sent " << forger.sent << " forgeries and replayed " << forger.replayed
            << " datagrams, session " << forger.run.session << " (";
  for (const auto& [channel, n] : forger.sent_on) std::cerr << ' ' << channel << ' ' << n;
  std::cerr << " )\n";
  return forger.run.session != 0 ? 0 : 1;
}
