#include "transport/authenticating_bus.h"

#include <chrono>
#include <stdexcept>

namespace dlc {
namespace {

std::int64_t WallClockNanos() {
  using namespace std::chrono;
  return duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count();
}

}  // namespace

AuthenticatingBus::AuthenticatingBus(Bus& inner, AuthPolicy policy)
    : WrappingBus(inner), policy_(std::move(policy)), counter_(WallClockNanos()) {
  if (policy_.key_set == 0) throw std::invalid_argument("an AuthPolicy needs a non-zero key set");
}

bool AuthenticatingBus::DoPublish(const std::string& channel, const void* data,
                                  std::size_t size) {
  const auto it = policy_.channels.find(channel);
  if (it == policy_.channels.end() || it->second.writer != policy_.self) {
    throw std::logic_error("this process (signer " + std::to_string(policy_.self) +
                           ") may not write " + channel + " in its key set");
  }
  if (size < 8 + AuthTrailer::kSize) {
    throw std::logic_error("a message on " + channel + " is too short for its auth_t trailer");
  }
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  scratch_.assign(bytes, bytes + size);
  AuthTrailer trailer;
  trailer.key_set = policy_.key_set;
  trailer.signer = policy_.self;
  trailer.counter = ++counter_;
  trailer.WriteFields(scratch_.data(), size);
  WriteTag(channel, it->second.key, scratch_.data(), size);
  ++signed_;
  return inner().PublishRaw(channel, scratch_.data(), size);
}

void AuthenticatingBus::DoSubscribe(const std::string& channel, RawHandler handler) {
  const auto it = policy_.channels.find(channel);
  if (it == policy_.channels.end()) {
    throw std::invalid_argument("no key in this process's key set checks " + channel);
  }
  const ChannelAuthority* authority = &it->second;  // std::map: stable
  inner().SubscribeRaw(channel, [this, channel, authority, handler = std::move(handler)](
                                   const std::uint8_t* data, std::size_t size) {
    if (Accept(channel, *authority, data, size)) handler(data, size);
  });
}

bool AuthenticatingBus::Accept(const std::string& channel, const ChannelAuthority& authority,
                               const std::uint8_t* data, std::size_t size) {
  const auto refuse = [&](long& reason) {
    ++reason;
    ++rejections_.by_channel[channel];
    return false;
  };
  if (size < 8 + AuthTrailer::kSize) return refuse(rejections_.malformed);
  const AuthTrailer trailer = AuthTrailer::Read(data, size);
  if (trailer.key_set == 0) return refuse(rejections_.unsigned_messages);
  if (trailer.key_set != policy_.key_set) return refuse(rejections_.foreign_key_set);
  if (trailer.signer != authority.writer) return refuse(rejections_.wrong_writer);
  if (!HasValidTag(channel, authority.key, data, size)) return refuse(rejections_.bad_tag);
  // Only an authentic message moves the window: a forged huge counter cannot block the channel.
  std::int64_t& last = last_accepted_[channel];
  if (trailer.counter <= last) return refuse(rejections_.replayed);
  last = trailer.counter;
  ++accepted_;
  return true;
}

}  // namespace dlc
