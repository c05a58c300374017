// The test vectors of docs/protocol.md ("Test vectors"): one signed message of each type, made
// here by the project's own LCM encoder and signer (dlc/transport/message_auth.h) from fixed
// fields and keys. The test fails when a block of the document differs from what the code
// makes, so that neither can drift, and checks every block of the document on its own as an
// outsider would use it: its bytes decode as its type to exactly their length, its tag is the
// one its key gives over the bytes it says it covers, and a flipped bit fails the tag.
// DLC_PRINT_VECTORS=1 prints the blocks (to paste into the document when the code changes on
// purpose).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dlc/axis_history_t.hpp"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/axis_table_t.hpp"
#include "dlc/plant_status_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/transport/message_auth.h"

namespace dlc {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::string Hex(const std::uint8_t* data, std::size_t size) {
  static const char digits[] = "0123456789abcdef";
  std::string text;
  for (std::size_t i = 0; i < size; ++i) {
    text += digits[data[i] >> 4];
    text += digits[data[i] & 15];
  }
  return text;
}

Bytes FromHex(const std::string& text) {
  Bytes bytes;
  for (std::size_t i = 0; i + 1 < text.size(); i += 2) {
    bytes.push_back(static_cast<std::uint8_t>(std::stoi(text.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

// Fixed keys: the link keys are bytes 0x20.., 0x40.., 0x60..; the coordinator's Ed25519 pair
// is libsodium's crypto_sign_seed_keypair of the seed 00 01 .. 1f (secret = seed || public).
template <std::size_t N>
std::array<std::uint8_t, N> Counting(std::uint8_t first) {
  std::array<std::uint8_t, N> bytes{};
  for (std::size_t i = 0; i < N; ++i) bytes[i] = static_cast<std::uint8_t>(first + i);
  return bytes;
}
constexpr char kEd25519Secret[] =
    "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f"
    "03a107bff3ce10be1d70dd18e74bc09967e4d6309ba50d5f1ddc8664125531b8";

ChannelKey Link(std::uint8_t first) {
  ChannelKey key;
  key.kind = ChannelKey::Kind::kLink;
  key.link = Counting<32>(first);
  return key;
}

ChannelKey CoordinatorSignature() {
  ChannelKey key;
  key.kind = ChannelKey::Kind::kSignature;
  key.has_secret = true;
  const Bytes secret = FromHex(kEd25519Secret);
  std::copy(secret.begin(), secret.end(), key.secret.begin());
  std::copy(secret.begin() + 32, secret.end(), key.public_key.begin());
  return key;
}

std::string KeyLine(const ChannelKey& key) {
  if (key.kind == ChannelKey::Kind::kLink) {
    return "key hmac-sha256 " + Hex(key.link.data(), key.link.size());
  }
  return "key ed25519-secret " + Hex(key.secret.data(), key.secret.size()) +
         "\nkey ed25519-public " + Hex(key.public_key.data(), key.public_key.size());
}

// The one auth_t every vector carries but for its signer: key set 0x0123456789abcdef, instance
// 0x1122334455667788, counter 1766300000000000001 ns (2025-12-21 06:53:20 UTC, plus 1 ns).
constexpr std::int64_t kKeySet = 0x0123456789abcdefLL;
constexpr std::int64_t kInstance = 0x1122334455667788LL;
constexpr std::int64_t kCounter = 1766300000000000001LL;
constexpr std::int64_t kSession = 4242;
constexpr std::int64_t kUtime = 1766300000000000LL;

template <typename Message>
void Stamp(Message& message, std::int32_t signer) {
  message.auth.key_set = kKeySet;
  message.auth.signer = signer;
  message.auth.instance = kInstance;
  message.auth.counter = kCounter;
}

std::string Real(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string Reals(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? "," : "") + Real(values[i]);
  return text + "]";
}

template <typename Int>
std::string Ints(const std::vector<Int>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i ? "," : "") + std::to_string(static_cast<long long>(values[i]));
  }
  return text + "]";
}

// One vector: the message's type, channel, key and fields (as text), its bytes signed.
struct Vector {
  std::string type;
  std::string channel;
  ChannelKey key;
  std::string fields;
  Bytes bytes;
};

template <typename Message>
Vector Make(const std::string& type, const std::string& channel, const ChannelKey& key,
            Message message, std::int32_t signer, const std::string& fields) {
  Stamp(message, signer);
  Vector v{type, channel, key, fields, Bytes(static_cast<std::size_t>(message.getEncodedSize()))};
  message.encode(v.bytes.data(), 0, static_cast<int>(v.bytes.size()));
  WriteTag(channel, key, v.bytes.data(), v.bytes.size());
  return v;
}

std::vector<Vector> Vectors() {
  std::vector<Vector> vectors;
  {
    repetition_t m{};
    m.utime = kUtime;
    m.session = kSession;
    m.rep = 1;
    m.steps = 2;
    m.sample_time = 0.5;
    m.mode = repetition_t::LOCKSTEP;
    m.phase = repetition_t::START;
    vectors.push_back(Make("repetition_t", "DLC_REPETITION", CoordinatorSignature(), m, 0,
                           "utime=" + std::to_string(kUtime) + " session=4242 rep=1 steps=2 "
                           "sample_time=0.5 mode=0 phase=1"));
  }
  {
    axis_output_t m{};
    m.utime = kUtime;
    m.session = kSession;
    m.rep = 1;
    m.step = 0;
    m.position = 0.25;
    m.velocity = -1.5;
    m.nonce = 0x0102030405060708LL;
    vectors.push_back(Make("axis_output_t", "AXIS0_OUTPUT", Link(0x20), m, 1,
                           "utime=" + std::to_string(kUtime) + " session=4242 rep=1 step=0 "
                           "position=0.25 velocity=-1.5 nonce=72623859790382856"));
  }
  {
    axis_input_t m{};
    m.utime = kUtime;
    m.session = kSession;
    m.rep = 1;
    m.step = 0;
    m.u = 0.125;
    m.restart = 0;
    m.answers = 0x0102030405060708LL;
    vectors.push_back(Make("axis_input_t", "AXIS0_INPUT", Link(0x20), m, 2,
                           "utime=" + std::to_string(kUtime) + " session=4242 rep=1 step=0 "
                           "u=0.125 restart=0 answers=72623859790382856"));
  }
  {
    axis_table_t m{};
    m.utime = kUtime;
    m.session = kSession;
    m.rep = 1;
    m.num_inputs = 2;
    m.input = {0.125, -0.0625};
    vectors.push_back(Make("axis_table_t", "AXIS0_TABLE", Link(0x20), m, 2,
                           "utime=" + std::to_string(kUtime) + " session=4242 rep=1 "
                           "num_inputs=2 input=" + Reals(m.input)));
  }
  {
    axis_history_t m{};
    m.utime = kUtime;
    m.session = kSession;
    m.rep = 1;
    m.num_samples = 3;
    m.position = {0.0, 0.25, 0.5};
    m.velocity = {0.0, 0.5, 1.0};
    m.num_inputs = 2;
    m.input = {0.125, 0.125};
    m.held = {0, 1};
    m.nonce = 0x1020304050607080LL;
    vectors.push_back(Make("axis_history_t", "AXIS0_HISTORY", Link(0x20), m, 1,
                           "utime=" + std::to_string(kUtime) + " session=4242 rep=1 "
                           "num_samples=3 position=" + Reals(m.position) + " velocity=" +
                           Reals(m.velocity) + " num_inputs=2 input=" + Reals(m.input) +
                           " held=" + Ints(m.held) + " nonce=1161981756646125696"));
  }
  {
    axis_report_t m{};
    m.utime = kUtime;
    m.session = kSession;
    m.rep = 1;
    m.axis = 0;
    m.max_abs_error = 0.5;
    m.rms_error = 0.3952847075210474;  // sqrt((0.25² + 0.5²) / 2)
    m.num_samples = 3;
    m.desired = {0.0, 0.5, 1.0};
    m.output = {0.0, 0.25, 0.5};
    m.num_inputs = 2;
    m.input = {0.125, 0.125};
    m.held = {0, 1};
    vectors.push_back(Make("axis_report_t", "AXIS0_REPORT", Link(0x40), m, 2,
                           "utime=" + std::to_string(kUtime) + " session=4242 rep=1 axis=0 "
                           "max_abs_error=0.5 rms_error=" + Real(m.rms_error) +
                           " num_samples=3 desired=" + Reals(m.desired) + " output=" +
                           Reals(m.output) + " num_inputs=2 input=" + Reals(m.input) +
                           " held=" + Ints(m.held)));
  }
  {
    plant_status_t m{};
    m.utime = kUtime;
    m.session = kSession;
    m.rep = 1;
    m.step = 2;
    m.state = plant_status_t::DONE;
    m.ignored_messages = 3;
    m.retransmissions = 4;
    m.restarts = 0;
    m.num_axes = 1;
    m.misses = {1};
    m.applied_digest = {0x0fedcba987654321LL};
    m.total_misses = 1;
    m.steps_timed = 2;
    m.lateness_p50 = 0.000125;
    m.lateness_p99 = 0.0005;
    m.lateness_max = 0.001;
    m.overruns = 0;
    vectors.push_back(Make("plant_status_t", "PLANT_STATUS", Link(0x60), m, 1,
                           "utime=" + std::to_string(kUtime) + " session=4242 rep=1 step=2 "
                           "state=2 ignored_messages=3 retransmissions=4 restarts=0 num_axes=1 "
                           "misses=[1] applied_digest=[1147797409030816545] total_misses=1 "
                           "steps_timed=2 lateness_p50=0.000125 lateness_p99=0.0005 "
                           "lateness_max=0.001 overruns=0"));
  }
  return vectors;
}

// Hex in lines of 32 bytes, each after "NAME OFFSET:" (offset in hex), as the document has it.
std::string HexLines(const std::string& name, const std::uint8_t* data, std::size_t size) {
  std::string text;
  for (std::size_t at = 0; at < size; at += 32) {
    char offset[24];
    std::snprintf(offset, sizeof offset, "%04zx", at);
    text += name + " " + offset + ": " + Hex(data + at, std::min<std::size_t>(32, size - at)) +
            "\n";
  }
  return text;
}

std::string Block(const Vector& v) {
  const std::size_t n = v.bytes.size(), covered = n - AuthTrailer::kTagSize;
  std::string text = "vector " + v.type + " " + v.channel + "\n";
  text += KeyLine(v.key) + "\n";
  text += "fields " + v.fields + "\n";
  char auth[160];
  std::snprintf(auth, sizeof auth,
                "auth key_set=0x%016llx signer=%d instance=0x%016llx counter=%lld\n",
                static_cast<unsigned long long>(kKeySet),
                static_cast<int>(AuthTrailer::Read(v.bytes.data(), n).signer),
                static_cast<unsigned long long>(kInstance), static_cast<long long>(kCounter));
  text += auth;
  text += "size " + std::to_string(n) + " covered " + std::to_string(covered) + "\n";
  text += HexLines("message", v.bytes.data(), n);
  text += HexLines("tag", v.bytes.data() + covered, AuthTrailer::kTagSize);
  return text;
}

// The document's vector blocks: each from a line "vector ..." up to the code fence closing it.
std::vector<std::string> DocumentBlocks() {
  std::ifstream in(DLC_SOURCE_DIR "/docs/protocol.md");
  std::vector<std::string> blocks;
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("vector ", 0) == 0) {
      inside = true;
      block.clear();
    }
    if (!inside) continue;
    if (line.rfind("```", 0) == 0) {
      blocks.push_back(block);
      inside = false;
      continue;
    }
    block += line + "\n";
  }
  return blocks;
}

// The lines of `block` whose first word is `name`, their words after it joined.
std::string Joined(const std::string& block, const std::string& name) {
  std::istringstream in(block);
  std::string line, joined;
  while (std::getline(in, line)) {
    if (line.rfind(name + " ", 0) != 0) continue;
    const std::size_t colon = line.find(": ");
    joined += colon == std::string::npos ? line.substr(name.size() + 1) : line.substr(colon + 2);
  }
  return joined;
}

// Decodes `bytes` as `type`; true when it takes exactly all of them.
bool DecodesAs(const std::string& type, const Bytes& bytes) {
  const auto whole = [&bytes](auto message) {
    const int size = static_cast<int>(bytes.size());
    return message.decode(bytes.data(), 0, size) == size;
  };
  if (type == "repetition_t") return whole(repetition_t{});
  if (type == "axis_output_t") return whole(axis_output_t{});
  if (type == "axis_input_t") return whole(axis_input_t{});
  if (type == "axis_table_t") return whole(axis_table_t{});
  if (type == "axis_history_t") return whole(axis_history_t{});
  if (type == "axis_report_t") return whole(axis_report_t{});
  if (type == "plant_status_t") return whole(plant_status_t{});
  return false;
}

TEST(ProtocolVectorsTest, TheDocumentHoldsTheVectorsTheCodeMakes) {
  const std::vector<Vector> vectors = Vectors();
  if (std::getenv("DLC_PRINT_VECTORS") != nullptr) {
    for (const Vector& v : vectors) std::printf("```text\n%s```\n\n", Block(v).c_str());
  }
  const std::vector<std::string> blocks = DocumentBlocks();
  ASSERT_EQ(blocks.size(), vectors.size())
      << "docs/protocol.md should hold one vector block per message type";
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    EXPECT_EQ(blocks[i], Block(vectors[i]))
        << "docs/protocol.md's vector " << i + 1 << " (" << vectors[i].type
        << ") is not what the code makes; DLC_PRINT_VECTORS=1 prints it";
  }
}

TEST(ProtocolVectorsTest, EachDocumentedVectorChecksOnItsOwn) {
  const std::vector<std::string> blocks = DocumentBlocks();
  ASSERT_FALSE(blocks.empty());
  for (const std::string& block : blocks) {
    std::istringstream head(block);
    std::string word, type, channel;
    head >> word >> type >> channel;
    SCOPED_TRACE(type + " on " + channel);
    const Bytes bytes = FromHex(Joined(block, "message"));
    const Bytes tag = FromHex(Joined(block, "tag"));
    ASSERT_GE(bytes.size(), AuthTrailer::kSize);
    EXPECT_TRUE(DecodesAs(type, bytes));
    ASSERT_EQ(tag.size(), AuthTrailer::kTagSize);
    EXPECT_TRUE(std::equal(tag.begin(), tag.end(), bytes.end() - AuthTrailer::kTagSize))
        << "the tag is the message's last 64 bytes";

    ChannelKey key;
    const std::string hmac = Joined(block, "key hmac-sha256");
    if (!hmac.empty()) {
      key.kind = ChannelKey::Kind::kLink;
      const Bytes link = FromHex(hmac);
      ASSERT_EQ(link.size(), key.link.size());
      std::copy(link.begin(), link.end(), key.link.begin());
      // HMAC-SHA256 fills the first 32 bytes of the tag; the rest are 0.
      EXPECT_TRUE(std::all_of(tag.begin() + 32, tag.end(), [](std::uint8_t b) { return b == 0; }));
    } else {
      key.kind = ChannelKey::Kind::kSignature;
      const Bytes pub = FromHex(Joined(block, "key ed25519-public"));
      ASSERT_EQ(pub.size(), key.public_key.size());
      std::copy(pub.begin(), pub.end(), key.public_key.begin());
    }
    EXPECT_TRUE(HasValidTag(channel, key, bytes.data(), bytes.size()));
    // The tag covers every byte before it and the channel's name.
    for (std::size_t at : {std::size_t{0}, bytes.size() / 2, bytes.size() - AuthTrailer::kSize,
                           bytes.size() - AuthTrailer::kTagSize - 1}) {
      Bytes flipped = bytes;
      flipped[at] ^= 1;
      EXPECT_FALSE(HasValidTag(channel, key, flipped.data(), flipped.size())) << "byte " << at;
    }
    EXPECT_FALSE(HasValidTag(channel + "X", key, bytes.data(), bytes.size()));
    // The trailer's fields sit where auth_t says: key_set, signer, instance, counter.
    const AuthTrailer trailer = AuthTrailer::Read(bytes.data(), bytes.size());
    EXPECT_EQ(trailer.key_set, kKeySet);
    EXPECT_EQ(trailer.instance, kInstance);
    EXPECT_EQ(trailer.counter, kCounter);
  }
}

}  // namespace
}  // namespace dlc
