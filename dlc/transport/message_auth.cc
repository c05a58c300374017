#include "dlc/transport/message_auth.h"

#include <sodium.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "dlc/transport/wire_bounds.h"

namespace dlc {
namespace {

void InitSodium() {
  static const bool ready = sodium_init() >= 0;
  if (!ready) throw std::runtime_error("libsodium cannot start (sodium_init failed)");
}

void PutBigEndian(std::uint8_t* out, std::uint64_t value, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) {
    out[i] = static_cast<std::uint8_t>(value & 0xff);
    value >>= 8;
  }
}

// HMAC-SHA256 over the channel's name, a 0 byte (names have none), then the signed bytes.
void LinkTag(const std::string& channel, const LinkKey& key, const std::uint8_t* data,
             std::size_t signed_size, std::uint8_t out[crypto_auth_hmacsha256_BYTES]) {
  crypto_auth_hmacsha256_state state;
  crypto_auth_hmacsha256_init(&state, key.data(), key.size());
  crypto_auth_hmacsha256_update(&state, reinterpret_cast<const unsigned char*>(channel.data()),
                                channel.size() + 1);  // with the terminating 0
  crypto_auth_hmacsha256_update(&state, data, signed_size);
  crypto_auth_hmacsha256_final(&state, out);
}

// Ed25519 signs one contiguous message: the channel's name, a 0 byte, the signed bytes.
std::vector<std::uint8_t> SignedText(const std::string& channel, const std::uint8_t* data,
                                     std::size_t signed_size) {
  std::vector<std::uint8_t> text(channel.begin(), channel.end());
  text.push_back(0);
  text.insert(text.end(), data, data + signed_size);
  return text;
}

}  // namespace

static_assert(crypto_sign_BYTES == AuthTrailer::kTagSize, "an Ed25519 signature fills the tag");
static_assert(crypto_auth_hmacsha256_BYTES <= AuthTrailer::kTagSize, "an HMAC fits the tag");
static_assert(crypto_sign_SECRETKEYBYTES == sizeof(SigningSecret), "Ed25519 secret size");
static_assert(crypto_sign_PUBLICKEYBYTES == sizeof(SigningPublic), "Ed25519 public size");

AuthTrailer AuthTrailer::Read(const std::uint8_t* data, std::size_t size) {
  // LCM's big-endian fields, read as the wire bounds read them.
  const std::size_t at = size - kSize;
  AuthTrailer trailer;
  trailer.key_set = wire::ReadInt64(data, at);
  trailer.signer = wire::ReadInt32(data, at + 8);
  trailer.instance = wire::ReadInt64(data, at + 12);
  trailer.counter = wire::ReadInt64(data, at + 20);
  return trailer;
}

void AuthTrailer::WriteFields(std::uint8_t* data, std::size_t size) const {
  std::uint8_t* t = data + size - kSize;
  PutBigEndian(t, static_cast<std::uint64_t>(key_set), 8);
  PutBigEndian(t + 8, static_cast<std::uint32_t>(signer), 4);
  PutBigEndian(t + 12, static_cast<std::uint64_t>(instance), 8);
  PutBigEndian(t + 20, static_cast<std::uint64_t>(counter), 8);
}

void WriteTag(const std::string& channel, const ChannelKey& key, std::uint8_t* data,
              std::size_t size) {
  InitSodium();
  const std::size_t signed_size = size - AuthTrailer::kTagSize;
  std::uint8_t* tag = data + signed_size;
  std::fill(tag, tag + AuthTrailer::kTagSize, 0);
  if (key.kind == ChannelKey::Kind::kLink) {
    LinkTag(channel, key.link, data, signed_size, tag);
    return;
  }
  if (!key.has_secret) throw std::logic_error("cannot sign " + channel + ": no signing secret");
  const std::vector<std::uint8_t> text = SignedText(channel, data, signed_size);
  crypto_sign_detached(tag, nullptr, text.data(), text.size(), key.secret.data());
}

bool HasValidTag(const std::string& channel, const ChannelKey& key, const std::uint8_t* data,
                 std::size_t size) {
  InitSodium();
  const std::size_t signed_size = size - AuthTrailer::kTagSize;
  const std::uint8_t* tag = data + signed_size;
  if (key.kind == ChannelKey::Kind::kLink) {
    std::uint8_t expected[AuthTrailer::kTagSize] = {};
    LinkTag(channel, key.link, data, signed_size, expected);
    // The whole 64 bytes, padding included, so that no bit of a message is unchecked.
    return sodium_memcmp(expected, tag, AuthTrailer::kTagSize) == 0;
  }
  const std::vector<std::uint8_t> text = SignedText(channel, data, signed_size);
  return crypto_sign_verify_detached(tag, text.data(), text.size(), key.public_key.data()) == 0;
}

LinkKey NewLinkKey() {
  InitSodium();
  LinkKey key;
  crypto_auth_hmacsha256_keygen(key.data());
  return key;
}

void NewSigningPair(SigningSecret& secret, SigningPublic& public_key) {
  InitSodium();
  crypto_sign_keypair(public_key.data(), secret.data());
}

namespace {

std::int64_t NonZeroRandomId() {
  InitSodium();
  std::int64_t id = 0;
  while (id == 0) randombytes_buf(&id, sizeof id);
  return id;
}

}  // namespace

std::string FormatKeySetId(std::int64_t id) {
  static const char digits[] = "0123456789abcdef";
  std::string text(16, '0');
  auto bits = static_cast<std::uint64_t>(id);
  for (int i = 15; i >= 0; --i, bits >>= 4) text[static_cast<std::size_t>(i)] = digits[bits & 15];
  return text;
}

std::int64_t NewKeySetId() { return NonZeroRandomId(); }

std::int64_t NewInstanceId() { return NonZeroRandomId(); }

}  // namespace dlc
