#include "fuzz/rogue_sender.h"

#include <cstdio>
#include <cstdlib>
#include <utility>

namespace dlc {
namespace fuzz {

namespace {

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "rogue_sender: %s\n", what.c_str());
  std::abort();
}

}  // namespace

RogueSender::RogueSender(InMemoryNetwork& network, const Bus& target,
                         std::vector<std::string> channels)
    : network_(network), target_(target), bus_(network, "rogue"), channels_(std::move(channels)) {}

void RogueSender::Play(const std::uint8_t* data, std::size_t size,
                       const std::function<bool()>& finished) {
  DatagramScript script(data, size, num_channels());
  ScriptedDatagram datagram;
  while (!finished() && script.Next(&datagram)) {
    // The endpoint always has a timer armed (until it finishes), so one event is its timer.
    if (datagram.timer_first) network_.RunUntil([] { return false; }, 1);
    if (finished()) return;
    const std::string& channel = channels_[static_cast<std::size_t>(datagram.channel)];
    const long delivered = network_.delivered();
    bus_.PublishRaw(channel, datagram.data, datagram.size);
    // Delivered 10 us later (after any timer of the endpoint's that is due by then).
    network_.RunUntil([&] { return network_.delivered() > delivered; }, 16);
    if (network_.delivered() == delivered) {
      Finding("nobody on the endpoint's bus hears " + channel + ": fix fuzz/fuzz_run.cc's lists");
    }
    if (target_.decode_failures() != target_.out_of_bounds()) {
      Finding(std::to_string(datagram.size) + " bytes on " + channel +
              " passed WireBounds but did not decode: dlc/transport/lcm_wire_bounds.h no longer "
              "describes the message type");
    }
  }
}

}  // namespace fuzz
}  // namespace dlc
