#include "hardware/joint_controller/protocol.h"

#include <cstring>
#include <limits>
#include <random>
#include <string_view>

#include <gtest/gtest.h>

namespace rehearse::hardware {
namespace {

JointCommandMessage SampleCommand(size_t n, bool gains) {
  JointCommandMessage m;
  m.sequence = 0xDEADBEEF;
  m.timestamp_us = 0x0123456789ABCDEFull;
  for (size_t j = 0; j < n; ++j) {
    m.position.push_back(0.25 * static_cast<double>(j) - 1.0);
    m.velocity.push_back(-0.5 * static_cast<double>(j));
    m.effort.push_back(1.5);
    if (gains) {
      m.kp.push_back(100.0 + static_cast<double>(j));
      m.kd.push_back(2.0);
    }
  }
  return m;
}

JointStateMessage SampleState(size_t n) {
  JointStateMessage m;
  m.sequence = 7;
  m.timestamp_us = 123456;
  m.ack_sequence = 6;
  m.echo_timestamp_us = 654321;
  m.fault_flags = joint_protocol::kFaultHostTimeout;
  for (size_t j = 0; j < n; ++j) {
    m.position.push_back(0.125 * static_cast<double>(j));
    m.velocity.push_back(0.5);
    m.effort.push_back(-3.0);
  }
  return m;
}

TEST(Crc32Test, CheckValue) {
  const std::string_view check = "123456789";
  EXPECT_EQ(Crc32({reinterpret_cast<const uint8_t*>(check.data()), check.size()}), 0xCBF43926u);
  EXPECT_EQ(Crc32({}), 0u);
}

TEST(JointProtocolTest, CommandRoundTripWithAndWithoutGains) {
  for (bool gains : {false, true}) {
    const JointCommandMessage sent = SampleCommand(58, gains);
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(EncodeCommand(sent, &bytes));
    EXPECT_EQ(bytes.size(), CommandSize(58, gains));
    JointMessageType type{};
    ASSERT_EQ(PeekMessage(bytes, &type), DecodeStatus::kOk);
    EXPECT_EQ(type, JointMessageType::kCommand);
    JointCommandMessage got;
    ASSERT_EQ(DecodeCommand(bytes, &got), DecodeStatus::kOk);
    EXPECT_EQ(got.sequence, sent.sequence);
    EXPECT_EQ(got.timestamp_us, sent.timestamp_us);
    EXPECT_EQ(got.position, sent.position);  // these values are exact in float32
    EXPECT_EQ(got.velocity, sent.velocity);
    EXPECT_EQ(got.effort, sent.effort);
    EXPECT_EQ(got.kp, sent.kp);
    EXPECT_EQ(got.kd, sent.kd);
  }
}

TEST(JointProtocolTest, StateAndHeartbeatRoundTrip) {
  const JointStateMessage sent = SampleState(5);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(EncodeState(sent, &bytes));
  EXPECT_EQ(bytes.size(), StateSize(5));
  JointStateMessage got;
  ASSERT_EQ(DecodeState(bytes, &got), DecodeStatus::kOk);
  EXPECT_EQ(got.sequence, 7u);
  EXPECT_EQ(got.ack_sequence, 6u);
  EXPECT_EQ(got.echo_timestamp_us, 654321u);
  EXPECT_EQ(got.fault_flags, joint_protocol::kFaultHostTimeout);
  EXPECT_EQ(got.position, sent.position);
  EXPECT_EQ(got.effort, sent.effort);
  // A state is not a command.
  JointCommandMessage command;
  EXPECT_EQ(DecodeCommand(bytes, &command), DecodeStatus::kWrongType);

  std::vector<uint8_t> hb;
  ASSERT_TRUE(EncodeHeartbeat({42, 99, 58}, &hb));
  EXPECT_EQ(hb.size(), HeartbeatSize());
  JointHeartbeatMessage heartbeat;
  ASSERT_EQ(DecodeHeartbeat(hb, &heartbeat), DecodeStatus::kOk);
  EXPECT_EQ(heartbeat.sequence, 42u);
  EXPECT_EQ(heartbeat.timestamp_us, 99u);
  EXPECT_EQ(heartbeat.num_joints, 58);
}

TEST(JointProtocolTest, HeaderLayoutIsLittleEndian) {
  std::vector<uint8_t> hb;
  ASSERT_TRUE(EncodeHeartbeat({0x01020304, 0x0A0B0C0D0E0F1011ull, 3}, &hb));
  const std::vector<uint8_t> header(hb.begin(), hb.begin() + 20);
  const std::vector<uint8_t> expected = {'R',  'J',  1,    3,    3,    0,    0,
                                         0,    0x04, 0x03, 0x02, 0x01, 0x11, 0x10,
                                         0x0F, 0x0E, 0x0D, 0x0C, 0x0B, 0x0A};
  EXPECT_EQ(header, expected);
}

TEST(JointProtocolTest, EncoderRefusesInconsistentSizes) {
  JointCommandMessage m = SampleCommand(3, true);
  m.kd.pop_back();
  std::vector<uint8_t> bytes;
  EXPECT_FALSE(EncodeCommand(m, &bytes));
  m = SampleCommand(3, false);
  m.effort.push_back(0.0);
  EXPECT_FALSE(EncodeCommand(m, &bytes));
  EXPECT_FALSE(EncodeCommand(SampleCommand(joint_protocol::kMaxJoints + 1, false), &bytes));
}

TEST(JointProtocolTest, EveryCorruptedByteIsRefused) {
  std::vector<uint8_t> good;
  ASSERT_TRUE(EncodeCommand(SampleCommand(4, true), &good));
  for (size_t i = 0; i < good.size(); ++i) {
    for (int flip : {0x01, 0x80, 0xFF}) {
      std::vector<uint8_t> bad = good;
      bad[i] = static_cast<uint8_t>(bad[i] ^ flip);
      JointCommandMessage m;
      EXPECT_NE(DecodeCommand(bad, &m), DecodeStatus::kOk) << "byte " << i;
    }
  }
  // Truncated and extended datagrams.
  for (size_t n = 0; n < good.size(); ++n) {
    JointCommandMessage m;
    EXPECT_NE(DecodeCommand(std::span(good).first(n), &m), DecodeStatus::kOk);
  }
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  JointCommandMessage m;
  EXPECT_EQ(DecodeCommand(longer, &m), DecodeStatus::kBadLength);
}

TEST(JointProtocolTest, RefusesNonFiniteValuesWithAValidCrc) {
  JointCommandMessage m = SampleCommand(2, false);
  m.position[1] = std::numeric_limits<double>::quiet_NaN();
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(EncodeCommand(m, &bytes));
  JointCommandMessage got;
  EXPECT_EQ(DecodeCommand(bytes, &got), DecodeStatus::kNonFinite);
  JointStateMessage s = SampleState(2);
  s.velocity[0] = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(EncodeState(s, &bytes));
  JointStateMessage state;
  EXPECT_EQ(DecodeState(bytes, &state), DecodeStatus::kNonFinite);
}

TEST(JointProtocolTest, RefusesOtherVersionsAndTypes) {
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(EncodeHeartbeat({1, 2, 3}, &bytes));
  JointMessageType type{};
  std::vector<uint8_t> v2 = bytes;
  v2[2] = 2;
  EXPECT_EQ(PeekMessage(v2, &type), DecodeStatus::kBadVersion);
  std::vector<uint8_t> t9 = bytes;
  t9[3] = 9;
  EXPECT_EQ(PeekMessage(t9, &type), DecodeStatus::kBadType);
  std::vector<uint8_t> magic = bytes;
  magic[0] = 'X';
  EXPECT_EQ(PeekMessage(magic, &type), DecodeStatus::kBadMagic);
  std::vector<uint8_t> many = bytes;
  many[4] = 0xFF;
  many[5] = 0xFF;
  EXPECT_EQ(PeekMessage(many, &type), DecodeStatus::kTooManyJoints);
}

// Random bytes and randomly mutated valid datagrams: the decoders never read out of bounds
// (the sanitizer build checks that) and never accept a mutated datagram.
TEST(JointProtocolTest, FuzzRandomBytesNeverCrash) {
  std::mt19937_64 rng(20261213);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<size_t> length(0, 2000);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> data(length(rng));
    for (uint8_t& b : data) b = static_cast<uint8_t>(byte(rng));
    if (i % 2 == 0 && data.size() >= 4) {  // plausible headers reach deeper into the decoder
      data[0] = 'R';
      data[1] = 'J';
      data[2] = 1;
      data[3] = static_cast<uint8_t>(1 + i % 3);
    }
    JointCommandMessage c;
    JointStateMessage s;
    JointHeartbeatMessage h;
    JointMessageType type{};
    accepted += DecodeCommand(data, &c) == DecodeStatus::kOk;
    accepted += DecodeState(data, &s) == DecodeStatus::kOk;
    accepted += DecodeHeartbeat(data, &h) == DecodeStatus::kOk;
    (void)PeekMessage(data, &type);
  }
  EXPECT_EQ(accepted, 0);

  std::vector<uint8_t> good;
  ASSERT_TRUE(EncodeState(SampleState(10), &good));
  std::uniform_int_distribution<size_t> where(0, good.size() - 1);
  int mutated_accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> data = good;
    const int flips = 1 + i % 4;
    bool changed = false;
    for (int f = 0; f < flips; ++f) {
      const size_t at = where(rng);
      const auto value = static_cast<uint8_t>(byte(rng));
      changed = changed || value != data[at];
      data[at] = value;
    }
    if (i % 7 == 0) data.resize(where(rng));
    if (!changed && data.size() == good.size()) continue;
    JointStateMessage s;
    mutated_accepted += DecodeState(data, &s) == DecodeStatus::kOk;
  }
  EXPECT_EQ(mutated_accepted, 0);
}

}  // namespace
}  // namespace rehearse::hardware
