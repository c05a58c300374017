#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fuzz/datagram_script.h"
#include "dlc/transport/bus.h"
#include "dlc/transport/in_memory_bus.h"

namespace dlc {
namespace fuzz {

/// A sender on the InMemoryNetwork of an endpoint under fuzzing that publishes a script's raw
/// datagrams (fuzz/datagram_script.h) on the endpoint's channels, so that every byte takes the
/// receive path of a real process: the endpoint's own bus, Bus::Subscribe<Msg>'s WireBounds
/// check, the generated decoder, the handler dlc/protocol/wiring.h binds, the endpoint.
///
/// Aborts (a fuzzer finding) when a datagram reaches no subscriber of its channel (the channel
/// list drifted from the wiring), or when the endpoint's bus counts a decode failure that its
/// WireBounds check did not refuse first: bytes the bounds accept must decode, or the bounds
/// no longer describe the message type.
class RogueSender {
 public:
  /// Precondition: `target` is attached to `network` and outlives this sender; `channels` is
  /// non-empty and at most 128 long.
  RogueSender(InMemoryNetwork& network, const Bus& target, std::vector<std::string> channels);

  /// Plays `data` as a script until it ends or `finished()` holds.
  void Play(const std::uint8_t* data, std::size_t size, const std::function<bool()>& finished);

  /// The number of channels a script's channel index counts (for DatagramScript).
  int num_channels() const { return static_cast<int>(channels_.size()); }

 private:
  InMemoryNetwork& network_;
  const Bus& target_;
  InMemoryBus bus_;
  std::vector<std::string> channels_;
};

}  // namespace fuzz
}  // namespace dlc
