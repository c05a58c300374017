#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace dlc {

// What authenticates one message on the wire (libsodium): the trailer every dlc message ends
// with (lcmtypes/auth_t.lcm) and the keys that make and check its tag. Knows no LCM type: it
// works on a message's encoded bytes, which is what the tag covers.

/// A secret shared by exactly two roles: HMAC-SHA256 tags on the channels between them.
using LinkKey = std::array<std::uint8_t, 32>;
/// @{
/// Ed25519: the secret signs, the public key checks; for a channel with many readers.
using SigningSecret = std::array<std::uint8_t, 64>;
using SigningPublic = std::array<std::uint8_t, 32>;
/// @}

/// The fields of auth_t as they sit in the last kSize bytes of an encoded message.
struct AuthTrailer {
  static constexpr std::size_t kSize = 8 + 4 + 8 + 8 + 64;  ///< key_set, signer, instance, counter, tag
  static constexpr std::size_t kTagSize = 64;  ///< the tag: the trailer's last 64 bytes

  std::int64_t key_set = 0;  ///< 0: not signed
  std::int32_t signer = 0;  ///< the writer's role (auth_t: COORDINATOR, PLANT, AXIS0 + i)
  std::int64_t instance = 0;  ///< the writer process's random id
  std::int64_t counter = 0;   ///< the writer's wall clock at sending [ns since the epoch]

  /// Reads the trailer of a message of `size` bytes. Precondition: size >= kSize.
  static AuthTrailer Read(const std::uint8_t* data, std::size_t size);
  /// Writes key_set, signer, instance and counter into the trailer; the tag bytes are left alone.
  /// Precondition: size >= kSize.
  void WriteFields(std::uint8_t* data, std::size_t size) const;
};

/// How the messages of one channel are tagged and checked.
struct ChannelKey {
  /// Which of the two tags the channel carries.
  enum class Kind {
    kLink,       ///< HMAC-SHA256 with `link` (first 32 tag bytes; the other 32 are 0)
    kSignature,  ///< Ed25519: signed with `secret` (the writer only), checked with `public_key`
  };
  Kind kind = Kind::kLink;  ///< which tag, and so which of the keys below is used
  LinkKey link{};  ///< kLink: the two roles' shared key
  bool has_secret = false;  ///< kSignature: whether this process holds `secret`
  SigningSecret secret{};  ///< kSignature, when has_secret: the writer's signing key
  SigningPublic public_key{};  ///< kSignature: the writer's public key, which checks
};

/// Tags bytes [0, size − 64) of a message together with `channel` and writes the tag into its
/// last 64 bytes. Preconditions: size >= AuthTrailer::kSize; for kSignature, key.has_secret.
void WriteTag(const std::string& channel, const ChannelKey& key, std::uint8_t* data,
              std::size_t size);
/// True when the last 64 bytes are the tag of the rest and `channel` under `key` (constant time
/// for HMAC). Precondition: size >= AuthTrailer::kSize.
bool HasValidTag(const std::string& channel, const ChannelKey& key, const std::uint8_t* data,
                 std::size_t size);

/// Fresh random keys from the system's generator.
LinkKey NewLinkKey();
/// Writes a new Ed25519 pair.
void NewSigningPair(SigningSecret& secret, SigningPublic& public_key);
/// A random non-zero 64-bit id (key sets).
std::int64_t NewKeySetId();
/// A key set's id as its files and messages name it: 16 hex digits.
std::string FormatKeySetId(std::int64_t id);
/// A random non-zero 64-bit id of one writer process (AuthTrailer::instance).
std::int64_t NewInstanceId();

}  // namespace dlc
