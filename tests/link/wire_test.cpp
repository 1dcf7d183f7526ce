#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/link/wire.hpp>

namespace clfnav::link {
namespace {

StatePacket state() {
  StatePacket s;
  s.sequence = 7;
  s.timestamp = 12.5;
  s.x = 1.25;
  s.y = -3.5;
  s.z = 0.8;
  s.set_yaw(0.7);
  s.has_velocity = true;
  s.v_x = 0.4;
  s.v_y = -0.1;
  s.yaw_rate = 0.2;
  return s;
}

CommandPacket command() {
  CommandPacket c;
  c.sequence = 9;
  c.timestamp = 3.25;
  c.behavior = WireBehavior::kTurnInPlace;
  c.planner_status = 1;
  c.stop_cause = 0;
  c.waypose_index = 4;
  c.v_x = 0.0;
  c.v_y = 0.0;
  c.yaw_rate = -0.35;
  c.torso_yaw = 1.5;
  c.waypose_x = 2.0;
  c.waypose_y = 3.0;
  c.waypose_theta = -0.5;
  c.state_sequence = 77;
  return c;
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string_view check = "123456789";
  const std::vector<std::uint8_t> bytes(check.begin(), check.end());
  EXPECT_EQ(crc32(bytes), 0xCBF43926U);  // CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32({}), 0U);
}

TEST(Wire, RoundTripsBothPacketsBitForBit) {
  const auto s_bytes = encode(state());
  ASSERT_EQ(s_bytes.size(), kStateSize);
  // Magic "CLFN", version 1, type 1, little-endian.
  EXPECT_EQ(std::string_view(reinterpret_cast<const char*>(s_bytes.data()), 4), "CLFN");
  EXPECT_EQ(s_bytes[4], 1);
  EXPECT_EQ(s_bytes[6], 1);
  WireError e = WireError::kSize;
  const auto s = decode_state(s_bytes, e);
  ASSERT_TRUE(s) << to_string(e);
  EXPECT_EQ(e, WireError::kNone);
  EXPECT_EQ(s->sequence, 7u);
  EXPECT_EQ(s->x, 1.25);
  EXPECT_EQ(s->y, -3.5);
  EXPECT_NEAR(s->yaw(), 0.7, 1e-12);
  EXPECT_TRUE(s->has_velocity);
  EXPECT_EQ(s->yaw_rate, 0.2);
  EXPECT_EQ(encode(*s), s_bytes);

  const auto c_bytes = encode(command());
  ASSERT_EQ(c_bytes.size(), kCommandSize);
  const auto c = decode_command(c_bytes, e);
  ASSERT_TRUE(c) << to_string(e);
  EXPECT_EQ(c->behavior, WireBehavior::kTurnInPlace);
  EXPECT_EQ(c->yaw_rate, -0.35);
  EXPECT_EQ(c->state_sequence, 77u);
  EXPECT_EQ(encode(*c), c_bytes);
}

/// Why decode_state() refuses @p bytes (kNone: it accepts them).
WireError state_refusal(std::span<const std::uint8_t> bytes) {
  WireError e = WireError::kNone;
  return decode_state(bytes, e) ? WireError::kNone : e;
}

/// Why decode_command() refuses @p bytes (kNone: it accepts them).
WireError command_refusal(std::span<const std::uint8_t> bytes) {
  WireError e = WireError::kNone;
  return decode_command(bytes, e) ? WireError::kNone : e;
}

/// @p bytes with byte @p at replaced by @p value.
template <std::size_t N>
std::array<std::uint8_t, N> with_byte(std::array<std::uint8_t, N> bytes, std::size_t at,
                                      unsigned value) {
  bytes[at] = static_cast<std::uint8_t>(value);
  return bytes;
}

TEST(Wire, RefusesEachKindOfBadPacketWithItsCause) {
  const auto bytes = encode(state());
  // Truncated, padded, empty.
  EXPECT_EQ(state_refusal(std::span(bytes).first(kStateSize - 1)), WireError::kSize);
  EXPECT_EQ(state_refusal({}), WireError::kSize);
  // A command where a state is expected.
  EXPECT_EQ(state_refusal(encode(command())), WireError::kType);
  // Corrupted payload: the CRC catches it.
  EXPECT_EQ(state_refusal(with_byte(bytes, 40, bytes[40] ^ 0x10U)), WireError::kChecksum);
  EXPECT_EQ(state_refusal(with_byte(bytes, 0, 'X')), WireError::kBadMagic);
  EXPECT_EQ(state_refusal(with_byte(bytes, 4, 2)), WireError::kBadVersion);
  // Well-framed but NaN, or implausible: refused after the CRC passes.
  StatePacket nan = state();
  nan.x = NAN;
  EXPECT_EQ(state_refusal(encode(nan)), WireError::kNotFinite);
  StatePacket far = state();
  far.y = 1e9;
  EXPECT_EQ(state_refusal(encode(far)), WireError::kImplausible);
  StatePacket zero_q = state();
  zero_q.qw = zero_q.qx = zero_q.qy = zero_q.qz = 0.0;
  EXPECT_EQ(state_refusal(encode(zero_q)), WireError::kImplausible);
  CommandPacket fast = command();
  fast.v_x = 100.0;
  EXPECT_EQ(command_refusal(encode(fast)), WireError::kImplausible);
  auto behavior = encode(command());
  behavior[kHeaderSize] = 9;  // no such behaviour; fix the CRC so only the value is wrong
  const std::uint32_t crc = crc32(std::span(behavior).first(kCommandSize - 4));
  for (int i = 0; i < 4; ++i)
    behavior[kCommandSize - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_EQ(command_refusal(behavior), WireError::kImplausible);
}

// Every single-bit error anywhere in a packet is detected (CRC-32 detects
// all burst errors up to 32 bits).
TEST(Wire, EverySingleBitFlipIsRefused) {
  const auto bytes = encode(state());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto flipped = bytes;
      flipped[i] = static_cast<std::uint8_t>(flipped[i] ^ (1U << bit));
      WireError e = WireError::kNone;
      ASSERT_FALSE(decode_state(flipped, e)) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(Wire, RandomBytesNeverDecode) {
  Rng rng(5);
  std::vector<std::uint8_t> junk(kStateSize);
  for (int trial = 0; trial < 20000; ++trial) {
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng.uniform_index(256));
    WireError e = WireError::kNone;
    ASSERT_FALSE(decode_state(junk, e));
    ASSERT_NE(e, WireError::kNone);
  }
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The fuzz seeds were written by an independent encoder (Python's struct and
// zlib.crc32, see docs/wire.md): our decoder reads them field for field.
TEST(Wire, DecodesPacketsFromAnIndependentEncoder) {
  WireError e = WireError::kNone;
  const auto s = decode_state(read_bytes(CLFNAV_SOURCE_DIR "/fuzz/corpus/wire/state.bin"), e);
  ASSERT_TRUE(s) << to_string(e);
  EXPECT_EQ(s->sequence, 7u);
  EXPECT_EQ(s->timestamp, 12.5);
  EXPECT_EQ(s->x, 1.25);
  EXPECT_EQ(s->z, 0.8);
  EXPECT_EQ(s->yaw(), 0.0);
  EXPECT_TRUE(s->has_velocity);
  EXPECT_EQ(s->v_y, -0.1);
  const auto c = decode_command(read_bytes(CLFNAV_SOURCE_DIR "/fuzz/corpus/wire/command.bin"), e);
  ASSERT_TRUE(c) << to_string(e);
  EXPECT_EQ(c->behavior, WireBehavior::kWalk);
  EXPECT_EQ(c->waypose_index, 4u);
  EXPECT_EQ(c->v_x, 0.3);
  EXPECT_EQ(c->waypose_theta, -0.5);
  EXPECT_EQ(c->state_sequence, 77u);
}

TEST(SequenceFilter, OnlyNewerPacketsPassAcrossTheWrap) {
  SequenceFilter f;
  EXPECT_TRUE(f.accept(10));
  EXPECT_FALSE(f.accept(10));  // duplicate
  EXPECT_FALSE(f.accept(9));   // reordered
  EXPECT_TRUE(f.accept(12));   // a loss in between is fine
  SequenceFilter w;
  EXPECT_TRUE(w.accept(0xFFFFFFFEU));
  EXPECT_TRUE(w.accept(0xFFFFFFFFU));
  EXPECT_TRUE(w.accept(0U));  // wrapped: newer
  EXPECT_TRUE(w.accept(3U));
  EXPECT_FALSE(w.accept(0xFFFFFFFFU));
  w.reset();  // after a timeout a restarted sender is accepted
  EXPECT_TRUE(w.accept(1U));
}

// --- Version 2: authenticated packets -------------------------------------

/// The test key of scripts/wire_seeds.py: bytes 0, 1, ..., 31.
Key test_key() {
  Key k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(i);
  return k;
}

constexpr SessionWords kWords{0x1122334455667788ULL, 0x0102030405060708ULL};

WireError keyed_state_refusal(std::span<const std::uint8_t> bytes, const Key& key) {
  WireError e = WireError::kNone;
  SessionWords w;
  return decode_state(bytes, key, w, e) ? WireError::kNone : e;
}

TEST(WireAuthenticated, RoundTripsWithTheSessionWords) {
  const Key key = test_key();
  const auto s_bytes = encode(state(), key, kWords);
  ASSERT_EQ(s_bytes.size(), kAuthStateSize);
  EXPECT_EQ(s_bytes[4], 2);  // version 2
  WireError e = WireError::kSize;
  SessionWords words;
  const auto s = decode_state(s_bytes, key, words, e);
  ASSERT_TRUE(s) << to_string(e);
  EXPECT_EQ(words, kWords);
  EXPECT_EQ(s->x, 1.25);
  EXPECT_EQ(s->yaw_rate, 0.2);
  EXPECT_EQ(encode(*s, key, words), s_bytes);
  const auto c_bytes = encode(command(), key, kWords);
  ASSERT_EQ(c_bytes.size(), kAuthCommandSize);
  const auto c = decode_command(c_bytes, key, words, e);
  ASSERT_TRUE(c) << to_string(e);
  EXPECT_EQ(c->state_sequence, 77u);
  EXPECT_EQ(encode(*c, key, words), c_bytes);
}

TEST(WireAuthenticated, RefusesAnotherKeyAPlainPacketAndEveryFlippedBit) {
  const Key key = test_key();
  Key other = key;
  other.bytes[31] ^= 0x01U;  // one bit of the key
  const auto bytes = encode(state(), key, kWords);
  EXPECT_EQ(keyed_state_refusal(bytes, key), WireError::kNone);
  EXPECT_EQ(keyed_state_refusal(bytes, other), WireError::kTag);
  // A plain packet to a keyed end, and a keyed packet to a plain end.
  EXPECT_EQ(keyed_state_refusal(encode(state()), key), WireError::kUnauthenticated);
  EXPECT_EQ(state_refusal(bytes), WireError::kBadVersion);
  // Forged: a changed field with a recomputed CRC but no key fails the tag.
  auto forged = bytes;
  forged[kAuthHeaderSize] ^= 0x01U;
  const std::uint32_t crc = crc32(std::span(forged).first(kAuthStateSize - 4));
  for (int i = 0; i < 4; ++i)
    forged[kAuthStateSize - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_EQ(keyed_state_refusal(forged, key), WireError::kTag);
  // Noise anywhere, the tag included, is a checksum error (the CRC is last).
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto flipped = bytes;
      flipped[i] = static_cast<std::uint8_t>(flipped[i] ^ (1U << bit));
      const WireError e = keyed_state_refusal(flipped, key);
      ASSERT_NE(e, WireError::kNone) << "byte " << i << " bit " << bit;
      // Past magic, version and type, but for the size field: the CRC's.
      if (i >= 8 && (i < 12 || i >= 16)) {
        ASSERT_EQ(e, WireError::kChecksum) << "byte " << i << " bit " << bit;
      }
    }
  }
  // Session 0 is "none": no sender has it.
  EXPECT_EQ(keyed_state_refusal(encode(state(), key, {0, 5}), key), WireError::kImplausible);
}

// The seeds were tagged by Python's hmac (HMAC-SHA-512 truncated to 32
// bytes), not by libsodium: the two agree on every byte.
TEST(WireAuthenticated, DecodesPacketsTaggedByAnIndependentHmac) {
  const Key key = test_key();
  const auto state_bytes = read_bytes(CLFNAV_SOURCE_DIR "/fuzz/corpus/wire/state_v2.bin");
  WireError e = WireError::kNone;
  SessionWords words;
  const auto s = decode_state(state_bytes, key, words, e);
  ASSERT_TRUE(s) << to_string(e);
  EXPECT_EQ(words, kWords);
  EXPECT_EQ(s->v_y, -0.1);
  const auto again = encode(*s, key, words);
  EXPECT_TRUE(std::equal(again.begin(), again.end(), state_bytes.begin(), state_bytes.end()));
  const auto c = decode_command(read_bytes(CLFNAV_SOURCE_DIR "/fuzz/corpus/wire/command_v2.bin"),
                                key, words, e);
  ASSERT_TRUE(c) << to_string(e);
  EXPECT_EQ(c->waypose_theta, -0.5);
}

TEST(Key, ParsesHexAndRefusesWithoutQuotingTheKey) {
  const Key key = test_key();
  const std::string text = key_text(key);
  EXPECT_EQ(text.substr(0, 8), "00010203");
  EXPECT_EQ(parse_key("  " + text + "\n").bytes, key.bytes);
  std::string upper = text;
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  EXPECT_EQ(parse_key(upper).bytes, key.bytes);
  EXPECT_THROW((void)parse_key(text.substr(1)), std::invalid_argument);
  try {
    (void)parse_key(text.substr(0, 63) + "g");
    FAIL() << "a non-hex digit was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("character 64"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find(text.substr(0, 16)), std::string::npos) << e.what();
  }
}

using Verdict = Session::Verdict;

/// The session number of @p run with challenge @p challenge.
constexpr std::uint64_t number(std::uint32_t run, std::uint32_t challenge) {
  return (std::uint64_t{run} << 32) | challenge;
}

/// A session of run @p run whose challenges after the first are 1, 2, 3, ...
/// (the OS's random source in the program): its numbers are run:challenge.
Session counting_session(std::uint32_t run) {
  return Session(number(run, 0xF0), [next = std::uint64_t{0}]() mutable { return ++next; });
}

TEST(Session, HandshakeThenFreshInOrderPackets) {
  Session robot = counting_session(0xA);  // this end, run 0xA, challenge 0xF0
  EXPECT_EQ(robot.outgoing(), (SessionWords{number(0xA, 0xF0), 0}));
  // The planner (run 0xB) has not heard the robot yet: held off, answered.
  EXPECT_EQ(robot.admit({number(0xB, 7), 0}, 1), Verdict::kUnconfirmed);
  EXPECT_EQ(robot.outgoing(), (SessionWords{number(0xA, 0xF0), number(0xB, 7)}));
  // Once it echoes the robot's number its packets are acted on; the switch
  // to it gives the robot a new challenge (same run), which the planner then echoes.
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0xA, 0xF0)}, 2), Verdict::kFresh);
  EXPECT_EQ(robot.outgoing(), (SessionWords{number(0xA, 1), number(0xB, 7)}));
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0xA, 0xF0)}, 3), Verdict::kUnconfirmed);
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0xA, 0xF0)}, 3), Verdict::kUnconfirmed);
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0xA, 0xF0)}, 2), Verdict::kReplayed);
  // The planner's own challenge changes too: the robot echoes its newest number.
  EXPECT_EQ(robot.admit({number(0xB, 8), number(0xA, 1)}, 4), Verdict::kFresh);
  EXPECT_EQ(robot.outgoing().echo, number(0xB, 8));
  EXPECT_EQ(robot.admit({number(0xB, 8), number(0xA, 1)}, 4), Verdict::kReplayed);
  EXPECT_EQ(robot.admit({number(0xB, 8), number(0xA, 1)}, 1), Verdict::kReplayed);
  EXPECT_EQ(robot.admit({number(0xB, 8), number(0xA, 1)}, 9), Verdict::kFresh);
}

TEST(Session, RefusesReplaysFromEarlierRunsAndEndedSessions) {
  Session robot = counting_session(0xA);
  // Recorded in an earlier run of this end (it echoes that run's number).
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0x9, 1)}, 100), Verdict::kStale);
  EXPECT_EQ(robot.outgoing().echo, 0u);  // a stale packet is not answered
  EXPECT_EQ(robot.admit({number(0xB, 7), 0}, 1), Verdict::kUnconfirmed);
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0xA, 0xF0)}, 2), Verdict::kFresh);  // now A:1
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0xA, 1)}, 3), Verdict::kFresh);
  // While run 0xB is live, another run's first packets are not answered.
  EXPECT_EQ(robot.admit({number(0xC, 5), 0}, 1), Verdict::kUnconfirmed);
  EXPECT_EQ(robot.outgoing().echo, number(0xB, 7));
  // The planner restarts as run 0xC: once 0xB is silent (a new challenge,
  // A:2), 0xC is answered, and switched to once it echoes A:2.
  robot.peer_silent();
  EXPECT_EQ(robot.outgoing().session, number(0xA, 2));
  EXPECT_EQ(robot.admit({number(0xC, 5), 0}, 1), Verdict::kUnconfirmed);
  EXPECT_EQ(robot.outgoing().echo, number(0xC, 5));
  EXPECT_EQ(robot.admit({number(0xC, 5), number(0xA, 1)}, 2),
            Verdict::kStale);  // before the silence
  EXPECT_EQ(robot.admit({number(0xC, 5), number(0xA, 2)}, 2), Verdict::kFresh);  // now A:3
  // The old run's packets, even new-numbered ones, are stale from now on.
  EXPECT_EQ(robot.admit({number(0xB, 7), number(0xA, 1)}, 4), Verdict::kStale);
  EXPECT_EQ(robot.admit({number(0xB, 7), 0}, 4), Verdict::kUnconfirmed);  // held, not acted on
  EXPECT_EQ(robot.outgoing().echo, number(0xC, 5));                       // and not answered
  EXPECT_EQ(robot.admit({number(0xC, 5), number(0xA, 3)}, 3), Verdict::kFresh);
}

// A review found this hole in the first version: a peer session whose
// packets were all blocked on the way (and recorded) was taken for a restart
// when replayed later. Every silence and every switch gives this end a new
// challenge, so nothing recorded before them can be replayed after them.
TEST(Session, ABlockedAndRecordedSessionCannotBeReplayedLater) {
  Session planner = counting_session(0x1);
  EXPECT_EQ(planner.admit({number(1, 1), 0}, 1), Verdict::kUnconfirmed);
  EXPECT_EQ(planner.admit({number(1, 1), number(0x1, 0xF0)}, 2), Verdict::kFresh);  // now 1:1
  EXPECT_EQ(planner.admit({number(1, 1), number(0x1, 1)}, 3), Verdict::kFresh);
  // The robot restarts as run 2, which hears the planner (1:1) but whose
  // packets are blocked and recorded; then run 1 goes silent (1:2).
  const SessionWords recorded{number(2, 1), number(0x1, 1)};
  planner.peer_silent();
  EXPECT_EQ(planner.admit(recorded, 5), Verdict::kStale);  // replayed right after the silence
  // Run 3 (a second restart) is answered and switched to (1:3).
  EXPECT_EQ(planner.admit({number(3, 1), 0}, 1), Verdict::kUnconfirmed);
  EXPECT_EQ(planner.admit({number(3, 1), number(0x1, 2)}, 2), Verdict::kFresh);
  EXPECT_EQ(planner.admit({number(3, 1), number(0x1, 3)}, 3), Verdict::kFresh);
  EXPECT_EQ(planner.admit(recorded, 6), Verdict::kStale);
  EXPECT_EQ(planner.admit({number(3, 1), number(0x1, 3)}, 4), Verdict::kFresh);
  // A live session's place goes only to a session that was answered.
  EXPECT_EQ(planner.admit({number(4, 1), number(0x1, 3)}, 1), Verdict::kStale);
}

// Also found by the review: a recorded packet must not change whom this end
// answers while a session is live (a cheap way to make the live peer refuse
// this end's packets).
TEST(Session, ARecordedPacketDoesNotTakeTheEchoFromALiveSession) {
  Session planner = counting_session(0x5);
  EXPECT_EQ(planner.admit({number(7, 1), 0}, 1), Verdict::kUnconfirmed);
  EXPECT_EQ(planner.admit({number(7, 1), number(0x5, 0xF0)}, 2), Verdict::kFresh);
  EXPECT_EQ(planner.admit({number(9, 1), 0}, 1), Verdict::kUnconfirmed);  // an earlier run's
  EXPECT_EQ(planner.admit({number(9, 1), number(0x5, 0xF0)}, 1), Verdict::kStale);
  EXPECT_EQ(planner.admit({number(7, 1), number(0x5, 0xF0)}, 2), Verdict::kReplayed);
  EXPECT_EQ(planner.outgoing().echo, number(7, 1));
}

// Property: with random interleavings of a live session, replays of it,
// replays of an earlier run and of an ended session, only the live
// session's new packets are ever fresh, and each sequence number once.
TEST(Session, OnlyNewPacketsOfTheLiveSessionAreFreshUnderRandomReplays) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    Session end = counting_session(0x7);
    ASSERT_EQ(end.admit({number(20, 1), 0}, 1), Verdict::kUnconfirmed);
    ASSERT_EQ(end.admit({number(20, 1), number(0x7, 0xF0)}, 2), Verdict::kFresh);  // now 7:1
    end.peer_silent();                                                             // 7:2
    ASSERT_EQ(end.admit({number(30, 1), 0}, 1), Verdict::kUnconfirmed);
    ASSERT_EQ(end.admit({number(30, 1), number(0x7, 2)}, 2), Verdict::kFresh);  // now 7:3
    std::uint32_t next = 3;
    std::vector<std::uint32_t> fresh{2};
    for (int k = 0; k < 200; ++k) {
      const double u = rng.uniform(0.0, 1.0);
      if (u < 0.4) {
        if (end.admit({number(30, 1), number(0x7, 3)}, next) == Verdict::kFresh)
          fresh.push_back(next);
        ++next;
      } else if (u < 0.6 && next > 1) {
        const auto old = static_cast<std::uint32_t>(1 + rng.uniform_index(next - 1));
        ASSERT_NE(end.admit({number(30, 1), number(0x7, 3)}, old), Verdict::kFresh);
      } else if (u < 0.8) {
        ASSERT_EQ(end.admit({number(30, 1), number(0x6, 1)}, next + 1000), Verdict::kStale);
      } else {
        ASSERT_NE(end.admit({number(20, 1), number(0x7, 1)}, next + 1000), Verdict::kFresh);
      }
    }
    for (std::size_t i = 0; i < fresh.size(); ++i) ASSERT_EQ(fresh[i], i + 2);
    ASSERT_EQ(fresh.size(), next - 2);
    ASSERT_EQ(end.outgoing().echo, number(30, 1));
  }
}

}  // namespace
}  // namespace clfnav::link
