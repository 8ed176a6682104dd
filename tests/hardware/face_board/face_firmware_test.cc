// The firmware core on the host: clamp, slew limit, watchdog ramp, ESTOP, CONFIG, TELEMETRY,
// PWM. Time is passed in, so every test is exact.
#include "hardware/face_board/firmware/face_firmware.h"

#include <vector>

#include <gtest/gtest.h>

namespace rehearse::hardware {
namespace {

struct Wire {
  face_parser parser;
  std::vector<face_telemetry> telemetry;
  std::vector<face_ack> acks;
};

void OnBoardFrame(void* ctx, const face_frame* frame) {
  Wire* wire = static_cast<Wire*>(ctx);
  if (frame->type == FACE_MSG_TELEMETRY) {
    face_telemetry t;
    ASSERT_EQ(face_unpack_telemetry(frame->payload, frame->length, &t), 0);
    wire->telemetry.push_back(t);
  } else if (frame->type == FACE_MSG_ACK) {
    face_ack a;
    ASSERT_EQ(face_unpack_ack(frame->payload, frame->length, &a), 0);
    wire->acks.push_back(a);
  }
}

void BoardWrite(void* ctx, const uint8_t* data, size_t n) {
  Wire* wire = static_cast<Wire*>(ctx);
  face_parser_feed(&wire->parser, data, n, OnBoardFrame, wire);
}

class FaceFirmwareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    face_parser_init(&wire_.parser);
    settings_ = {300, 20, 3};
    servos_[0] = {-10000, 10000, 0, 1000, 2000, 1000, 1, 0};  // 1 rad/s
    servos_[1] = {-5000, 5000, 1000, 800, 2200, 0, -1, 0};    // no slew limit, mirrored
    servos_[2] = {0, 20000, 5000, 500, 2500, 5000, 1, 0};     // 5 rad/s
    ASSERT_EQ(face_fw_init(&fw_, &settings_, servos_, BoardWrite, &wire_, 1000), 0);
  }

  void Send(uint8_t type, const uint8_t* payload, size_t length, uint32_t now_ms) {
    uint8_t frame[FACE_MAX_FRAME];
    const size_t n = face_encode(type, seq_++, payload, length, frame, sizeof(frame));
    ASSERT_GT(n, 0u);
    face_fw_receive(&fw_, frame, n, now_ms);
  }
  void SendTargets(std::vector<int16_t> targets, uint32_t now_ms) {
    face_set_targets msg{};
    msg.count = static_cast<uint8_t>(targets.size());
    for (size_t i = 0; i < targets.size(); ++i) msg.targets[i] = targets[i];
    uint8_t payload[FACE_MAX_PAYLOAD];
    Send(FACE_MSG_SET_TARGETS, payload, face_pack_set_targets(&msg, payload), now_ms);
  }
  void SendEstop(uint8_t action, uint32_t now_ms) {
    uint8_t payload[FACE_MAX_PAYLOAD];
    Send(FACE_MSG_ESTOP, payload, face_pack_estop(action, payload), now_ms);
  }
  void SendConfig(const face_config& config, uint32_t now_ms) {
    uint8_t payload[FACE_MAX_PAYLOAD];
    Send(FACE_MSG_CONFIG, payload, face_pack_config(&config, payload), now_ms);
  }
  // Ticks every millisecond from `from` to `to` inclusive.
  void Run(uint32_t from, uint32_t to) {
    for (uint32_t t = from; t <= to; ++t) face_fw_tick(&fw_, t);
  }
  // The same with a HEARTBEAT every 100 ms, as a host that holds its pose sends.
  void RunFed(uint32_t from, uint32_t to) {
    for (uint32_t t = from; t <= to; ++t) {
      if (t % 100 == 0) Send(FACE_MSG_HEARTBEAT, nullptr, 0, t);
      face_fw_tick(&fw_, t);
    }
  }

  Wire wire_;
  face_firmware fw_;
  face_board_settings settings_;
  face_servo_config servos_[FACE_MAX_SERVOS] = {};
  uint16_t seq_ = 0;
};

TEST_F(FaceFirmwareTest, StartsAtNeutralWithPulsesFromTheTable) {
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_IDLE);
  EXPECT_EQ(face_fw_position(&fw_, 0), 0);
  EXPECT_EQ(face_fw_position(&fw_, 1), 1000);
  EXPECT_EQ(face_fw_pwm_us(&fw_, 0), 1500);
  // Mirrored: 1000 counts of [-5000, 5000] is 60 % of the way from the upper pulse (800) to the
  // lower one (2200): 2200 + 0.6 * (800 - 2200) = 1360.
  EXPECT_EQ(face_fw_pwm_us(&fw_, 1), 1360);
  EXPECT_EQ(face_fw_pwm_us(&fw_, 2), 1000);
  EXPECT_EQ(face_fw_pwm_us(&fw_, 3), 0);  // not in use
}

TEST_F(FaceFirmwareTest, RefusesAnInvalidCompiledInTable) {
  face_firmware fw;
  servos_[2].neutral = -1;
  EXPECT_EQ(face_fw_init(&fw, &settings_, servos_, nullptr, nullptr, 0), -1);
  servos_[2].neutral = 0;
  face_board_settings bad = {5, 20, 3};
  EXPECT_EQ(face_fw_init(&fw, &bad, servos_, nullptr, nullptr, 0), -1);
}

TEST(FacePulse, IsLinearBetweenTheEndsAndClampedOutsideThem) {
  const face_servo_config s{-1000, 3000, 0, 1000, 2000, 0, 1, 0};
  EXPECT_EQ(face_fw_pulse_for(&s, -1000), 1000);
  EXPECT_EQ(face_fw_pulse_for(&s, 3000), 2000);
  EXPECT_EQ(face_fw_pulse_for(&s, 1000), 1500);
  EXPECT_EQ(face_fw_pulse_for(&s, 100000), 2000);
  EXPECT_EQ(face_fw_pulse_for(&s, -100000), 1000);
  face_servo_config mirrored = s;
  mirrored.direction = -1;
  EXPECT_EQ(face_fw_pulse_for(&mirrored, -1000), 2000);
  EXPECT_EQ(face_fw_pulse_for(&mirrored, 3000), 1000);
}

TEST_F(FaceFirmwareTest, ClampsTargetsToTheLimitsAndReportsIt) {
  SendTargets({30000, -30000, 100}, 1000);
  Run(1001, 1100);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  EXPECT_EQ(fw_.target[0], 10000);
  EXPECT_EQ(fw_.target[1], -5000);
  EXPECT_EQ(face_fw_position(&fw_, 1), -5000);  // no slew limit: there at once
  EXPECT_EQ(face_fw_pwm_us(&fw_, 1), 2200);
  ASSERT_FALSE(wire_.telemetry.empty());
  EXPECT_TRUE(wire_.telemetry.front().faults & FACE_FAULT_CLAMPED);
  // The event is reported once, then cleared.
  EXPECT_FALSE(wire_.telemetry.back().faults & FACE_FAULT_CLAMPED);
}

TEST_F(FaceFirmwareTest, SlewLimitsEveryServoAtItsOwnRate) {
  SendTargets({10000, 0, 20000}, 1000);
  RunFed(1001, 1300);
  // 5 rad/s for servo 2: 15000 counts to go take 0.3 s.
  EXPECT_EQ(face_fw_position(&fw_, 2), 20000);
  RunFed(1301, 1500);
  // 1 rad/s = 10000 counts/s for servo 0: after 0.5 s it is half way.
  EXPECT_EQ(face_fw_position(&fw_, 0), 5000);
  RunFed(1501, 1999);
  EXPECT_EQ(face_fw_position(&fw_, 0), 9990);
  RunFed(2000, 2200);
  EXPECT_EQ(face_fw_position(&fw_, 0), 10000);
}

TEST_F(FaceFirmwareTest, ALongStallDoesNotJump) {
  SendTargets({10000, 0, 5000}, 1000);
  face_fw_tick(&fw_, 1000);
  SendTargets({10000, 0, 5000}, 1250);
  face_fw_tick(&fw_, 1250);  // one step of 250 ms: integrated as at most 50 ms
  EXPECT_EQ(face_fw_position(&fw_, 0), 500);
}

TEST_F(FaceFirmwareTest, SilentHostRampsToNeutralAfterTheWatchdogTimeout) {
  SendTargets({5000, -4000, 15000}, 1000);
  Run(1001, 1300);
  EXPECT_EQ(face_fw_position(&fw_, 2), 15000);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);  // 300 ms of silence is still allowed
  face_fw_tick(&fw_, 1301);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_WATCHDOG);
  Run(1302, 1900);
  for (unsigned i = 0; i < 3; ++i) EXPECT_EQ(face_fw_position(&fw_, i), servos_[i].neutral);
  const face_telemetry& t = wire_.telemetry.back();
  EXPECT_EQ(t.mode, FACE_MODE_WATCHDOG);
  EXPECT_TRUE(t.faults & FACE_FAULT_WATCHDOG);
  EXPECT_EQ(t.watchdog_trips, 1);
  // Heartbeats alone do not resume motion; fresh targets do.
  Send(FACE_MSG_HEARTBEAT, nullptr, 0, 1900);
  Run(1901, 1950);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_WATCHDOG);
  SendTargets({0, 0, 6000}, 1950);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
}

// Regression: the board's own loop stalls for 400 ms (a blocked main loop, an emulator thread
// that is not scheduled) while the host keeps streaming; its frames wait in the UART buffer.
// The first tick after the stall used to compare the stale "last frame" time with the new
// clock and trip the watchdog before those frames were read.
TEST_F(FaceFirmwareTest, AStalledBoardLoopDoesNotTakeItsOwnStallForHostSilence) {
  for (uint32_t t = 1000; t <= 2000; ++t) {
    if (t % 20 == 0) SendTargets({5000, 0, 5000}, t);
    face_fw_tick(&fw_, t);
  }
  ASSERT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  face_fw_tick(&fw_, 2400);  // the loop is back; the frames of 2020 .. 2400 are still unread
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  for (uint32_t t = 2020; t <= 2400; t += 20) SendTargets({5000, 0, 5000}, 2400);
  for (uint32_t t = 2401; t <= 2800; ++t) {
    if (t % 20 == 0) SendTargets({5000, 0, 5000}, t);
    face_fw_tick(&fw_, t);
  }
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  EXPECT_EQ(fw_.watchdog_trips, 0);
  EXPECT_EQ(face_fw_position(&fw_, 0), 5000);
}

// The stall does not hide a host that really went silent: the tick after the stalled one
// judges with the whole elapsed time, and so do two stalled ticks in a row.
TEST_F(FaceFirmwareTest, AHostSilentThroughABoardStallStillTripsTheWatchdog) {
  SendTargets({5000, 0, 5000}, 1000);
  face_fw_tick(&fw_, 1000);
  face_fw_tick(&fw_, 1400);  // stalled: not judged
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  face_fw_tick(&fw_, 1401);  // nothing arrived: 401 ms of silence
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_WATCHDOG);
  EXPECT_EQ(fw_.watchdog_trips, 1);

  SendTargets({5000, 0, 5000}, 2000);
  face_fw_tick(&fw_, 2000);
  ASSERT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  face_fw_tick(&fw_, 2400);  // stalled
  face_fw_tick(&fw_, 2800);  // stalled again: judged this time
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_WATCHDOG);
  EXPECT_EQ(fw_.watchdog_trips, 2);
}

// Regression: a frame stamped by the UART interrupt one millisecond after the main loop read
// the clock for its tick made `now - last_frame` wrap to 2^32 - 1 and tripped the watchdog.
TEST_F(FaceFirmwareTest, AFrameStampedAfterTheTickClockIsNoSilence) {
  SendTargets({5000, 0, 5000}, 1000);
  for (uint32_t t = 1000; t <= 1100; ++t) {
    SendTargets({5000, 0, 5000}, t + 1);  // received "after" the tick below read its clock
    face_fw_tick(&fw_, t);
  }
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  EXPECT_EQ(fw_.watchdog_trips, 0);
  EXPECT_EQ(wire_.telemetry.back().faults & FACE_FAULT_FRAMING, 0);
}

// Regression: half a frame, then the board's loop stalls for 30 ms before it reads the rest;
// the tick after the stall used to expire the half frame (20-ms inter-byte timeout) and lose it.
TEST_F(FaceFirmwareTest, AFrameSplitByABoardStallIsNotExpired) {
  face_set_targets msg{};
  msg.count = 3;
  msg.targets[0] = 4000;
  uint8_t payload[FACE_MAX_PAYLOAD];
  uint8_t frame[FACE_MAX_FRAME];
  const size_t n = face_encode(FACE_MSG_SET_TARGETS, seq_++, payload,
                               face_pack_set_targets(&msg, payload), frame, sizeof(frame));
  face_fw_tick(&fw_, 1000);
  face_fw_receive(&fw_, frame, 5, 1000);
  face_fw_tick(&fw_, 1060);  // stalled: the rest is still in the UART buffer
  face_fw_receive(&fw_, frame + 5, n - 5, 1060);
  face_fw_tick(&fw_, 1061);
  EXPECT_EQ(fw_.parser.stats.frames, 1u);
  EXPECT_EQ(fw_.parser.stats.resyncs, 0u);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  // A real 20-ms gap between bytes, with the loop ticking, still gives the frame up.
  face_fw_receive(&fw_, frame, 5, 1100);
  for (uint32_t t = 1101; t <= 1125; ++t) face_fw_tick(&fw_, t);
  EXPECT_EQ(fw_.parser.n, 0u);
  EXPECT_EQ(fw_.parser.stats.resyncs, 1u);
}

TEST_F(FaceFirmwareTest, HeartbeatsKeepTheWatchdogFed) {
  SendTargets({5000, 0, 5000}, 1000);
  for (uint32_t t = 1001; t <= 3000; ++t) {
    if (t % 200 == 0) Send(FACE_MSG_HEARTBEAT, nullptr, 0, t);
    face_fw_tick(&fw_, t);
  }
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  EXPECT_EQ(face_fw_position(&fw_, 0), 5000);
}

TEST_F(FaceFirmwareTest, EstopHoldsIgnoresTargetsAndIsAcknowledged) {
  SendTargets({10000, 0, 5000}, 1000);
  Run(1001, 1200);
  const int16_t held = face_fw_position(&fw_, 0);
  EXPECT_EQ(held, 2000);
  SendEstop(FACE_ESTOP_HOLD, 1200);
  ASSERT_EQ(wire_.acks.size(), 1u);
  EXPECT_EQ(wire_.acks[0].acked_type, FACE_MSG_ESTOP);
  EXPECT_EQ(wire_.acks[0].acked_seq, seq_ - 1);
  EXPECT_EQ(wire_.acks[0].status, FACE_ACK_OK);
  SendTargets({-10000, 0, 5000}, 1210);
  Run(1201, 2000);  // no watchdog ramp either: the stop holds
  EXPECT_EQ(face_fw_position(&fw_, 0), held);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_ESTOP_HOLD);
  EXPECT_TRUE(wire_.telemetry.back().faults & FACE_FAULT_ESTOP);
  SendEstop(FACE_ESTOP_LIMP, 2000);
  face_fw_tick(&fw_, 2001);
  EXPECT_EQ(face_fw_pwm_us(&fw_, 0), 0);
  SendEstop(FACE_ESTOP_RELEASE, 2002);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_IDLE);
  face_fw_tick(&fw_, 2003);
  EXPECT_EQ(face_fw_position(&fw_, 0), held);  // released where it stopped
  EXPECT_EQ(wire_.acks.size(), 3u);
}

TEST_F(FaceFirmwareTest, AReleaseOutsideAStopDoesNotCutAWatchdogRampShort) {
  SendTargets({5000, 0, 5000}, 1000);
  Run(1001, 1350);
  ASSERT_EQ(face_fw_mode(&fw_), FACE_MODE_WATCHDOG);
  SendEstop(FACE_ESTOP_RELEASE, 1350);
  EXPECT_EQ(wire_.acks.back().status, FACE_ACK_OK);
  Run(1351, 2000);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_WATCHDOG);
  EXPECT_EQ(face_fw_position(&fw_, 0), 0);
}

TEST_F(FaceFirmwareTest, ConfigIsAppliedValidatedAndAcknowledged) {
  face_config config{};
  config.item = 0;
  config.servo = {-2000, 2000, 500, 1100, 1900, 0, 1, 0};
  SendConfig(config, 1000);
  ASSERT_EQ(wire_.acks.size(), 1u);
  EXPECT_EQ(wire_.acks[0].status, FACE_ACK_OK);
  SendTargets({9000, 0, 5000}, 1001);
  face_fw_tick(&fw_, 1002);
  EXPECT_EQ(face_fw_position(&fw_, 0), 2000);
  EXPECT_EQ(face_fw_pwm_us(&fw_, 0), 1900);

  config.servo.lower = 3000;  // lower above upper
  SendConfig(config, 1003);
  EXPECT_EQ(wire_.acks.back().status, FACE_ACK_BAD_VALUE);
  EXPECT_EQ(fw_.servos[0].lower, -2000);

  face_config board{};
  board.item = FACE_CONFIG_BOARD;
  board.board = {100, 10, 2};
  SendConfig(board, 1004);
  EXPECT_EQ(wire_.acks.back().status, FACE_ACK_OK);
  Run(1005, 1104);
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_RUNNING);
  face_fw_tick(&fw_, 1105);  // the shorter watchdog applies
  EXPECT_EQ(face_fw_mode(&fw_), FACE_MODE_WATCHDOG);
  EXPECT_EQ(wire_.telemetry.back().servo_count, 2);
  EXPECT_FALSE(wire_.telemetry.back().faults & FACE_FAULT_DEFAULT_CONFIG);

  const uint8_t short_payload[2] = {0, 1};
  Send(FACE_MSG_CONFIG, short_payload, sizeof(short_payload), 1106);
  EXPECT_EQ(wire_.acks.back().status, FACE_ACK_BAD_LENGTH);
}

TEST_F(FaceFirmwareTest, TelemetryCountsCrcErrorsLossesAndWrongCounts) {
  Send(FACE_MSG_HEARTBEAT, nullptr, 0, 999);
  uint8_t frame[FACE_MAX_FRAME];
  const size_t n = face_encode(FACE_MSG_HEARTBEAT, seq_++, nullptr, 0, frame, sizeof(frame));
  frame[n - 1] ^= 0xFF;
  face_fw_receive(&fw_, frame, n, 1000);
  seq_ += 3;  // three more frames lost on the wire
  Send(FACE_MSG_HEARTBEAT, nullptr, 0, 1001);
  SendTargets({0, 0}, 1002);  // wrong servo count
  face_fw_tick(&fw_, 1020);
  ASSERT_EQ(wire_.telemetry.size(), 1u);
  const face_telemetry& t = wire_.telemetry[0];
  EXPECT_EQ(t.crc_errors, 1);
  EXPECT_EQ(t.rx_frames, 3);
  EXPECT_EQ(t.framing_errors, 1);
  EXPECT_EQ(t.last_seq, seq_ - 1);
  EXPECT_EQ(t.lost_frames, 4);  // the board cannot tell the corrupted frame from a lost one
  EXPECT_TRUE(t.faults & FACE_FAULT_CRC);
  EXPECT_TRUE(t.faults & FACE_FAULT_LOST);
  EXPECT_TRUE(t.faults & FACE_FAULT_DEFAULT_CONFIG);
  EXPECT_EQ(t.uptime_ms, 20u);
  EXPECT_EQ(t.servo_count, 3);
  EXPECT_EQ(t.measured, 0);
}

TEST_F(FaceFirmwareTest, TelemetryComesAtItsPeriod) {
  Run(1001, 2000);
  EXPECT_EQ(wire_.telemetry.size(), 50u);
}

}  // namespace
}  // namespace rehearse::hardware
