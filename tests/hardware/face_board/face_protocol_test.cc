// The shared C codec: CRC, encoder, incremental parser (resync, bounds), payload layouts.
#include "hardware/face_board/firmware/face_protocol.h"

#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace rehearse::hardware {
namespace {

struct Received {
  uint8_t type;
  uint16_t seq;
  std::vector<uint8_t> payload;
};

void Collect(void* ctx, const face_frame* frame) {
  static_cast<std::vector<Received>*>(ctx)->push_back(
      {frame->type, frame->seq,
       std::vector<uint8_t>(frame->payload, frame->payload + frame->length)});
}

std::vector<uint8_t> Encode(uint8_t type, uint16_t seq, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out(FACE_MAX_FRAME);
  const size_t n = face_encode(type, seq, payload.data(), payload.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

std::vector<Received> Parse(face_parser& parser, const std::vector<uint8_t>& bytes) {
  std::vector<Received> frames;
  face_parser_feed(&parser, bytes.data(), bytes.size(), Collect, &frames);
  return frames;
}

TEST(FaceCrc, MatchesTheCcittFalseCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(face_crc16(reinterpret_cast<const uint8_t*>(check), 9), 0x29B1);
  EXPECT_EQ(face_crc16(nullptr, 0), 0xFFFF);
}

TEST(FaceEncode, LaysOutHeaderPayloadAndCrcLittleEndian) {
  const std::vector<uint8_t> frame = Encode(FACE_MSG_HEARTBEAT, 0x1234, {0xAB});
  ASSERT_EQ(frame.size(), 10u);
  EXPECT_EQ(frame[0], 0xA5);
  EXPECT_EQ(frame[1], 0x5A);
  EXPECT_EQ(frame[2], FACE_PROTOCOL_VERSION);
  EXPECT_EQ(frame[3], FACE_MSG_HEARTBEAT);
  EXPECT_EQ(frame[4], 0x34);
  EXPECT_EQ(frame[5], 0x12);
  EXPECT_EQ(frame[6], 1);
  EXPECT_EQ(frame[7], 0xAB);
  const uint16_t crc = face_crc16(frame.data() + 2, 6);
  EXPECT_EQ(frame[8], crc & 0xFF);
  EXPECT_EQ(frame[9], crc >> 8);
}

TEST(FaceEncode, MatchesTheExamplesInProtocolMd) {
  EXPECT_EQ(Encode(FACE_MSG_HEARTBEAT, 0x1234, {}),
            (std::vector<uint8_t>{0xA5, 0x5A, 0x01, 0x02, 0x34, 0x12, 0x00, 0x41, 0x2A}));
  uint8_t payload[FACE_MAX_PAYLOAD];
  const size_t n = face_pack_estop(FACE_ESTOP_HOLD, payload);
  EXPECT_EQ(Encode(FACE_MSG_ESTOP, 8, std::vector<uint8_t>(payload, payload + n)),
            (std::vector<uint8_t>{0xA5, 0x5A, 0x01, 0x03, 0x08, 0x00, 0x01, 0x01, 0xB1, 0x03}));
}

TEST(FaceEncode, RefusesOversizePayloadsAndSmallBuffers) {
  std::vector<uint8_t> payload(FACE_MAX_PAYLOAD + 1, 0);
  uint8_t out[FACE_MAX_FRAME + 8];
  EXPECT_EQ(face_encode(1, 0, payload.data(), payload.size(), out, sizeof(out)), 0u);
  EXPECT_EQ(face_encode(1, 0, payload.data(), 4, out, 12), 0u);
  EXPECT_EQ(face_encode(1, 0, payload.data(), 4, out, 13), 13u);
}

TEST(FaceParser, RoundTripsEveryLengthByteByByte) {
  face_parser parser;
  face_parser_init(&parser);
  for (size_t length = 0; length <= FACE_MAX_PAYLOAD; ++length) {
    std::vector<uint8_t> payload(length);
    for (size_t i = 0; i < length; ++i) payload[i] = static_cast<uint8_t>(i * 37 + length);
    const auto bytes = Encode(FACE_MSG_SET_TARGETS, static_cast<uint16_t>(length), payload);
    std::vector<Received> frames;
    for (uint8_t b : bytes) face_parser_push(&parser, b, Collect, &frames);
    ASSERT_EQ(frames.size(), 1u) << "length " << length;
    EXPECT_EQ(frames[0].seq, length);
    EXPECT_EQ(frames[0].payload, payload);
  }
  EXPECT_EQ(parser.stats.frames, FACE_MAX_PAYLOAD + 1);
  EXPECT_EQ(parser.stats.crc_errors, 0u);
  EXPECT_EQ(parser.stats.discarded_bytes, 0u);
}

TEST(FaceParser, SkipsGarbageBeforeAndBetweenFrames) {
  face_parser parser;
  face_parser_init(&parser);
  std::vector<uint8_t> bytes = {0x00, 0xA5, 0x13, 0x5A, 0xFF, 0xA5};
  const auto a = Encode(FACE_MSG_HEARTBEAT, 1, {});
  const auto b = Encode(FACE_MSG_HEARTBEAT, 2, {1, 2, 3});
  bytes.insert(bytes.end(), a.begin(), a.end());
  bytes.insert(bytes.end(), {0x5A, 0x5A});
  bytes.insert(bytes.end(), b.begin(), b.end());
  const auto frames = Parse(parser, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].seq, 1);
  EXPECT_EQ(frames[1].seq, 2);
  EXPECT_EQ(parser.stats.discarded_bytes, 8u);
}

TEST(FaceParser, RefusesBadCrcAndRecoversTheNextFrame) {
  face_parser parser;
  face_parser_init(&parser);
  auto bad = Encode(FACE_MSG_SET_TARGETS, 7, {1, 2, 3, 4});
  bad[8] ^= 0x10;
  const auto good = Encode(FACE_MSG_SET_TARGETS, 8, {5, 6});
  std::vector<uint8_t> bytes = bad;
  bytes.insert(bytes.end(), good.begin(), good.end());
  const auto frames = Parse(parser, bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 8);
  EXPECT_EQ(parser.stats.crc_errors, 1u);
}

TEST(FaceParser, ACorruptedLengthDoesNotSwallowTheFramesAfterIt) {
  // The length byte of the first frame says 90: the parser buffers the next two frames as its
  // "payload", fails the CRC, and must still find both in what it buffered.
  face_parser parser;
  face_parser_init(&parser);
  auto bad = Encode(FACE_MSG_SET_TARGETS, 1, std::vector<uint8_t>(20, 0x11));
  bad[6] = 90;
  std::vector<uint8_t> bytes = bad;
  for (uint16_t seq = 2; seq <= 4; ++seq) {
    const auto good = Encode(FACE_MSG_SET_TARGETS, seq, std::vector<uint8_t>(30, 0x22));
    bytes.insert(bytes.end(), good.begin(), good.end());
  }
  const auto frames = Parse(parser, bytes);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].seq, 2);
  EXPECT_EQ(frames[2].seq, 4);
  EXPECT_EQ(parser.stats.crc_errors, 1u);
}

TEST(FaceParser, RefusesOtherVersionsAndOversizeLengths) {
  face_parser parser;
  face_parser_init(&parser);
  auto other_version = Encode(FACE_MSG_HEARTBEAT, 1, {});
  other_version[2] = 2;
  const std::vector<uint8_t> oversize = {
      0xA5, 0x5A, 0x01, 0x01, 0x00, 0x00, static_cast<uint8_t>(FACE_MAX_PAYLOAD + 1)};
  std::vector<uint8_t> bytes = other_version;
  bytes.insert(bytes.end(), oversize.begin(), oversize.end());
  const auto good = Encode(FACE_MSG_HEARTBEAT, 3, {});
  bytes.insert(bytes.end(), good.begin(), good.end());
  const auto frames = Parse(parser, bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 3);
  EXPECT_EQ(parser.stats.framing_errors, 2u);
}

TEST(FaceParser, ExpireGivesUpATruncatedFrame) {
  face_parser parser;
  face_parser_init(&parser);
  const auto frame = Encode(FACE_MSG_SET_TARGETS, 5, std::vector<uint8_t>(10, 1));
  std::vector<uint8_t> truncated(frame.begin(), frame.begin() + 8);
  EXPECT_TRUE(Parse(parser, truncated).empty());
  EXPECT_EQ(parser.n, 8);
  std::vector<Received> frames;
  face_parser_expire(&parser, Collect, &frames);
  EXPECT_EQ(parser.n, 0);
  EXPECT_EQ(Parse(parser, frame).size(), 1u);
  EXPECT_EQ(parser.stats.framing_errors, 0u);
}

TEST(FaceParser, SeededRandomBytesNeverCrashOrOverrunAndGoodFramesSurvive) {
  // Fuzz-style: random noise, random frames with random flips, and truncations. The parser
  // must stay within its buffer and accept only frames whose CRC holds.
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    face_parser parser;
    face_parser_init(&parser);
    std::vector<uint8_t> bytes;
    std::vector<uint16_t> clean_seqs;
    for (int item = 0; item < 300; ++item) {
      const int kind = static_cast<int>(rng() % 4);
      if (kind == 0) {
        for (int i = static_cast<int>(rng() % 50); i > 0; --i)
          bytes.push_back(static_cast<uint8_t>(rng()));
      } else {
        std::vector<uint8_t> payload(rng() % (FACE_MAX_PAYLOAD + 1));
        for (auto& b : payload) b = static_cast<uint8_t>(rng());
        const uint16_t seq = static_cast<uint16_t>(item);
        auto frame = Encode(FACE_MSG_SET_TARGETS, seq, payload);
        if (kind == 1) frame[rng() % frame.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
        if (kind == 2) clean_seqs.push_back(seq);
        if (kind == 3) frame.resize(rng() % frame.size());
        bytes.insert(bytes.end(), frame.begin(), frame.end());
      }
    }
    std::vector<Received> frames;
    for (uint8_t b : bytes) {
      face_parser_push(&parser, b, Collect, &frames);
      ASSERT_LT(parser.n, FACE_MAX_FRAME);
    }
    // End of the stream: the line goes quiet, and a truncated header that was still waiting
    // for its payload gives up what it buffered (a clean frame may sit in it).
    for (int i = 0; parser.n > 0 && i < 100; ++i) face_parser_expire(&parser, Collect, &frames);
    EXPECT_EQ(parser.n, 0);
    // Every clean frame arrives; a random frame of noise passing CRC-16 is possible in
    // principle, so extra frames are allowed only if they pass their own CRC (they did).
    size_t found = 0;
    for (const Received& r : frames) {
      if (found < clean_seqs.size() && r.seq == clean_seqs[found]) ++found;
    }
    EXPECT_EQ(found, clean_seqs.size()) << "seed " << seed;
  }
}

TEST(FacePayload, SetTargetsRoundTripAndRefusal) {
  face_set_targets msg{};
  msg.count = FACE_MAX_SERVOS;
  for (unsigned i = 0; i < FACE_MAX_SERVOS; ++i)
    msg.targets[i] = static_cast<int16_t>(-32768 + static_cast<int>(i) * 2731);
  uint8_t payload[FACE_MAX_PAYLOAD];
  const size_t n = face_pack_set_targets(&msg, payload);
  EXPECT_EQ(n, 51u);
  uint8_t frame[FACE_MAX_FRAME];
  EXPECT_EQ(face_encode(FACE_MSG_SET_TARGETS, 0, payload, n, frame, sizeof(frame)), 60u);
  face_set_targets back{};
  ASSERT_EQ(face_unpack_set_targets(payload, n, &back), 0);
  EXPECT_EQ(std::memcmp(&back, &msg, sizeof(msg)), 0);
  EXPECT_EQ(face_unpack_set_targets(payload, n - 1, &back), -1);
  payload[0] = 0;
  EXPECT_EQ(face_unpack_set_targets(payload, 1, &back), -1);
  payload[0] = FACE_MAX_SERVOS + 1;
  EXPECT_EQ(face_unpack_set_targets(payload, 1 + 2 * (FACE_MAX_SERVOS + 1), &back), -1);
}

TEST(FacePayload, ConfigTelemetryAckEstopRoundTrip) {
  uint8_t payload[FACE_MAX_PAYLOAD];
  face_config servo{};
  servo.item = 24;
  servo.servo = {-5000, 7000, 100, 900, 2100, 3000, -1, 0};
  size_t n = face_pack_config(&servo, payload);
  EXPECT_EQ(n, 15u);
  face_config back{};
  ASSERT_EQ(face_unpack_config(payload, n, &back), 0);
  EXPECT_EQ(back.servo.lower, -5000);
  EXPECT_EQ(back.servo.upper, 7000);
  EXPECT_EQ(back.servo.neutral, 100);
  EXPECT_EQ(back.servo.pwm_at_upper_us, 2100);
  EXPECT_EQ(back.servo.slew_limit, 3000);
  EXPECT_EQ(back.servo.direction, -1);
  EXPECT_EQ(face_unpack_config(payload, n - 1, &back), -1);
  payload[0] = FACE_MAX_SERVOS;
  EXPECT_EQ(face_unpack_config(payload, n, &back), -1);

  face_config board{};
  board.item = FACE_CONFIG_BOARD;
  board.board = {300, 20, 25};
  n = face_pack_config(&board, payload);
  ASSERT_EQ(face_unpack_config(payload, n, &back), 0);
  EXPECT_EQ(back.board.watchdog_ms, 300);
  EXPECT_EQ(back.board.telemetry_period_ms, 20);
  EXPECT_EQ(back.board.servo_count, 25);

  face_telemetry t{};
  t.last_seq = 65535;
  t.faults = FACE_FAULT_WATCHDOG | FACE_FAULT_CRC;
  t.mode = FACE_MODE_WATCHDOG;
  t.servo_count = 25;
  t.uptime_ms = 0xDEADBEEF;
  t.crc_errors = 9;
  t.lost_frames = 4;
  for (unsigned i = 0; i < 25; ++i) t.positions[i] = static_cast<int16_t>(i * 100 - 1200);
  n = face_pack_telemetry(&t, payload);
  EXPECT_EQ(n, 72u);
  face_telemetry t_back{};
  ASSERT_EQ(face_unpack_telemetry(payload, n, &t_back), 0);
  EXPECT_EQ(std::memcmp(&t, &t_back, sizeof(t)), 0);
  EXPECT_EQ(face_unpack_telemetry(payload, n + 1, &t_back), -1);

  face_ack ack{FACE_MSG_CONFIG, 513, FACE_ACK_BAD_VALUE};
  n = face_pack_ack(&ack, payload);
  face_ack ack_back{};
  ASSERT_EQ(face_unpack_ack(payload, n, &ack_back), 0);
  EXPECT_EQ(ack_back.acked_seq, 513);
  EXPECT_EQ(ack_back.status, FACE_ACK_BAD_VALUE);

  uint8_t action = 0;
  n = face_pack_estop(FACE_ESTOP_LIMP, payload);
  ASSERT_EQ(face_unpack_estop(payload, n, &action), 0);
  EXPECT_EQ(action, FACE_ESTOP_LIMP);
  payload[0] = 3;
  EXPECT_EQ(face_unpack_estop(payload, 1, &action), -1);
}

TEST(FacePayload, ValidatesServoRecordsAndBoardSettings) {
  face_servo_config ok{-1000, 1000, 0, 1000, 2000, 0, 1, 0};
  EXPECT_EQ(face_servo_config_valid(&ok), 0);
  face_servo_config bad = ok;
  bad.lower = 1000;
  EXPECT_EQ(face_servo_config_valid(&bad), -1);
  bad = ok;
  bad.neutral = 1001;
  EXPECT_EQ(face_servo_config_valid(&bad), -1);
  bad = ok;
  bad.direction = 0;
  EXPECT_EQ(face_servo_config_valid(&bad), -1);
  bad = ok;
  bad.pwm_at_upper_us = 3001;
  EXPECT_EQ(face_servo_config_valid(&bad), -1);
  face_board_settings board{300, 20, 25};
  EXPECT_EQ(face_board_settings_valid(&board), 0);
  board.watchdog_ms = 0;
  EXPECT_EQ(face_board_settings_valid(&board), -1);
  board = {300, 20, 26};
  EXPECT_EQ(face_board_settings_valid(&board), -1);
}

}  // namespace
}  // namespace rehearse::hardware
