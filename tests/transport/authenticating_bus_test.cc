// Authenticated channels: the auth_t trailer's place, the key set and its files, and the
// AuthenticatingBus refusing (and counting) unsigned, foreign, tampered, replayed and
// wrong-writer messages while delivering the genuine ones unchanged.
#include "dlc/transport/authenticating_bus.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dlc/auth_t.hpp"
#include "dlc/axis_input_t.hpp"
#include "dlc/axis_output_t.hpp"
#include "dlc/axis_report_t.hpp"
#include "dlc/repetition_t.hpp"
#include "dlc/protocol/channels.h"
#include "dlc/protocol/key_set.h"
#include "tests/support/test_support.h"
#include "dlc/transport/in_memory_bus.h"
#include "dlc/transport/lcm_wire_bounds.h"
#include "tests/support/network_run.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Runs `f`, which must throw E whose message contains `part` (the problem's fix).
template <class E, class F>
void ExpectThrowsContaining(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "did not throw; expected a message with '" << part << "'";
  } catch (const E& e) {
    EXPECT_THAT(e.what(), HasSubstr(part));
  }
}

template <class Msg>
std::vector<std::uint8_t> Encode(const Msg& message) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  EXPECT_EQ(message.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

TEST(AuthTrailerTest, IsTheLast92BytesOfEveryMessage) {
  EXPECT_EQ(auth_t{}._getEncodedSizeNoHash(), static_cast<int>(AuthTrailer::kSize));
  EXPECT_EQ(AuthTrailer::kSize, 92u);
  axis_report_t report{};
  report.num_samples = 3;
  report.desired = report.output = {1, 2, 3};
  report.num_inputs = 2;
  report.input = {4, 5};
  report.held = {0, 1};
  report.auth.key_set = 0x0102030405060708LL;
  report.auth.signer = auth_t::AXIS0 + 5;
  report.auth.instance = -7;
  report.auth.counter = -2;  // any bits
  const std::vector<std::uint8_t> bytes = Encode(report);
  const AuthTrailer trailer = AuthTrailer::Read(bytes.data(), bytes.size());
  EXPECT_EQ(trailer.key_set, report.auth.key_set);
  EXPECT_EQ(trailer.signer, report.auth.signer);
  EXPECT_EQ(trailer.instance, report.auth.instance);
  EXPECT_EQ(trailer.counter, report.auth.counter);
  // And writing is reading's inverse.
  std::vector<std::uint8_t> rewritten = bytes;
  AuthTrailer other{77, 3, 55, 99};
  other.WriteFields(rewritten.data(), rewritten.size());
  axis_report_t decoded;
  ASSERT_EQ(decoded.decode(rewritten.data(), 0, static_cast<int>(rewritten.size())),
            static_cast<int>(rewritten.size()));
  EXPECT_EQ(decoded.auth.key_set, 77);
  EXPECT_EQ(decoded.auth.signer, 3);
  EXPECT_EQ(decoded.auth.instance, 55);
  EXPECT_EQ(decoded.auth.counter, 99);
  EXPECT_EQ(decoded.input, report.input);
  EXPECT_EQ(FormatKeySetId(0x0102030405060708LL), "0102030405060708");
  EXPECT_EQ(FormatKeySetId(-1), "ffffffffffffffff");
}

TEST(RoleTest, SignersAreTheAuthTypesConstants) {
  EXPECT_EQ(Role::Coordinator().signer(), auth_t::COORDINATOR);
  EXPECT_EQ(Role::Plant().signer(), auth_t::PLANT);
  EXPECT_EQ(Role::Axis(3).signer(), auth_t::AXIS0 + 3);
  EXPECT_EQ(Role::Parse("axis12"), Role::Axis(12));
  EXPECT_EQ(Role::Parse("plant").name(), "plant");
  EXPECT_THROW(Role::Parse("axis"), std::invalid_argument);
  EXPECT_THROW(Role::Parse("robot"), std::invalid_argument);
}

TEST(KeySetTest, EachRoleHoldsOnlyTheKeysOfItsOwnChannels) {
  const std::vector<KeyFile> files = MakeKeySet(3);
  ASSERT_EQ(files.size(), 5u);
  const KeyFile& coordinator = files[0];
  const KeyFile& plant = files[1];
  const KeyFile& axis1 = files[3];
  EXPECT_TRUE(coordinator.has_coordinator_secret);
  EXPECT_FALSE(plant.has_coordinator_secret);
  EXPECT_FALSE(axis1.has_coordinator_secret);
  EXPECT_EQ(axis1.links.size(), 2u);  // the plant and the coordinator, no other axis
  EXPECT_EQ(axis1.links.count(Role::Axis(0)), 0u);
  EXPECT_EQ(plant.links.size(), 4u);  // three axes and the coordinator
  EXPECT_EQ(axis1.links.at(Role::Plant()), plant.links.at(Role::Axis(1)));
  EXPECT_NE(plant.links.at(Role::Axis(0)), plant.links.at(Role::Axis(1)));
  for (const KeyFile& f : files) EXPECT_EQ(f.key_set, coordinator.key_set);
  EXPECT_NE(MakeKeySet(3)[0].key_set, coordinator.key_set);

  // What axis 1 may write: its input, table and report; it reads its output, history and
  // DLC_REPETITION (which it can check, not sign).
  const AuthPolicy policy = PolicyFor(axis1);
  std::vector<std::string> writes, reads;
  for (const auto& [channel, authority] : policy.channels) {
    (authority.writer == policy.self ? writes : reads).push_back(channel);
  }
  EXPECT_EQ(writes, (std::vector<std::string>{"AXIS1_INPUT", "AXIS1_REPORT", "AXIS1_TABLE"}));
  EXPECT_EQ(reads, (std::vector<std::string>{"AXIS1_HISTORY", "AXIS1_OUTPUT", "DLC_REPETITION"}));
  EXPECT_FALSE(policy.channels.at("DLC_REPETITION").key.has_secret);
}

TEST(KeySetTest, FilesRoundTripAndBadOnesAreRefusedWithTheFix) {
  const test::FreshDir dir(test::CurrentTestName());
  const std::vector<KeyFile> files = MakeKeySet(2);
  const std::string path = dir.string() + "/coordinator.key";
  WriteKeyFile(path, files[0]);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const KeyFile read = ReadKeyFile(path);
  EXPECT_EQ(read.key_set, files[0].key_set);
  EXPECT_EQ(read.role, Role::Coordinator());
  EXPECT_EQ(read.links, files[0].links);
  EXPECT_EQ(read.coordinator_secret, files[0].coordinator_secret);
  EXPECT_EQ(read.coordinator_public, files[0].coordinator_public);

  ExpectThrowsContaining<std::runtime_error>([&] { WriteKeyFile(path, files[0]); },
                                             "never overwritten");
  ExpectThrowsContaining<std::runtime_error>(
      [&] { LoadAuthPolicy(path, Role::Plant(), 2); }, "give this process plant.key");
  ExpectThrowsContaining<std::runtime_error>(
      [&] { LoadAuthPolicy(path, Role::Coordinator(), 3); }, "--axes 3");
  ::chmod(path.c_str(), 0644);
  ExpectThrowsContaining<std::runtime_error>([&] { ReadKeyFile(path); }, "chmod 600");
  ::chmod(path.c_str(), 0600);

  // One hex digit too few on a link line: the line is named.
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t link = text.find("link plant ");
  ASSERT_NE(link, std::string::npos);
  text.erase(link + 11, 1);
  const std::string bad = dir.string() + "/bad.key";
  {
    std::ofstream out(bad);
    out << text;
  }
  ::chmod(bad.c_str(), 0600);
  ExpectThrowsContaining<std::runtime_error>([&] { ReadKeyFile(bad); }, "64 hex digits");
}

// A two-axis run's processes on one in-memory network, each with its role's keys, plus a
// rogue that publishes raw bytes.
struct Deployment {
  InMemoryNetwork net;
  std::vector<KeyFile> keys = MakeKeySet(2);
  InMemoryBus plant_wire{net, "plant"}, agent0_wire{net, "agent0"}, agent1_wire{net, "agent1"},
      rogue{net, "rogue"};
  AuthenticatingBus plant{plant_wire, PolicyFor(keys[1])};
  AuthenticatingBus agent0{agent0_wire, PolicyFor(keys[2])};
  AuthenticatingBus agent1{agent1_wire, PolicyFor(keys[3])};
  std::vector<axis_output_t> at_agent0;
  std::vector<axis_input_t> at_plant;
  std::vector<repetition_t> repetitions_at_agent0;
  std::vector<std::vector<std::uint8_t>> wire0;  // the bytes on AXIS0_OUTPUT, as a sniffer sees

  Deployment() {
    agent0.Subscribe<axis_output_t>("AXIS0_OUTPUT",
                                     [this](const axis_output_t& m) { at_agent0.push_back(m); });
    agent0.Subscribe<repetition_t>(
        "DLC_REPETITION", [this](const repetition_t& m) { repetitions_at_agent0.push_back(m); });
    plant.Subscribe<axis_input_t>("AXIS1_INPUT",
                                  [this](const axis_input_t& m) { at_plant.push_back(m); });
    rogue.SubscribeRaw("AXIS0_OUTPUT", [this](const std::uint8_t* data, std::size_t size) {
      wire0.emplace_back(data, data + size);
    });
  }
  void Flush() { net.RunUntil([] { return false; }); }
};

std::int64_t Now() { return AuthenticatingBus::SystemWallClockNanos(); }
constexpr std::int64_t kSecond = 1000000000;

axis_output_t Output(int step) {
  axis_output_t m{};
  m.session = 11;
  m.rep = 2;
  m.step = step;
  m.position = 0.25 * step;
  m.velocity = -1.5;
  m.nonce = 1234 + step;
  return m;
}

TEST(AuthenticatingBusTest, DeliversWhatTheWriterSignedUnchangedAndOnce) {
  Deployment d;
  d.plant.Publish("AXIS0_OUTPUT", Output(0));
  d.plant.Publish("AXIS0_OUTPUT", Output(1));
  d.Flush();
  ASSERT_EQ(d.at_agent0.size(), 2u);
  EXPECT_EQ(d.at_agent0[1].step, 1);
  EXPECT_EQ(d.at_agent0[1].position, 0.25);
  EXPECT_EQ(d.at_agent0[1].nonce, 1235);
  EXPECT_EQ(d.at_agent0[1].auth.key_set, d.keys[0].key_set);
  EXPECT_EQ(d.at_agent0[1].auth.signer, auth_t::PLANT);
  EXPECT_GT(d.at_agent0[1].auth.counter, d.at_agent0[0].auth.counter);
  EXPECT_EQ(d.agent0.auth_rejections()->total(), 0);
  EXPECT_EQ(d.agent0.accepted_count(), 2);
}

TEST(AuthenticatingBusTest, RefusesUnsignedTamperedReplayedAndForeignMessages) {
  Deployment d;
  d.plant.Publish("AXIS0_OUTPUT", Output(3));
  d.Flush();
  ASSERT_EQ(d.wire0.size(), 1u);
  const std::vector<std::uint8_t> genuine = d.wire0[0];

  d.rogue.Publish("AXIS0_OUTPUT", Output(4));  // unsigned
  std::vector<std::uint8_t> tampered = genuine;
  tampered[30] ^= 1;  // one bit of the payload
  d.rogue.PublishRaw("AXIS0_OUTPUT", tampered.data(), tampered.size());
  d.rogue.PublishRaw("AXIS0_OUTPUT", genuine.data(), genuine.size());  // replayed
  // The same bytes on another channel of the same link key: the channel's name is signed.
  d.rogue.PublishRaw("AXIS0_HISTORY", genuine.data(), genuine.size());
  // Another deployment's plant, with its own keys.
  InMemoryBus other_wire(d.net, "other");
  AuthenticatingBus other(other_wire, PolicyFor(MakeKeySet(2)[1]));
  other.Publish("AXIS0_OUTPUT", Output(5));
  d.Flush();

  EXPECT_EQ(d.at_agent0.size(), 1u);
  const AuthRejections& r = *d.agent0.auth_rejections();
  EXPECT_EQ(r.unsigned_messages, 1);
  EXPECT_EQ(r.bad_tag, 1);
  EXPECT_EQ(r.replayed, 1);
  EXPECT_EQ(r.foreign_key_set, 1);
  EXPECT_EQ(r.total(), 4);  // AXIS0_HISTORY has no subscriber here
  EXPECT_EQ(r.ToString(), "1 unsigned, 1 foreign key set, 1 bad tag, 1 replayed");
  EXPECT_EQ(r.by_channel.at("AXIS0_OUTPUT"), 4);
  EXPECT_EQ(r.WorstChannel(), "AXIS0_OUTPUT");
}

TEST(AuthenticatingBusTest, AnAxisKeyCannotWriteAnotherAxisOrTheRepetition) {
  Deployment d;
  axis_input_t input{};
  input.session = 11;
  input.rep = 2;
  input.u = 9.0;
  // Through its own bus: refused before anything is sent.
  EXPECT_THROW(d.agent0.Publish("AXIS1_INPUT", input), std::logic_error);
  EXPECT_THROW(d.agent0.Publish("DLC_REPETITION", repetition_t{}), std::logic_error);

  // Forged by hand with everything axis 0 holds: as itself, or claiming to be axis 1.
  std::vector<std::uint8_t> bytes = Encode(input);
  const ChannelKey axis0_link = PolicyFor(d.keys[2]).channels.at("AXIS0_INPUT").key;
  for (std::int32_t signer : {auth_t::AXIS0 + 0, auth_t::AXIS0 + 1}) {
    AuthTrailer{d.keys[0].key_set, signer, 5, Now() + 1000}.WriteFields(bytes.data(), bytes.size());
    WriteTag("AXIS1_INPUT", axis0_link, bytes.data(), bytes.size());
    d.rogue.PublishRaw("AXIS1_INPUT", bytes.data(), bytes.size());
  }
  // A STOP tagged with a link key where a coordinator signature belongs.
  repetition_t stop{};
  stop.session = 11;
  stop.phase = repetition_t::STOP;
  std::vector<std::uint8_t> stop_bytes = Encode(stop);
  AuthTrailer{d.keys[0].key_set, auth_t::COORDINATOR, 5, Now() + 1000}.WriteFields(stop_bytes.data(),
                                                                            stop_bytes.size());
  WriteTag("DLC_REPETITION", axis0_link, stop_bytes.data(), stop_bytes.size());
  d.rogue.PublishRaw("DLC_REPETITION", stop_bytes.data(), stop_bytes.size());
  d.Flush();

  EXPECT_TRUE(d.at_plant.empty());
  EXPECT_EQ(d.plant.auth_rejections()->wrong_writer, 1);
  EXPECT_EQ(d.plant.auth_rejections()->bad_tag, 1);
  EXPECT_TRUE(d.repetitions_at_agent0.empty());
  EXPECT_EQ(d.agent0.auth_rejections()->bad_tag, 1);

  // The genuine axis 1 still gets through, after the forgeries' later counters.
  d.agent1.Publish("AXIS1_INPUT", input);
  d.Flush();
  ASSERT_EQ(d.at_plant.size(), 1u);
  EXPECT_EQ(d.at_plant[0].u, 9.0);
}

TEST(AuthenticatingBusTest, OnlyTheCoordinatorSignsTheRepetitionAndEveryoneChecksIt) {
  Deployment d;
  AuthenticatingBus coordinator(d.rogue, PolicyFor(d.keys[0]));
  repetition_t start{};
  start.session = 11;
  start.rep = 1;
  start.phase = repetition_t::START;
  coordinator.Publish("DLC_REPETITION", start);
  d.Flush();
  ASSERT_EQ(d.repetitions_at_agent0.size(), 1u);
  EXPECT_EQ(d.repetitions_at_agent0[0].auth.signer, auth_t::COORDINATOR);
}

// A wall clock `offset` ns away from this host's.
AuthenticatingBus::WallClock ClockOff(std::int64_t offset) {
  return [offset] { return Now() + offset; };
}

repetition_t Start(std::int64_t session, int rep) {
  repetition_t start{};
  start.session = session;
  start.rep = rep;
  start.phase = repetition_t::START;
  return start;
}

// The freshness rule (authenticating_bus.h): a recording of an older run, played back to a
// receiver that has just started (which has no counter to compare with), is refused.
TEST(FreshnessTest, ARecordingOlderThanTheWindowIsRefusedByAReceiverThatJustStarted) {
  Deployment d;
  std::vector<std::vector<std::uint8_t>> recorded;
  d.rogue.SubscribeRaw("DLC_REPETITION", [&](const std::uint8_t* data, std::size_t size) {
    recorded.emplace_back(data, data + size);
  });
  InMemoryBus coordinator_wire(d.net, "coordinator");
  {
    AuthenticatingBus run_a(coordinator_wire, PolicyFor(d.keys[0]));
    run_a.Publish("DLC_REPETITION", Start(1111, 1));
    d.Flush();
  }
  ASSERT_EQ(recorded.size(), 1u);
  ASSERT_EQ(d.repetitions_at_agent0.size(), 1u);  // live, it was accepted

  // Run B's plant, started 11 s later (its clock says so): it has heard nothing yet.
  const std::int64_t later = 11 * kSecond;
  InMemoryBus plant_b_wire(d.net, "plant_b");
  AuthenticatingBus plant_b(plant_b_wire, PolicyFor(d.keys[1]), ClockOff(later));
  std::vector<repetition_t> at_plant_b;
  plant_b.Subscribe<repetition_t>("DLC_REPETITION",
                                  [&](const repetition_t& m) { at_plant_b.push_back(m); });
  d.rogue.PublishRaw("DLC_REPETITION", recorded[0].data(), recorded[0].size());
  d.Flush();
  EXPECT_TRUE(at_plant_b.empty()) << "an 11 s old START opened run B's session";
  const AuthRejections& r = *plant_b.auth_rejections();
  EXPECT_EQ(r.outside_window, 1);
  EXPECT_EQ(r.total(), 1);
  EXPECT_EQ(r.worst_skew_channel, "DLC_REPETITION");
  EXPECT_LE(r.worst_skew_ns, -later);
  EXPECT_GT(r.worst_skew_ns, -later - kSecond);
  EXPECT_EQ(r.ToString(), "1 outside the clock window");

  // Run B's coordinator, live: accepted.
  AuthenticatingBus run_b(coordinator_wire, PolicyFor(d.keys[0]), ClockOff(later));
  run_b.Publish("DLC_REPETITION", Start(2222, 1));
  d.Flush();
  ASSERT_EQ(at_plant_b.size(), 1u);
  EXPECT_EQ(at_plant_b[0].session, 2222);
}

TEST(FreshnessTest, AWriterWhoseClockIsOffByMoreThanTheWindowIsNamedWithTheSkew) {
  Deployment d;
  InMemoryBus behind_wire(d.net, "plant_behind"), ahead_wire(d.net, "plant_ahead");
  AuthenticatingBus behind(behind_wire, PolicyFor(d.keys[1]), ClockOff(-63 * kSecond));
  behind.Publish("AXIS0_OUTPUT", Output(0));
  d.Flush();
  EXPECT_TRUE(d.at_agent0.empty());
  const AuthRejections& r = *d.agent0.auth_rejections();
  EXPECT_EQ(r.outside_window, 1);
  const std::string hint = RejectionHint(r);
  EXPECT_THAT(hint, HasSubstr("outside ±10.0 s of this host's clock, up to 63.0 s in the past"));
  EXPECT_THAT(hint, HasSubstr("clocks set apart: its writer's clock is 63.0 s behind this host's"));
  EXPECT_THAT(hint, HasSubstr("(on AXIS0_OUTPUT)"));
  EXPECT_THAT(hint, HasSubstr("NTP"));
  EXPECT_THAT(hint, Not(HasSubstr("key file")));

  AuthenticatingBus ahead(ahead_wire, PolicyFor(d.keys[1]), ClockOff(125 * kSecond));
  ahead.Publish("AXIS0_OUTPUT", Output(1));
  d.Flush();
  EXPECT_TRUE(d.at_agent0.empty());
  EXPECT_EQ(r.outside_window, 2);
  EXPECT_THAT(RejectionHint(r), HasSubstr("its writer's clock is 125.0 s ahead of this host's"));

  // Within the window the clocks may differ: accepted.
  InMemoryBus near_wire(d.net, "plant_near");
  AuthenticatingBus near(near_wire, PolicyFor(d.keys[1]), ClockOff(-9 * kSecond));
  near.Publish("AXIS0_OUTPUT", Output(2));
  d.Flush();
  ASSERT_EQ(d.at_agent0.size(), 1u);
  EXPECT_EQ(d.at_agent0[0].step, 2);
}

// Was refused as `replayed` while the counter was per channel: a restarted sender whose clock
// was set back is a new instance, and within the window it is believed.
TEST(FreshnessTest, ARestartedWriterWithItsClockSetBackWithinTheWindowIsBelieved) {
  Deployment d;
  InMemoryBus plant_wire(d.net, "plant_again");
  d.plant.Publish("AXIS0_OUTPUT", Output(0));
  d.plant.Publish("AXIS0_OUTPUT", Output(1));
  d.Flush();
  ASSERT_EQ(d.wire0.size(), 2u);
  AuthenticatingBus restarted(plant_wire, PolicyFor(d.keys[1]), ClockOff(-5 * kSecond));
  restarted.Publish("AXIS0_OUTPUT", Output(0));
  d.Flush();
  ASSERT_EQ(d.at_agent0.size(), 3u);
  EXPECT_EQ(d.agent0.auth_rejections()->total(), 0);
  // Its former self's messages are still replays.
  d.rogue.PublishRaw("AXIS0_OUTPUT", d.wire0[0].data(), d.wire0[0].size());
  d.Flush();
  EXPECT_EQ(d.at_agent0.size(), 3u);
  EXPECT_EQ(d.agent0.auth_rejections()->replayed, 1);
}

// Two coordinators with one key: each is accepted in its own order (the protocol's sessions
// tell them apart); before, the later one's counter made the first one's `replayed`.
TEST(AuthenticatingBusTest, TwoWritersWithOneKeyAreEachAcceptedInTheirOwnOrder) {
  Deployment d;
  InMemoryBus first_wire(d.net, "coordinator1"), second_wire(d.net, "coordinator2");
  AuthenticatingBus first(first_wire, PolicyFor(d.keys[0]));
  AuthenticatingBus second(second_wire, PolicyFor(d.keys[0]), ClockOff(3 * kSecond));
  EXPECT_NE(first.instance(), second.instance());
  for (int rep = 1; rep <= 3; ++rep) {
    second.Publish("DLC_REPETITION", Start(2, rep));
    d.Flush();
    first.Publish("DLC_REPETITION", Start(1, rep));
    d.Flush();
  }
  ASSERT_EQ(d.repetitions_at_agent0.size(), 6u);
  EXPECT_EQ(d.agent0.auth_rejections()->total(), 0);
  EXPECT_EQ(d.repetitions_at_agent0[5].session, 1);
  EXPECT_EQ(d.repetitions_at_agent0[5].auth.instance, first.instance());
}

TEST(AuthenticatingBusTest, EverySubscriberOfAChannelGetsEachMessageOnce) {
  Deployment d;
  std::vector<repetition_t> second_subscriber;
  d.agent0.Subscribe<repetition_t>("DLC_REPETITION",
                                   [&](const repetition_t& m) { second_subscriber.push_back(m); });
  AuthenticatingBus coordinator(d.rogue, PolicyFor(d.keys[0]));
  coordinator.Publish("DLC_REPETITION", Start(11, 1));
  coordinator.Publish("DLC_REPETITION", Start(11, 2));
  d.Flush();
  EXPECT_EQ(d.repetitions_at_agent0.size(), 2u);
  EXPECT_EQ(second_subscriber.size(), 2u);
  EXPECT_EQ(d.agent0.auth_rejections()->total(), 0) << "a second subscription is no replay";
  EXPECT_EQ(d.agent0.accepted_count(), 2);
}

TEST(RejectionHintTest, NamesTheOtherKeySetAndThisProcesssOne) {
  Deployment d;
  InMemoryBus other_wire(d.net, "other");
  const std::vector<KeyFile> other_keys = MakeKeySet(2);
  AuthenticatingBus other(other_wire, PolicyFor(other_keys[1]));
  other.Publish("AXIS0_OUTPUT", Output(5));
  d.Flush();
  const std::string hint = RejectionHint(*d.agent0.auth_rejections());
  EXPECT_THAT(hint, HasSubstr("1 were signed in key set " + FormatKeySetId(other_keys[0].key_set) +
                              " (on AXIS0_OUTPUT), this process holds key set " +
                              FormatKeySetId(d.keys[0].key_set)));
  EXPECT_THAT(hint, HasSubstr("one dlc keys set"));
  EXPECT_THAT(hint, Not(HasSubstr("its writer run")));

  d.rogue.Publish("AXIS0_OUTPUT", Output(6));  // unsigned
  d.Flush();
  EXPECT_THAT(RejectionHint(*d.agent0.auth_rejections()),
              HasSubstr("1 were unsigned: their writer runs without --keys"));
}

// Without keys nothing is signed, so every byte of the trailer must be 0 (it was uninitialized
// stack and heap: addresses on the wire). The endpoints run a whole run in each mode over the
// in-memory network, unkeyed, as the processes wire them; a sniffer reads every channel. Keyed
// listeners of each role count what they hear as `unsigned`, not `foreign key set`.
class UnkeyedTrailerTest : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(UnkeyedTrailerTest, IsAllZerosOnEveryChannelAndAKeyedReceiverCallsItUnsigned) {
  const Scenario scenario = test::Example1Study(3, GetParam());
  const int m = scenario.num_axes();
  InMemoryNetwork net;
  const test::FreshDir dir(test::CurrentTestName());
  std::vector<std::unique_ptr<AgentStore>> stores;
  for (int i = 0; i < m; ++i) stores.push_back(std::make_unique<AgentStore>(dir.string(), i));
  test::PlantProcess plant(net, scenario);
  std::vector<std::unique_ptr<test::AgentProcess>> agents;
  for (int i = 0; i < m; ++i) {
    agents.push_back(std::make_unique<test::AgentProcess>(net, scenario, i, stores[i].get()));
  }
  test::CoordinatorProcess coordinator(net, scenario,
                                       (dir / RunJournal::kFileName).string());

  InMemoryBus sniffer(net, "sniffer");
  std::map<std::string, long> messages, nonzero;
  const std::vector<KeyFile> keys = MakeKeySet(m);
  std::vector<std::unique_ptr<InMemoryBus>> wires;
  std::vector<std::unique_ptr<AuthenticatingBus>> listeners;
  for (const KeyFile& file : keys) {
    wires.push_back(std::make_unique<InMemoryBus>(net, "keyed_" + file.role.name()));
    listeners.push_back(std::make_unique<AuthenticatingBus>(*wires.back(), PolicyFor(file)));
  }
  for (const ChannelRoute& route : ChannelRoutes(m)) {
    sniffer.SubscribeRaw(route.channel, [&, channel = route.channel](const std::uint8_t* data,
                                                                      std::size_t size) {
      ++messages[channel];
      ASSERT_GE(size, AuthTrailer::kSize);
      for (std::size_t b = size - AuthTrailer::kSize; b < size; ++b) {
        if (data[b] != 0) {
          ++nonzero[channel];
          break;
        }
      }
    });
    for (const Role& reader : route.readers) {
      listeners[static_cast<std::size_t>(reader.signer())]->SubscribeRaw(
          route.channel, [](const std::uint8_t*, std::size_t) {});
    }
  }
  net.RunUntil([&] { return coordinator.endpoint.finished(); }, 10000000);
  ASSERT_TRUE(coordinator.endpoint.finished());
  EXPECT_EQ(coordinator.endpoint.failure(), "");

  std::vector<std::string> expected = {"DLC_REPETITION", "PLANT_STATUS"};
  for (int i = 0; i < m; ++i) {
    for (const std::string& channel : {AxisReportChannel(i), AxisInputChannel(i)}) {
      expected.push_back(channel);
    }
  }
  for (const std::string& channel : expected) {
    EXPECT_GT(messages[channel], 0) << channel << " carried nothing: the run is not what it seems";
  }
  long heard = 0;  // by the keyed readers: each message once per reader of its channel
  for (const ChannelRoute& route : ChannelRoutes(m)) {
    EXPECT_EQ(nonzero[route.channel], 0) << messages[route.channel] << " messages on "
                                         << route.channel;
    heard += messages[route.channel] * static_cast<long>(route.readers.size());
  }
  long refused = 0;
  for (const auto& listener : listeners) {
    const AuthRejections& r = *listener->auth_rejections();
    EXPECT_EQ(r.foreign_key_set, 0);
    EXPECT_EQ(r.total(), r.unsigned_messages);
    refused += r.unsigned_messages;
  }
  EXPECT_EQ(refused, heard) << "every unkeyed message heard by its keyed reader is `unsigned`";
}

INSTANTIATE_TEST_SUITE_P(
    EveryMode, UnkeyedTrailerTest,
    ::testing::Values(std::vector<std::string>{},
                      std::vector<std::string>{"protocol.mode=realtime"},
                      std::vector<std::string>{"protocol.mode=batch", "protocol.time_scale=0"}));

}  // namespace
}  // namespace dlc
