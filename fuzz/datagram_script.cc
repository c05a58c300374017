#include "fuzz/datagram_script.h"

#include <algorithm>
#include <stdexcept>

namespace dlc {
namespace fuzz {

DatagramScript::DatagramScript(const std::uint8_t* data, std::size_t size, int num_channels)
    : data_(data), size_(size), num_channels_(num_channels), config_(size > 0 ? data[0] : 0) {}

bool DatagramScript::Next(ScriptedDatagram* datagram) {
  if (at_ >= size_) return false;
  const std::uint8_t tag = data_[at_++];
  std::size_t length = 0;
  for (int i = 0; i < 2 && at_ < size_; ++i) length = (length << 8) | data_[at_++];
  datagram->channel = (tag & 0x7f) % num_channels_;
  datagram->timer_first = (tag & 0x80) != 0;
  datagram->data = data_ + at_;
  datagram->size = std::min(length, size_ - at_);
  at_ += datagram->size;
  return true;
}

void DatagramScriptWriter::Add(int channel, const std::vector<std::uint8_t>& datagram,
                               bool timer_first) {
  if (channel < 0 || channel > 0x7f || datagram.size() > 0xffff) {
    throw std::invalid_argument("DatagramScriptWriter: channel 0..127 and at most 65535 bytes");
  }
  bytes_.push_back(static_cast<char>(channel | (timer_first ? 0x80 : 0)));
  bytes_.push_back(static_cast<char>(datagram.size() >> 8));
  bytes_.push_back(static_cast<char>(datagram.size() & 0xff));
  bytes_.append(datagram.begin(), datagram.end());
}

}  // namespace fuzz
}  // namespace dlc
