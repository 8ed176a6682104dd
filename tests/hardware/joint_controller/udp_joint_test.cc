// Host ↔ joint-controller emulator over UDP on 127.0.0.1 (ephemeral ports), at 500 Hz.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/backend/governor.h"
#include "core/backend/player.h"
#include "core/robot/urdf_loader.h"
#include "hardware/emulators/joint_controller_emulator.h"
#include "hardware/emulators/joint_first_order_model.h"
#include "hardware/joint_controller/control_loop.h"
#include "hardware/joint_controller/udp_joint_backend.h"
#include "sim/sim_backend.h"
#include "sim/sim_joint_device.h"

namespace rehearse::hardware {
namespace {

constexpr double kRateHz = 500.0;

std::string ToText(const Eigen::VectorXd& v) {
  std::string text;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%s%.5f", i ? " " : "", v[i]);
    text += buffer;
  }
  return text;
}

std::shared_ptr<const core::RobotModel> Arm() {
  static const std::shared_ptr<const core::RobotModel> model =
      core::LoadRobotModel(std::string(REHEARSE_TESTDATA_DIR) + "/arm3.urdf").model;
  return model;
}

// A smooth motion of every joint of the arm, `duration_s` long at 100 frames/s.
struct Motion {
  std::vector<double> times_s;
  Eigen::MatrixXd q;
};
Motion ArmMotion(double duration_s) {
  Motion m;
  const int frames = static_cast<int>(duration_s * 100) + 1;
  m.q.resize(frames, 3);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 100.0;
    m.times_s.push_back(t);
    m.q(f, 0) = 0.6 * std::sin(1.5 * t);
    m.q(f, 1) = -0.4 + 0.5 * std::sin(2.0 * t);
    m.q(f, 2) = 0.03 + 0.03 * std::sin(t);
  }
  return m;
}

// The watchdog is generous except where a test is about it: these tests share two cores with
// builds, and a host descheduled for a few cycles is not a silent device.
core::GovernorOptions Options(double watchdog_timeout_s) {
  core::GovernorOptions options;
  options.period_s = 1.0 / kRateHz;
  options.watchdog_timeout_s = watchdog_timeout_s;
  return options;
}

// A reply may come long after its cycle on a loaded machine; only one that never comes within
// a second is missing.
UdpJointBackendOptions LinkOptions() { return {.missing_window = 500}; }

std::unique_ptr<JointControllerEmulator> FirstOrderEmulator(JointEmulatorOptions options = {}) {
  auto model = std::make_unique<JointFirstOrderModel>(*Arm(), Arm()->position_names());
  auto emulator = std::make_unique<JointControllerEmulator>(std::move(model), options);
  emulator->Start();
  return emulator;
}

std::string Url(const JointControllerEmulator& emulator) {
  return "udp://127.0.0.1:" + std::to_string(emulator.port());
}

struct PlayResult {
  core::PlayerPhase phase = core::PlayerPhase::kRampIn;
  core::StopCause cause = core::StopCause::kNone;
  core::GovernorStats governor;
  core::PlayerTiming timing;
  Eigen::VectorXd final_position;
  double stop_time_s = -1.0;
};

// Plays `motion` on `backend` through a governor; realtime paces on the monotonic clock.
PlayResult Play(core::Backend& backend, const Motion& motion, bool realtime,
                double watchdog_timeout_s = 0.5, double max_duration_s = 20.0) {
  core::Governor governor(backend, core::JointLimitsFromModel(*Arm(), backend.joint_names()),
                          Options(watchdog_timeout_s));
  core::Player player(motion.times_s, motion.q, governor, {.rate_hz = kRateHz, .hold_s = 0.5});
  EXPECT_EQ(governor.Admit(true, false), core::BackendStatus::kOk);
  const core::BackendStatus start = governor.Start(0.0);
  EXPECT_EQ(start, core::BackendStatus::kOk) << governor.last_error();
  PlayResult result;
  if (start != core::BackendStatus::kOk) return result;
  ControlLoopHooks hooks;
  hooks.on_cycle = [&](const core::Player& p, const core::Governor& g) {
    if (result.stop_time_s < 0 && g.stopping_or_stopped()) result.stop_time_s = p.last_time_s();
  };
  RunControlLoop(player, governor, {.realtime = realtime, .max_duration_s = max_duration_s}, hooks);
  result.phase = player.phase();
  result.cause = governor.stop_cause();
  result.governor = governor.stats();
  result.timing = player.timing();
  result.final_position = governor.last_state().position;
  EXPECT_EQ(governor.Finish(), core::BackendStatus::kOk);
  return result;
}

TEST(UdpJointTest, PlaysAt500HzWithoutLossOnACleanLink) {
  auto emulator = FirstOrderEmulator();
  UdpJointBackend backend(Url(*emulator), Arm()->position_names(), LinkOptions());
  const Motion motion = ArmMotion(1.0);
  const PlayResult result = Play(backend, motion, /*realtime=*/true);
  emulator->Stop();
  EXPECT_EQ(result.phase, core::PlayerPhase::kDone);
  EXPECT_EQ(result.cause, core::StopCause::kNone);
  const UdpLinkStats& link = backend.link_stats();
  EXPECT_GT(link.commands_sent, 700);
  EXPECT_EQ(link.missing_replies, 0);
  EXPECT_EQ(link.reordered_replies, 0);
  EXPECT_EQ(link.lost_replies, 0);
  EXPECT_EQ(link.bad_packets, 0);
  // On a loaded machine a reply can miss its 2 ms cycle; most must not (a sequence mix-up
  // would make every reply late).
  EXPECT_LT(link.late_replies, link.commands_sent / 2);
  EXPECT_EQ(emulator->stats().commands, link.commands_sent);
  // The first-order servo settles on the last frame during the hold.
  const Eigen::VectorXd last = motion.q.row(motion.q.rows() - 1).transpose();
  EXPECT_LT((result.final_position - last).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(UdpJointTest, InjectedLossAndReorderingAreDetectedAndCounted) {
  JointEmulatorOptions options;
  options.seed = 7;
  options.drop_probability = 0.05;
  options.reorder_probability = 0.05;
  auto emulator = FirstOrderEmulator(options);
  UdpJointBackend backend(Url(*emulator), Arm()->position_names(), LinkOptions());
  const PlayResult result = Play(backend, ArmMotion(1.0), /*realtime=*/true);
  emulator->Stop();
  const JointEmulatorStats emu = emulator->stats();
  const UdpLinkStats& link = backend.link_stats();
  std::printf(
      "emulator: %lld dropped, %lld reordered; host: %lld missing, %lld reordered, %lld late, "
      "%lld lost of %lld commands\n",
      static_cast<long long>(emu.replies_dropped), static_cast<long long>(emu.replies_reordered),
      static_cast<long long>(link.missing_replies), static_cast<long long>(link.reordered_replies),
      static_cast<long long>(link.late_replies), static_cast<long long>(link.lost_replies),
      static_cast<long long>(link.commands_sent));
  ASSERT_GT(emu.replies_dropped, 10);
  ASSERT_GT(emu.replies_reordered, 10);
  // Every dropped reply is a missing one (+1: a reply still held back when the run ended).
  EXPECT_GE(link.missing_replies, emu.replies_dropped);
  EXPECT_LE(link.missing_replies, emu.replies_dropped + 1);
  // Every reply held back and sent after its successor is seen stepping back.
  EXPECT_GE(link.reordered_replies, emu.replies_reordered - 1);
  EXPECT_LE(link.reordered_replies, emu.replies_reordered);
  EXPECT_GE(link.late_replies, link.reordered_replies);
  // Gaps left unfilled are the dropped replies (the last one may leave no gap).
  EXPECT_GE(link.lost_replies, emu.replies_dropped - 1);
  EXPECT_LE(link.lost_replies, emu.replies_dropped);
  // 5 % loss is not silence: the watchdog does not trip.
  EXPECT_EQ(result.phase, core::PlayerPhase::kDone);
  EXPECT_EQ(result.cause, core::StopCause::kNone);
}

TEST(UdpJointTest, WatchdogTripsWhenTheDeviceFallsSilent) {
  JointEmulatorOptions options;
  options.silent_after_s = 0.4;
  auto emulator = FirstOrderEmulator(options);
  UdpJointBackend backend(Url(*emulator), Arm()->position_names(), LinkOptions());
  const PlayResult result = Play(backend, ArmMotion(3.0), /*realtime=*/true, 0.1);
  emulator->Stop();
  EXPECT_EQ(result.phase, core::PlayerPhase::kStopped);
  EXPECT_EQ(result.cause, core::StopCause::kWatchdog);
  EXPECT_EQ(result.governor.safe_stops, 1);
  // Silence from 0.4 s after the handshake (loop time starts a little later), timeout 0.1 s:
  // the trip comes right after 0.5 s, give or take the scheduling of a loaded machine.
  EXPECT_GT(result.stop_time_s, 0.4);
  EXPECT_LT(result.stop_time_s, 0.75);
  EXPECT_GT(result.governor.max_state_age_s, 0.1);
}

TEST(UdpJointTest, DeviceFaultTripsTheGovernor) {
  JointEmulatorOptions options;
  options.fault_after_s = 0.3;
  auto emulator = FirstOrderEmulator(options);
  UdpJointBackend backend(Url(*emulator), Arm()->position_names(), LinkOptions());
  const PlayResult result = Play(backend, ArmMotion(3.0), /*realtime=*/true);
  emulator->Stop();
  EXPECT_EQ(result.phase, core::PlayerPhase::kStopped);
  EXPECT_EQ(result.cause, core::StopCause::kDeviceFault);
  EXPECT_GT(result.stop_time_s, 0.2);
  EXPECT_LT(result.stop_time_s, 0.6);
}

TEST(UdpJointTest, ConfigureTimesOutWhenNothingAnswers) {
  UdpSocket silent;
  std::string error;
  ASSERT_TRUE(silent.Open({"127.0.0.1", 0}, &error)) << error;
  UdpJointBackend backend("udp://127.0.0.1:" + std::to_string(silent.local_port()),
                          Arm()->position_names(), {.handshake_timeout_s = 0.1});
  EXPECT_EQ(backend.Configure(), core::BackendStatus::kTimeout);
  EXPECT_NE(backend.last_error().find("no reply"), std::string::npos) << backend.last_error();
  EXPECT_EQ(backend.lifecycle(), core::Lifecycle::kUnconfigured);
}

TEST(UdpJointTest, ConfigureRefusesAnotherJointCount) {
  auto emulator = FirstOrderEmulator();
  UdpJointBackend backend(Url(*emulator), {"shoulder", "elbow"});
  EXPECT_EQ(backend.Configure(), core::BackendStatus::kProtocolMismatch);
  EXPECT_NE(backend.last_error().find("3 joints"), std::string::npos) << backend.last_error();
  emulator->Stop();
}

TEST(UdpJointTest, RefusesMalformedUrls) {
  for (const char* url : {"udp://127.0.0.1", "udp://:9000", "tcp://127.0.0.1:9000",
                          "udp://127.0.0.1:70000", "udp://127.0.0.1:0", "udp://h:9x"}) {
    EXPECT_THROW(UdpJointBackend(url, {"a"}), std::invalid_argument) << url;
  }
  EXPECT_NO_THROW(UdpJointBackend("udp://localhost:9000", {"a"}));
}

// Hardware in the loop through the real protocol: the same trajectory played on `sim` (lock-step)
// and over UDP to the Bullet-backed emulator (real time) ends at the same pose.
TEST(UdpJointTest, SimAndBulletEmulatorEndAtTheSamePose) {
  const Motion motion = ArmMotion(1.0);
  sim::SimBackend sim_backend(*Arm(), Arm()->position_names());
  const PlayResult on_sim = Play(sim_backend, motion, /*realtime=*/false);
  ASSERT_EQ(on_sim.phase, core::PlayerPhase::kDone);

  auto device = std::make_unique<sim::SimJointDevice>(*Arm(), Arm()->position_names());
  JointControllerEmulator emulator(std::move(device));
  emulator.Start();
  UdpJointBackend udp_backend(Url(emulator), Arm()->position_names(), LinkOptions());
  const PlayResult on_udp = Play(udp_backend, motion, /*realtime=*/true);
  emulator.Stop();
  ASSERT_EQ(on_udp.phase, core::PlayerPhase::kDone);

  const Eigen::VectorXd last = motion.q.row(motion.q.rows() - 1).transpose();
  // Both hold the last frame against gravity with the same PD: a few mrad off it, and the same.
  EXPECT_LT((on_sim.final_position - last).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((on_udp.final_position - on_sim.final_position).cwiseAbs().maxCoeff(), 2e-3)
      << "sim " << on_sim.final_position.transpose() << " udp "
      << on_udp.final_position.transpose();
  std::printf("final pose sim %s / udp %s\n", ToText(on_sim.final_position).c_str(),
              ToText(on_udp.final_position).c_str());
}

}  // namespace
}  // namespace rehearse::hardware
