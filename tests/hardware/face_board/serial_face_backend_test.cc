// The face board as a backend: Player → Governor → SerialFaceBackend → pty → the emulated
// board (the firmware core on its thread). Every test is bounded in time and stops its
// emulator.
#include "hardware/face_board/serial_face_backend.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/backend/governor.h"
#include "core/backend/player.h"
#include "core/face/servo_spec.h"
#include "core/robot/urdf_loader.h"
#include "hardware/emulators/face_board_emulator.h"
#include "hardware/joint_controller/control_loop.h"

namespace rehearse::hardware {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

constexpr double kRateHz = 100.0;

std::string HeadFile(const std::string& name) {
  return (std::filesystem::path(REHEARSE_TESTDATA_DIR) / "../../../../assets/robots/bionic_head25" /
          name)
      .lexically_normal()
      .string();
}

// The head, its servo spec and the board's table from it.
struct Head {
  core::LoadedRobot robot = core::LoadRobotModel(HeadFile("bionic_head25.urdf"));
  core::ServoSpec spec = core::LoadServoSpec(HeadFile("servos.yaml"), robot.model.get());
  std::vector<FaceServo> servos = FaceServosFromSpec(spec, robot.model.get());

  // The governor's limits: the model's, with the position band narrowed to the servo ranges.
  core::JointLimits Limits() const {
    core::JointLimits limits = core::JointLimitsFromModel(*robot.model, ServoJointNames(servos));
    for (size_t i = 0; i < servos.size(); ++i) {
      limits.lower[static_cast<Eigen::Index>(i)] = servos[i].lower;
      limits.upper[static_cast<Eigen::Index>(i)] = servos[i].upper;
    }
    return limits;
  }

  // A face motion: every servo swings through most of its range, `seconds` long at 50 fps.
  void Motion(double seconds, std::vector<double>* times, Eigen::MatrixXd* q) const {
    const int frames = static_cast<int>(seconds * 50.0) + 1;
    times->clear();
    q->resize(frames, static_cast<Eigen::Index>(servos.size()));
    for (int k = 0; k < frames; ++k) {
      const double t = k / 50.0;
      times->push_back(t);
      for (size_t i = 0; i < servos.size(); ++i) {
        const FaceServo& s = servos[i];
        const double mid = 0.5 * (s.lower + s.upper);
        const double half = 0.5 * (s.upper - s.lower);
        (*q)(k, static_cast<Eigen::Index>(i)) =
            mid + 0.7 * half * std::sin(2.0 * M_PI * 0.8 * t + 0.4 * static_cast<double>(i));
      }
    }
  }
};

FaceEmulatorOptions EmulatorFor(const Head& head) {
  FaceEmulatorOptions options;
  options.servos = head.servos;
  return options;
}

SerialFaceBackendOptions BoardOptions(int watchdog_ms, int telemetry_period_ms = 20) {
  SerialFaceBackendOptions options;
  options.watchdog_ms = watchdog_ms;
  options.telemetry_period_ms = telemetry_period_ms;
  options.handshake_timeout_ms = 1500;
  return options;
}

core::GovernorOptions GovernorAt(double rate_hz) {
  core::GovernorOptions options;
  options.period_s = 1.0 / rate_hz;
  options.position_margin = 0.0005;  // the prismatic brows travel ±2.5 mm
  options.watchdog_timeout_s = 0.1;
  return options;
}

// What the loop saw: the governed command of every SET_TARGETS, by its sequence number, and
// when the governor first began a safe stop.
struct Recording {
  std::map<uint16_t, Eigen::VectorXd> commands;
  std::optional<Clock::time_point> stop_seen;
  uint64_t frames_sent_at_stop = 0;
};

int64_t Play(const Head& head, SerialFaceBackend& backend, core::Governor& governor, double seconds,
             Recording* recording, double max_s = 10.0) {
  std::vector<double> times;
  Eigen::MatrixXd q;
  head.Motion(seconds, &times, &q);
  core::Player player(times, q, governor, {.rate_hz = kRateHz, .hold_s = 0.1});
  EXPECT_EQ(governor.Admit(true, false), core::BackendStatus::kOk);
  const core::BackendStatus started = governor.Start(0.0);
  EXPECT_EQ(started, core::BackendStatus::kOk) << governor.last_error();
  if (started != core::BackendStatus::kOk) return 0;
  int64_t sent = governor.stats().commands_sent;
  ControlLoopHooks hooks;
  hooks.on_cycle = [&](const core::Player&, const core::Governor& g) {
    if (g.stats().commands_sent != sent) {
      sent = g.stats().commands_sent;
      recording->commands[static_cast<uint16_t>(backend.client()->next_seq() - 1)] =
          g.last_command().position();
    }
    if (g.stopping_or_stopped() && !recording->stop_seen) {
      recording->stop_seen = Clock::now();
      recording->frames_sent_at_stop = backend.counters().frames_sent;
    }
  };
  ControlLoopOptions loop;
  loop.realtime = true;
  loop.max_duration_s = max_s;
  return RunControlLoop(player, governor, loop, hooks);
}

// Every SET_TARGETS the board accepted equals, count for count, the governed command sent
// with its sequence number (within half a count of the SI command). Returns how many matched.
size_t ExpectArrivedIntact(const Head& head, const Recording& recording,
                           const std::vector<ReceivedTargets>& received) {
  size_t matched = 0;
  for (const ReceivedTargets& r : received) {
    const auto it = recording.commands.find(r.seq);
    if (it == recording.commands.end()) continue;  // heartbeats and CONFIG are not logged
    EXPECT_EQ(r.counts.size(), head.servos.size());
    if (r.counts.size() != head.servos.size()) continue;
    for (size_t i = 0; i < head.servos.size(); ++i) {
      const double cpu = head.servos[i].counts_per_unit;
      const double command = it->second[static_cast<Eigen::Index>(i)];
      EXPECT_EQ(r.counts[i], ToCounts(command, cpu))
          << "seq " << r.seq << " " << head.servos[i].joint;
      EXPECT_LE(std::fabs(r.counts[i] / cpu - command), 0.5 / cpu + 1e-12);
    }
    ++matched;
  }
  return matched;
}

TEST(SerialFaceBackend, AFaceTrajectoryArrivesIntactThroughTheGovernor) {
  const Head head;
  FaceBoardEmulator emulator(EmulatorFor(head));
  // The board's default 300-ms watchdog: a stall of the emulator's thread (or of the whole
  // process) is no host silence to the firmware (it reads what waited before it judges), so
  // only this thread stalling alone for 300 ms, a real silence, could trip it. The governor's
  // watchdog gets 1 s: the emulator's thread stalling alone for 100 ms does starve its telemetry.
  SerialFaceBackend backend("serial:" + emulator.pty_path(), head.servos,
                            BoardOptions(FACE_DEFAULT_WATCHDOG_MS));
  EXPECT_EQ(backend.joint_names(), ServoJointNames(head.servos));
  EXPECT_EQ(backend.num_joints(), 25);
  core::GovernorOptions governor_options = GovernorAt(kRateHz);
  governor_options.watchdog_timeout_s = 1.0;
  core::Governor governor(backend, head.Limits(), governor_options);
  Recording recording;
  (void)Play(head, backend, governor, 1.5, &recording);
  // Latched at activation: the board's reported outputs (all at neutral after boot).
  const Eigen::VectorXd& latched = backend.latched_positions();
  ASSERT_EQ(latched.size(), 25);
  for (size_t i = 0; i < head.servos.size(); ++i)
    EXPECT_NEAR(latched[static_cast<Eigen::Index>(i)], head.servos[i].neutral,
                0.5 / head.servos[i].counts_per_unit + 1e-12);
  EXPECT_EQ(governor.stop_cause(), core::StopCause::kNone);
  EXPECT_EQ(governor.stats().write_failures, 0);
  EXPECT_EQ(governor.stats().fault_reads, 0);
  ASSERT_GT(recording.commands.size(), 150u);
  // The last frames may still be on the emulated wire.
  const auto until = Clock::now() + std::chrono::seconds(1);
  while (emulator.received_targets().size() < recording.commands.size() && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::vector<ReceivedTargets> received = emulator.received_targets();
  // Every frame sent arrived (a clean wire), and each one as governed.
  EXPECT_EQ(ExpectArrivedIntact(head, recording, received), recording.commands.size());
  EXPECT_EQ(emulator.stats().board_parser.crc_errors, 0u);
  EXPECT_EQ(backend.counters().crc_errors, 0u);
  // The motion reached the board: its last clamped targets are the last command.
  const face_firmware fw = emulator.firmware();
  EXPECT_EQ(fw.mode, FACE_MODE_RUNNING);
  const Eigen::VectorXd last = governor.last_command().position();
  for (size_t i = 0; i < head.servos.size(); ++i)
    EXPECT_EQ(fw.target[i],
              ToCounts(last[static_cast<Eigen::Index>(i)], head.servos[i].counts_per_unit));
  EXPECT_EQ(governor.Finish(), core::BackendStatus::kOk);
}

TEST(SerialFaceBackend, CorruptedBytesAreRefusedByCrcCountedAndThePlayGoesOn) {
  const Head head;
  FaceEmulatorOptions options = EmulatorFor(head);
  // 0.2 % of the bytes each way: about one frame in nine is damaged, telemetry still comes
  // often enough to keep the governor's state fresh. (5 % of the bytes, nine frames in ten,
  // is the client test in face_link_test.cc.)
  options.faults.corrupt = 0.002;
  options.faults.seed = 11;
  FaceBoardEmulator emulator(options);
  // The board's default watchdog, the governor's at 1 s (see the test above).
  SerialFaceBackend backend("serial:" + emulator.pty_path(), head.servos,
                            BoardOptions(FACE_DEFAULT_WATCHDOG_MS));
  core::GovernorOptions governor_options = GovernorAt(kRateHz);
  governor_options.watchdog_timeout_s = 1.0;
  core::Governor governor(backend, head.Limits(), governor_options);
  Recording recording;
  (void)Play(head, backend, governor, 2.0, &recording);
  EXPECT_EQ(governor.stop_cause(), core::StopCause::kNone) << backend.last_error();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the wire drains
  const FaceEmulatorStats stats = emulator.stats();
  const std::vector<ReceivedTargets> received = emulator.received_targets();
  // No damaged frame reached the board's outputs: every accepted one is as governed.
  const size_t matched = ExpectArrivedIntact(head, recording, received);
  EXPECT_GT(matched, 100u);
  EXPECT_LT(matched, recording.commands.size());  // some were damaged and refused
  EXPECT_GT(stats.host_frames_damaged, 0u);
  EXPECT_GT(stats.board_parser.crc_errors + stats.board_parser.framing_errors, 0u);
  EXPECT_GT(stats.board_parser.resyncs, 0u);
  // And on the way back: damaged telemetry refused and counted by the host.
  const FaceLinkCounters c = backend.counters();
  EXPECT_GT(c.crc_errors + c.framing_errors, 0u);
  EXPECT_GT(c.resyncs, 0u);
  std::printf(
      "%zu of %zu frames accepted; board: %u CRC errors, %u resyncs; host: %llu CRC "
      "errors, %llu resyncs\n",
      matched, recording.commands.size(), stats.board_parser.crc_errors, stats.board_parser.resyncs,
      static_cast<unsigned long long>(c.crc_errors), static_cast<unsigned long long>(c.resyncs));
  (void)governor.Finish();
}

TEST(SerialFaceBackend, AnUnpluggedPortIsDetectedWithin100MsAndTheGovernorStopsSafely) {
  const Head head;
  FaceEmulatorOptions options = EmulatorFor(head);
  options.faults.disconnect_after_s = 0.8;
  FaceBoardEmulator emulator(options);
  // Long watchdogs: the hang-up itself must stop the governor. A board watchdog trip would be
  // the same device fault, and this thread stalling alone for 300 ms on a loaded machine is a
  // real host silence that trips the default one.
  SerialFaceBackend backend("serial:" + emulator.pty_path(), head.servos, BoardOptions(2000));
  core::GovernorOptions governor_options = GovernorAt(kRateHz);
  governor_options.watchdog_timeout_s = 1.0;
  core::Governor governor(backend, head.Limits(), governor_options);
  Recording recording;
  (void)Play(head, backend, governor, 3.0, &recording);
  ASSERT_TRUE(emulator.disconnect_time().has_value());
  ASSERT_TRUE(recording.stop_seen.has_value());
  const double detect_ms =
      std::chrono::duration<double, std::milli>(*recording.stop_seen - *emulator.disconnect_time())
          .count();
  std::printf("hang-up detected %.1f ms after the pty closed\n", detect_ms);
  EXPECT_GE(detect_ms, 0.0);
  EXPECT_LE(detect_ms, 100.0);
  EXPECT_EQ(governor.stop_cause(), core::StopCause::kDeviceFault);
  EXPECT_EQ(governor.state(), core::GovernorState::kStopped);
  EXPECT_EQ(governor.stats().safe_stops, 1);
  EXPECT_THAT(backend.last_error(), HasSubstr("disconnected"));
  // Nothing was written after the hang-up was seen.
  EXPECT_EQ(backend.counters().frames_sent, recording.frames_sent_at_stop);
  EXPECT_GT(governor.stats().write_failures, 0);  // the stop's ramp found the port gone
  EXPECT_EQ(governor.Finish(), core::BackendStatus::kOk);
}

TEST(SerialFaceBackend, TelemetryRarerThanTheWatchdogTimeoutTripsTheGovernor) {
  const Head head;
  FaceBoardEmulator emulator(EmulatorFor(head));
  // The board reports every 400 ms (sent in CONFIG): state goes stale between reports.
  SerialFaceBackend backend("serial:" + emulator.pty_path(), head.servos, BoardOptions(300, 400));
  core::Governor governor(backend, head.Limits(), GovernorAt(kRateHz));  // watchdog 100 ms
  Recording recording;
  (void)Play(head, backend, governor, 3.0, &recording);
  EXPECT_EQ(governor.stop_cause(), core::StopCause::kWatchdog);
  EXPECT_EQ(governor.state(), core::GovernorState::kStopped);
  EXPECT_GT(governor.stats().max_state_age_s, 0.1);
  // How many cycles saw stale state before the trip depends on how late this loaded machine ran
  // them (a late cycle ages the state by more than one period); that there were some does not.
  EXPECT_GT(governor.stats().stale_reads, 0);
  (void)governor.Finish();
}

TEST(SerialFaceBackend, EstopIsAcknowledgedAndStopsTheGovernor) {
  const Head head;
  FaceBoardEmulator emulator(EmulatorFor(head));
  SerialFaceBackend backend("serial:" + emulator.pty_path(), head.servos);
  EXPECT_EQ(backend.EStop(), core::BackendStatus::kNotConfigured);
  core::Governor governor(backend, head.Limits(), GovernorAt(kRateHz));
  ASSERT_EQ(governor.Admit(true, false), core::BackendStatus::kOk);
  ASSERT_EQ(governor.Start(0.0), core::BackendStatus::kOk) << governor.last_error();
  const uint64_t acks = backend.counters().acks_received;
  ASSERT_EQ(backend.EStop(FACE_ESTOP_HOLD), core::BackendStatus::kOk) << backend.last_error();
  EXPECT_GT(backend.counters().acks_received, acks);
  EXPECT_EQ(emulator.firmware().mode, FACE_MODE_ESTOP_HOLD);
  // The next telemetry carries the latched ESTOP: the governor stops on the device fault.
  const Eigen::VectorXd hold = backend.latched_positions();
  const double start = MonotonicSeconds();
  double now = 0.0;
  while (!governor.stopping_or_stopped() && now < 1.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // 100 Hz, as the wire allows
    now = MonotonicSeconds() - start + 0.01;
    (void)governor.Cycle(now, hold);
  }
  EXPECT_EQ(governor.stop_cause(), core::StopCause::kDeviceFault);
  EXPECT_NE(governor.last_state().fault_flags & FACE_FAULT_ESTOP, 0u);
  EXPECT_EQ(backend.EStop(FACE_ESTOP_RELEASE), core::BackendStatus::kOk);
  EXPECT_NE(emulator.firmware().mode, FACE_MODE_ESTOP_HOLD);
  (void)governor.Finish();
}

TEST(SerialFaceBackend, RefusesBadUrisAndFailsToConfigureWithoutABoard) {
  const Head head;
  EXPECT_THROW(SerialFaceBackend("maestro:/dev/null", head.servos), std::invalid_argument);
  EXPECT_THROW(SerialFaceBackend("serial:/dev/x?baud=12", head.servos), std::invalid_argument);
  EXPECT_THROW(SerialFaceBackend("serial:/dev/x", {}), std::invalid_argument);
  SerialFaceBackend missing("serial:/nonexistent/tty", head.servos);
  EXPECT_EQ(missing.Configure(), core::BackendStatus::kIoError);
  EXPECT_THAT(missing.last_error(), HasSubstr("/nonexistent/tty"));
  // A pty with nobody behind it: CONFIG is never acknowledged.
  PseudoTerminal silent;
  SerialFaceBackend nobody("serial:" + silent.slave_path(), head.servos,
                           {.client = {.ack_timeout_ms = 20, .retries = 1}});
  EXPECT_EQ(nobody.Configure(), core::BackendStatus::kTimeout);
  EXPECT_THAT(nobody.last_error(), HasSubstr("CONFIG: no ACK"));
  EXPECT_EQ(nobody.lifecycle(), core::Lifecycle::kUnconfigured);
}

}  // namespace
}  // namespace rehearse::hardware
