#include "dlc/transport/bus.h"

#include <stdexcept>

namespace dlc {

std::string AuthRejections::ToString() const {
  std::string text;
  const auto add = [&text](long count, const char* reason) {
    if (count == 0) return;
    if (!text.empty()) text += ", ";
    text += std::to_string(count) + " " + reason;
  };
  add(malformed, "malformed");
  add(unsigned_messages, "unsigned");
  add(foreign_key_set, "foreign key set");
  add(wrong_writer, "wrong writer");
  add(bad_tag, "bad tag");
  add(replayed, "replayed");
  add(outside_window, "outside the clock window");
  return text.empty() ? "none" : text;
}

std::string AuthRejections::WorstChannel() const {
  std::string worst;
  long most = 0;
  for (const auto& [channel, count] : by_channel) {
    if (count > most) {
      most = count;
      worst = channel;
    }
  }
  return worst;
}

void Bus::CheckChannelName(const std::string& channel) {
  bool ok = !channel.empty();
  for (char c : channel) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '_';
    ok = ok && plain;
  }
  if (!ok) {
    throw std::invalid_argument("channel '" + channel +
                                "' is not a plain name: use only letters, digits and '_' "
                                "(subscriptions are exact, never patterns)");
  }
}

bool Bus::PublishRaw(const std::string& channel, const void* data, std::size_t size) {
  CheckChannelName(channel);
  if (!DoPublish(channel, data, size)) {
    ++publish_failures_;
    return false;
  }
  return true;
}

void Bus::SubscribeRaw(const std::string& channel, RawHandler handler) {
  CheckChannelName(channel);
  DoSubscribe(channel, std::move(handler));
}

long Bus::decode_failures(const std::string& channel) const {
  const auto it = decode_failures_by_channel_.find(channel);
  return it == decode_failures_by_channel_.end() ? 0 : it->second;
}

void Bus::CountDecodeFailure(const std::string& channel) {
  ++decode_failures_;
  ++decode_failures_by_channel_[channel];
}

void Bus::CountOutOfBounds(const std::string& channel) {
  ++out_of_bounds_;
  CountDecodeFailure(channel);
}

}  // namespace dlc
