// Host (FaceBoardClient on a termios port) ↔ the emulated face board (the firmware core behind a
// pseudo-terminal), end to end. Every test is bounded in time and stops its emulator.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hardware/emulators/face_board_emulator.h"
#include "hardware/face_board/face_board_client.h"
#include "hardware/serial/pseudo_terminal.h"

namespace rehearse::hardware {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Polls `client` until `done` holds or `timeout_ms` passes; returns whether it held.
bool PollUntil(FaceBoardClient& client, const std::function<bool()>& done, double timeout_ms) {
  const auto start = Clock::now();
  while (MsSince(start) < timeout_ms) {
    (void)client.Poll(2);
    if (done()) return true;
  }
  return done();
}

// Streams `q` at 100 Hz, polling between frames, until `done` holds or `timeout_ms` passes.
bool StreamUntil(FaceBoardClient& client, const std::vector<double>& q,
                 const std::function<bool()>& done, double timeout_ms) {
  const auto start = Clock::now();
  while (MsSince(start) < timeout_ms) {
    if (client.SendTargets(q) != FaceLinkStatus::kOk) return false;
    if (PollUntil(client, done, 10)) return true;
  }
  return done();
}

std::unique_ptr<FaceBoardClient> Connect(const FaceBoardEmulator& emulator,
                                         FaceClientOptions options = {}) {
  return std::make_unique<FaceBoardClient>(SerialPort::Open(emulator.pty_path()), options);
}

FaceBoardConfig DefaultConfig() {
  FaceBoardConfig config;
  config.servos = DefaultFaceServos();
  return config;
}

TEST(FaceLink, ConfigIsAcknowledgedAndApplied) {
  FaceBoardEmulator emulator;
  auto client = Connect(emulator);
  FaceBoardConfig config = DefaultConfig();
  config.watchdog_ms = 250;
  config.servos[3].lower = -0.5;
  config.servos[3].upper = 0.25;
  config.servos[3].neutral = 0.1;
  config.servos[3].direction = -1;
  config.servos[3].pwm_at_lower_us = 900;
  config.servos[3].slew_limit = 2.0;
  ASSERT_EQ(client->Configure(config), FaceLinkStatus::kOk);
  // 25 servos and the board settings; a retry (a late ACK on a loaded machine) adds one.
  EXPECT_GE(client->counters().acks_received, 26u);
  EXPECT_LE(client->counters().acks_received, 26u + client->counters().retries);
  const face_firmware fw = emulator.firmware();
  EXPECT_TRUE(fw.configured);
  EXPECT_EQ(fw.settings.watchdog_ms, 250);
  EXPECT_EQ(fw.servos[3].lower, -5000);
  EXPECT_EQ(fw.servos[3].upper, 2500);
  EXPECT_EQ(fw.servos[3].neutral, 1000);
  EXPECT_EQ(fw.servos[3].direction, -1);
  EXPECT_EQ(fw.servos[3].pwm_at_lower_us, 900);
  EXPECT_EQ(fw.servos[3].slew_limit, 2000);
  // A table that does not fit the wire format is refused before anything is sent.
  config.servos[0].upper = 4.0;
  const uint64_t sent = client->counters().frames_sent;
  EXPECT_THROW((void)client->Configure(config), std::invalid_argument);
  EXPECT_EQ(client->counters().frames_sent, sent);
}

TEST(FaceLink, NoBoardMeansNoAckAfterTheRetriesAndStaleTelemetry) {
  PseudoTerminal silent;  // a port with nothing behind it
  FaceClientOptions options;
  options.ack_timeout_ms = 20;
  FaceBoardClient client(SerialPort::Open(silent.slave_path()), options);
  const auto start = Clock::now();
  EXPECT_EQ(client.Configure(DefaultConfig()), FaceLinkStatus::kNoAck);
  EXPECT_EQ(client.counters().retries, 3u);
  EXPECT_EQ(client.counters().frames_sent, 4u);
  EXPECT_LT(MsSince(start), 500.0);
  EXPECT_EQ(client.EStop(), FaceLinkStatus::kNoAck);
  EXPECT_EQ(client.Poll(1), FaceLinkStatus::kStale);  // 160 ms without telemetry
  EXPECT_EQ(client.counters().telemetry_timeouts, 1u);
}

TEST(FaceLink, RefusesTargetsItCannotSendFaithfully) {
  FaceBoardEmulator emulator;
  auto client = Connect(emulator);
  EXPECT_EQ(client->SendTargets(std::vector<double>(25, 0.0)), FaceLinkStatus::kBadArgument);
  ASSERT_EQ(client->Configure(DefaultConfig()), FaceLinkStatus::kOk);
  const uint64_t sent = client->counters().frames_sent;
  EXPECT_EQ(client->SendTargets(std::vector<double>(24, 0.0)), FaceLinkStatus::kBadArgument);
  std::vector<double> q(25, 0.0);
  q[7] = std::nan("");
  EXPECT_EQ(client->SendTargets(q), FaceLinkStatus::kBadArgument);
  q[7] = INFINITY;
  EXPECT_EQ(client->SendTargets(q), FaceLinkStatus::kBadArgument);
  EXPECT_EQ(client->SendTargetCounts({}), FaceLinkStatus::kBadArgument);
  EXPECT_EQ(client->counters().frames_sent, sent);
  q[7] = 0.1;
  EXPECT_EQ(client->SendTargets(q), FaceLinkStatus::kOk);
}

TEST(FaceLink, MissingTelemetryIsCounted) {
  FaceEmulatorOptions options;
  options.faults.drop = 0.01;  // an 81-byte telemetry frame survives 44 % of the time
  options.faults.seed = 11;
  FaceBoardEmulator emulator(options);
  auto client = Connect(emulator);
  (void)PollUntil(
      *client, [] { return false; }, 1000);
  const FaceLinkCounters& c = client->counters();
  const FaceEmulatorStats stats = emulator.stats();
  EXPECT_GT(c.telemetry_received, 5u);
  EXPECT_GT(c.board_frames_lost, 5u);
  // Every frame the board sent is either received or counted lost, except the ones before the
  // first received frame and the ones still on the way.
  EXPECT_LE(c.telemetry_received + c.board_frames_lost, stats.board_frames);
  EXPECT_GE(c.telemetry_received + c.board_frames_lost + 10, stats.board_frames);
  EXPECT_GT(c.crc_errors + c.resyncs, 0u);
}

TEST(FaceLink, ATrajectoryArrivesIntact) {
  FaceBoardEmulator emulator;  // 115200 baud on the emulated wire
  auto client = Connect(emulator);
  const FaceBoardConfig config = DefaultConfig();
  ASSERT_EQ(client->Configure(config), FaceLinkStatus::kOk);
  const int frames = 150;
  std::vector<std::vector<int16_t>> sent;
  auto next = Clock::now();
  for (int k = 0; k < frames; ++k) {
    std::this_thread::sleep_until(next);  // a 100 Hz control loop
    next += std::chrono::milliseconds(10);
    std::vector<double> q(config.servos.size());
    for (size_t i = 0; i < q.size(); ++i)
      q[i] = 0.6 * std::sin(0.05 * k + 0.3 * static_cast<double>(i));
    std::vector<int16_t> counts;
    for (double v : q) counts.push_back(ToCounts(v, FACE_COUNTS_PER_RAD));
    sent.push_back(counts);
    ASSERT_EQ(client->SendTargets(q), FaceLinkStatus::kOk);
    const FaceLinkStatus polled = client->Poll(0);
    ASSERT_TRUE(polled == FaceLinkStatus::kOk) << FaceLinkStatusName(polled);
  }
  ASSERT_TRUE(PollUntil(
      *client, [&] { return emulator.received_targets().size() == sent.size(); }, 3000));
  const std::vector<ReceivedTargets> got = emulator.received_targets();
  const uint16_t first_seq = got.front().seq;
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].seq, static_cast<uint16_t>(first_seq + k));
    EXPECT_EQ(got[k].counts, sent[k]) << "frame " << k;
  }
  // The outputs settle on the last frame, and telemetry reports them (the host holds the
  // pose, as a control loop does, so the watchdog does not take over).
  std::vector<double> last(25);
  for (size_t i = 0; i < last.size(); ++i) last[i] = sent.back()[i] * 1e-4;
  ASSERT_TRUE(StreamUntil(
      *client, last,
      [&] {
        const std::vector<double> p = client->TelemetryPositions();
        return p.size() == 25 && std::fabs(p[0] - sent.back()[0] * 1e-4) < 1e-9;
      },
      3000));
  const face_telemetry& t = *client->telemetry();
  EXPECT_EQ(t.crc_errors, 0);
  EXPECT_EQ(t.lost_frames, 0);
  EXPECT_EQ(client->counters().crc_errors, 0u);
  EXPECT_EQ(client->counters().board_frames_lost, 0u);
}

TEST(FaceLink, FivePercentCorruptedBytesAreRefusedByCrcAndTheStreamResyncs) {
  FaceEmulatorOptions options;
  options.baud = 0;  // as fast as the pty goes: the point here is the parser
  options.faults.corrupt = 0.05;
  options.faults.seed = 7;
  FaceBoardEmulator emulator(options);
  auto client = Connect(emulator);
  const int frames = 2000;
  std::vector<std::vector<int16_t>> sent;
  const uint16_t first_seq = client->next_seq();
  for (int k = 0; k < frames; ++k) {
    std::vector<int16_t> counts(25);
    for (size_t i = 0; i < counts.size(); ++i)
      counts[i] = static_cast<int16_t>((k * 31 + static_cast<int>(i) * 97) % 15000 - 7500);
    sent.push_back(counts);
    ASSERT_EQ(client->SendTargetCounts(counts), FaceLinkStatus::kOk);
    (void)client->Poll(0);
    // Let the board take each batch before the next, so the pty never fills and no write
    // stops half-way through a frame (a pause there would be a truncated frame, not a fault).
    if (k % 32 == 31) {
      const uint64_t written = static_cast<uint64_t>(k + 1) * 60;
      ASSERT_TRUE(PollUntil(
          *client, [&] { return emulator.stats().bytes_from_host >= written; }, 5000));
    }
  }
  ASSERT_TRUE(PollUntil(
      *client, [&] { return emulator.stats().host_frames == static_cast<uint64_t>(frames); },
      5000));
  // Let the board's inter-byte timeout release a frame still held in a false header.
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  (void)client->Poll(20);
  const FaceEmulatorStats stats = emulator.stats();
  const std::vector<ReceivedTargets> got = emulator.received_targets();
  // Every undamaged frame is accepted. A damaged frame passes CRC-16 with a chance of 2^-16
  // (measured: 1.4e-5 of frames with 5 % of their bytes altered); this seed has one such frame
  // among its ~1900 damaged ones, which the board then clamps like any other.
  size_t false_accepts = 0;
  for (const ReceivedTargets& r : got) {
    const size_t k = static_cast<uint16_t>(r.seq - first_seq);
    if (k >= sent.size() || r.counts != sent[k]) ++false_accepts;
  }
  EXPECT_EQ(got.size(), stats.host_frames - stats.host_frames_damaged + false_accepts);
  EXPECT_LE(false_accepts, 1u);
  EXPECT_GT(got.size(), 20u);
  EXPECT_GT(stats.board_parser.crc_errors, 100u);
  EXPECT_LE(stats.board_parser.crc_errors, stats.host_frames_damaged);
  EXPECT_GT(stats.board_parser.resyncs, 0u);
  // The host saw the same on the way back: damaged telemetry refused, the good ones parsed.
  EXPECT_GT(client->counters().crc_errors, 0u);
  std::printf(
      "corrupted %llu of %llu bytes: %llu of %d frames damaged, %zu accepted (%zu "
      "damaged ones passing the CRC); board: %u CRC errors, %u framing errors, %u "
      "resyncs; host: %llu CRC errors\n",
      static_cast<unsigned long long>(stats.bytes_corrupted),
      static_cast<unsigned long long>(stats.bytes_from_host + stats.bytes_to_host),
      static_cast<unsigned long long>(stats.host_frames_damaged), frames, got.size(), false_accepts,
      stats.board_parser.crc_errors, stats.board_parser.framing_errors, stats.board_parser.resyncs,
      static_cast<unsigned long long>(client->counters().crc_errors));
}

TEST(FaceLink, ASilentHostMakesTheBoardRampToNeutralAfterItsWatchdogTimeout) {
  FaceBoardEmulator emulator;
  auto client = Connect(emulator);
  FaceBoardConfig config = DefaultConfig();               // watchdog 300 ms
  for (FaceServo& s : config.servos) s.slew_limit = 1.0;  // a 0.5-s ramp: easy to watch
  ASSERT_EQ(client->Configure(config), FaceLinkStatus::kOk);
  const std::vector<double> pose(25, 0.5);
  ASSERT_TRUE(StreamUntil(
      *client, pose,
      [&] {
        const auto p = client->TelemetryPositions();
        return !p.empty() && std::fabs(p[0] - 0.5) < 1e-9;
      },
      5000));
  ASSERT_EQ(client->SendTargets(pose), FaceLinkStatus::kOk);
  const auto last_send = Clock::now();
  // A loaded machine may have starved the stream above past the timeout already.
  const int trips_before = client->telemetry()->watchdog_trips;
  // Now silence. Record what telemetry says, and when.
  struct Sample {
    double ms;
    double q0;
    uint8_t mode;
  };
  std::vector<Sample> samples;
  while (MsSince(last_send) < 1400) {
    const uint64_t seen = client->counters().telemetry_received;
    (void)client->Poll(2);
    if (client->counters().telemetry_received != seen) {
      samples.push_back(
          {MsSince(last_send), client->TelemetryPositions()[0], client->telemetry()->mode});
    }
  }
  ASSERT_GT(samples.size(), 10u);
  bool saw_ramp = false;
  for (const Sample& s : samples) {
    if (s.ms < 280) {  // within the timeout (less the link's latency) it holds the pose
      EXPECT_NEAR(s.q0, 0.5, 1e-9) << "at " << s.ms << " ms";
      EXPECT_EQ(s.mode, FACE_MODE_RUNNING) << "at " << s.ms << " ms";
    }
    if (s.q0 > 0.01 && s.q0 < 0.49) {  // a ramp, not a jump
      saw_ramp = true;
      EXPECT_EQ(s.mode, FACE_MODE_WATCHDOG);
    }
    // 300 ms timeout + 0.5 rad at 1 rad/s, and a margin for telemetry period, link and load.
    if (s.ms > 300 + 500 + 250) {
      EXPECT_NEAR(s.q0, 0.0, 1e-9) << "at " << s.ms << " ms";
      EXPECT_EQ(s.mode, FACE_MODE_WATCHDOG);
    }
  }
  std::string trace;
  for (const Sample& s : samples)
    trace += std::to_string(static_cast<int>(s.ms)) + ":" + std::to_string(s.q0) + " ";
  EXPECT_TRUE(saw_ramp) << trace;
  EXPECT_TRUE(client->telemetry()->faults & FACE_FAULT_WATCHDOG);
  EXPECT_EQ(client->telemetry()->watchdog_trips, trips_before + 1);
  const face_firmware fw = emulator.firmware();
  for (unsigned i = 0; i < 25; ++i) EXPECT_EQ(face_fw_pwm_us(&fw, i), 1500);
}

TEST(FaceLink, AnUnpluggedPortIsDetectedWithin100Ms) {
  FaceBoardEmulator emulator;
  auto client = Connect(emulator);
  ASSERT_TRUE(PollUntil(
      *client, [&] { return client->telemetry().has_value(); }, 1000));
  std::thread unplug([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    emulator.Disconnect();
  });
  FaceLinkStatus status = FaceLinkStatus::kOk;
  const auto start = Clock::now();
  while (MsSince(start) < 2000) {
    (void)client->SendHeartbeat();
    status = client->Poll(10);  // a 100 Hz control loop
    if (status == FaceLinkStatus::kDisconnected) break;
  }
  const auto detected = Clock::now();
  unplug.join();
  ASSERT_EQ(status, FaceLinkStatus::kDisconnected);
  ASSERT_TRUE(emulator.disconnect_time().has_value());
  const double latency_ms =
      std::chrono::duration<double, std::milli>(detected - *emulator.disconnect_time()).count();
  EXPECT_LT(latency_ms, 100.0);
  EXPECT_EQ(client->SendHeartbeat(), FaceLinkStatus::kDisconnected);
  EXPECT_NE(client->port().last_error().find(emulator.pty_path()), std::string::npos);
  std::printf("unplug detected after %.1f ms\n", latency_ms);
}

TEST(FaceLink, DisconnectAfterClosesThePtyOnItsOwn) {
  FaceEmulatorOptions options;
  options.faults.disconnect_after_s = 0.3;
  FaceBoardEmulator emulator(options);
  auto client = Connect(emulator);
  FaceLinkStatus status = FaceLinkStatus::kOk;
  const auto start = Clock::now();
  while (MsSince(start) < 2000 && status != FaceLinkStatus::kDisconnected)
    status = client->Poll(10);
  ASSERT_EQ(status, FaceLinkStatus::kDisconnected);
  ASSERT_TRUE(emulator.disconnect_time().has_value());
  const double latency_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - *emulator.disconnect_time()).count();
  EXPECT_LT(latency_ms, 100.0);
  EXPECT_GT(MsSince(start), 250.0);
}

TEST(FaceLink, EstopIsAcknowledgedAndHolds) {
  FaceBoardEmulator emulator;
  auto client = Connect(emulator);
  ASSERT_EQ(client->Configure(DefaultConfig()), FaceLinkStatus::kOk);
  ASSERT_TRUE(StreamUntil(
      *client, std::vector<double>(25, 0.2),
      [&] {
        const auto p = client->TelemetryPositions();
        return !p.empty() && std::fabs(p[0] - 0.2) < 1e-9;
      },
      5000));
  const uint64_t acks = client->counters().acks_received;
  ASSERT_EQ(client->EStop(FACE_ESTOP_HOLD), FaceLinkStatus::kOk);
  EXPECT_EQ(client->counters().acks_received, acks + 1);
  ASSERT_EQ(client->SendTargets(std::vector<double>(25, -0.4)), FaceLinkStatus::kOk);
  ASSERT_TRUE(PollUntil(
      *client, [&] { return client->telemetry()->mode == FACE_MODE_ESTOP_HOLD; }, 3000));
  (void)PollUntil(
      *client, [] { return false; }, 100);
  EXPECT_NEAR(client->TelemetryPositions()[0], 0.2, 1e-9);  // the new targets were ignored
  EXPECT_TRUE(client->telemetry()->faults & FACE_FAULT_ESTOP);
  ASSERT_EQ(client->EStop(FACE_ESTOP_RELEASE), FaceLinkStatus::kOk);
  ASSERT_TRUE(PollUntil(
      *client, [&] { return client->telemetry()->mode == FACE_MODE_IDLE; }, 500));
}

TEST(FaceLink, EstopGetsThroughALossyLineByRetrying) {
  FaceEmulatorOptions options;
  options.faults.drop = 0.03;
  options.faults.seed = 3;
  FaceBoardEmulator emulator(options);
  FaceClientOptions client_options;
  client_options.retries = 10;
  auto client = Connect(emulator, client_options);
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(client->EStop(FACE_ESTOP_HOLD), FaceLinkStatus::kOk);
    ASSERT_EQ(client->EStop(FACE_ESTOP_RELEASE), FaceLinkStatus::kOk);
  }
  EXPECT_GT(client->counters().retries, 0u);
  EXPECT_GT(emulator.stats().bytes_dropped, 0u);
}

TEST(FaceLink, DelayIsAddedEachWay) {
  FaceEmulatorOptions options;
  options.faults.delay_ms = 40;
  FaceBoardEmulator emulator(options);
  FaceClientOptions patient;
  patient.ack_timeout_ms = 400;
  auto client = Connect(emulator, patient);
  for (int i = 0; i < 3; ++i) {
    const auto t0 = Clock::now();
    ASSERT_EQ(client->EStop(i % 2 == 0 ? FACE_ESTOP_HOLD : FACE_ESTOP_RELEASE),
              FaceLinkStatus::kOk);
    EXPECT_GT(MsSince(t0), 80.0);  // 40 ms there and 40 ms back
  }
}

TEST(FaceEmulator, RefusesBadFaultOptionsAndServoTables) {
  FaceEmulatorOptions options;
  options.faults.corrupt = 1.5;
  EXPECT_THROW(FaceBoardEmulator{options}, std::runtime_error);
  options = {};
  options.servos[2].neutral = 2.0;
  try {
    FaceBoardEmulator emulator(options);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("servo_02"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rehearse::hardware
