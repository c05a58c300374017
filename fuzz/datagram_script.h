#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dlc {
namespace fuzz {

/// One datagram of a DatagramScript: the bytes to publish on channel `channel` (an index into
/// the endpoint's channel list, already reduced modulo its size), and whether the endpoint's
/// next timer should fire first (time passes: retransmissions, clocked steps, peer timeouts).
struct ScriptedDatagram {
  int channel = 0;
  bool timer_first = false;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// A fuzz input read as a configuration byte and then a script of datagrams for one endpoint,
/// so that the fuzzer can reach the states a sequence of messages leads to (a START, then the
/// inputs of step k, ...), not only what one message does to a fresh endpoint. Each record is
///
///   tag (1 byte: bits 0-6 the channel, modulo the number of channels; bit 7 timer first)
///   length (2 bytes, big-endian), then `length` bytes (fewer when the input ends first).
///
/// Every byte string is a valid script, so no mutation is wasted on a parse error.
class DatagramScript {
 public:
  /// Precondition: num_channels is 1..128; `data` outlives the script.
  DatagramScript(const std::uint8_t* data, std::size_t size, int num_channels);

  /// The first byte (0 for an empty input): what the harness makes of it is its own.
  std::uint8_t config() const { return config_; }
  /// The next datagram; false when the input is used up.
  bool Next(ScriptedDatagram* datagram);

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 1;
  int num_channels_;
  std::uint8_t config_;
};

/// Builds the bytes of a DatagramScript (the seed writer's side of the format above).
class DatagramScriptWriter {
 public:
  explicit DatagramScriptWriter(std::uint8_t config) : bytes_(1, static_cast<char>(config)) {}
  /// Appends one record. Precondition: channel 0..127, size <= 65535.
  void Add(int channel, const std::vector<std::uint8_t>& datagram, bool timer_first = false);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

}  // namespace fuzz
}  // namespace dlc
