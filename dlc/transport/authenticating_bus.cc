#include "dlc/transport/authenticating_bus.h"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <cstdlib>
#include <stdexcept>

namespace dlc {
namespace {

std::string Seconds(std::int64_t nanos) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(nanos) * 1e-9);
  return text;
}

}  // namespace

std::int64_t AuthenticatingBus::SystemWallClockNanos() {
  using namespace std::chrono;
  return duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count();
}

AuthenticatingBus::AuthenticatingBus(Bus& inner, AuthPolicy policy, WallClock clock)
    : WrappingBus(inner),
      policy_(std::move(policy)),
      clock_(std::move(clock)),
      instance_(NewInstanceId()) {
  if (policy_.key_set == 0) throw std::invalid_argument("an AuthPolicy needs a non-zero key set");
  rejections_.key_set = policy_.key_set;
  rejections_.window_ns = std::chrono::nanoseconds(kClockWindow).count();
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
  trailer.instance = instance_;
  // The clock, kept strictly increasing should it step back while we run.
  counter_ = std::max(clock_(), counter_ + 1);
  trailer.counter = counter_;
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
  std::vector<RawHandler>& handlers = handlers_[channel];  // std::map: stable
  handlers.push_back(std::move(handler));
  if (handlers.size() > 1) return;  // the inner subscription serves them all
  const ChannelAuthority* authority = &it->second;
  inner().SubscribeRaw(channel, [this, channel, authority, &handlers](const std::uint8_t* data,
                                                                      std::size_t size) {
    if (!Accept(channel, *authority, data, size)) return;
    for (std::size_t i = 0; i < handlers.size(); ++i) handlers[i](data, size);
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
  if (trailer.key_set != policy_.key_set) {
    rejections_.other_key_set = trailer.key_set;
    rejections_.other_key_set_channel = channel;
    return refuse(rejections_.foreign_key_set);
  }
  if (trailer.signer != authority.writer) return refuse(rejections_.wrong_writer);
  if (!HasValidTag(channel, authority.key, data, size)) return refuse(rejections_.bad_tag);
  // Only an authentic message is judged by its time, so the skew named is a real writer's.
  const std::int64_t now = clock_();
  const std::int64_t window = rejections_.window_ns;
  const std::int64_t skew = trailer.counter - now;  // no overflow: both are near the epoch's now
  if (trailer.counter < now - window || trailer.counter > now + window) {
    if (std::llabs(skew) > std::llabs(rejections_.worst_skew_ns)) {
      rejections_.worst_skew_ns = skew;
      rejections_.worst_skew_channel = channel;
    }
    return refuse(rejections_.outside_window);
  }
  // Only an authentic, fresh message moves its writer's window. A writer last heard before
  // the window began can only send fresher messages than that: forget it (bounded memory).
  std::map<std::int64_t, std::int64_t>& writers = last_accepted_[channel];
  for (auto it = writers.begin(); it != writers.end();) {
    it = it->second < now - window ? writers.erase(it) : std::next(it);
  }
  std::int64_t& last = writers[trailer.instance];
  if (trailer.counter <= last) return refuse(rejections_.replayed);
  last = trailer.counter;
  ++accepted_;
  return true;
}

std::string RejectionHint(const AuthRejections& r) {
  std::string hint;
  const auto add = [&hint](const std::string& part) {
    if (!hint.empty()) hint += "; ";
    hint += part;
  };
  if (r.outside_window > 0) {
    const std::int64_t skew = r.worst_skew_ns;
    add(std::to_string(r.outside_window) + " were signed outside ±" + Seconds(r.window_ns) +
        " of this host's clock, up to " + Seconds(std::llabs(skew)) +
        (skew < 0 ? " in the past" : " in the future") + " (on " + r.worst_skew_channel +
        "): a recording of an older run played back, or clocks set apart: its writer's clock "
        "is " + Seconds(std::llabs(skew)) + (skew < 0 ? " behind" : " ahead of") +
        " this host's (set the hosts' clocks to agree within " + Seconds(r.window_ns) +
        ", e.g. NTP)");
  }
  if (r.foreign_key_set > 0) {
    add(std::to_string(r.foreign_key_set) + " were signed in key set " +
        FormatKeySetId(r.other_key_set) + " (on " + r.other_key_set_channel +
        "), this process holds key set " + FormatKeySetId(r.key_set) +
        ": give every process its file of one dlc keys set (--keys)");
  }
  if (r.unsigned_messages > 0) {
    add(std::to_string(r.unsigned_messages) + " were unsigned: their writer runs without --keys");
  }
  if (r.malformed + r.wrong_writer + r.bad_tag + r.replayed > 0) {
    add("does its writer run with its key file of this key set (--keys)?");
  }
  return hint;
}

}  // namespace dlc
