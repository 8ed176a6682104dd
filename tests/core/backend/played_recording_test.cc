#include "core/backend/played_recording.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/backend/echo_backend.h"
#include "tests/core/backend/recording_backend.h"

namespace rehearse::core {
namespace {

JointLimits Limits(int n) { return testing::UniformLimits(n, -2.0, 2.0, 3.0, 100.0, 1.0); }

GovernorOptions Options() {
  GovernorOptions options;
  options.period_s = 0.01;
  return options;
}

// Plays `q` (frames at `times`) on an ideal device at 100 Hz and records what it measured.
PlayedRecording Play(const std::vector<double>& times, const Eigen::MatrixXd& q,
                     double hold_s = 0.0, int max_cycles = 1000) {
  EchoBackend backend({"a", "b"}, q.row(0).transpose());
  Governor governor(backend, Limits(2), Options());
  Player player(times, q, governor, {.rate_hz = 100.0, .hold_s = hold_s});
  EXPECT_EQ(governor.Admit(true, false), BackendStatus::kOk);
  EXPECT_EQ(governor.Start(0.0), BackendStatus::kOk);
  PlayedRecording recording;
  double now = 0.0;
  for (int c = 0; c < max_cycles && !player.finished(); ++c) {
    (void)player.Cycle(now += 0.01);
    recording.OnCycle(player, governor);
  }
  recording.Finish(player);
  (void)governor.Finish();
  return recording;
}

TEST(PlayedRecordingTest, WhatAnIdealDevicePlayedIsTheTrajectoryAtItsOwnTimes) {
  // 2 s at 50 fps from rest to rest, well inside the limits: the device measured each command
  // exactly, so the recording resampled at the frame times is the trajectory.
  std::vector<double> times;
  Eigen::MatrixXd q(101, 2);
  for (int f = 0; f <= 100; ++f) {
    const double t = f * 0.02;
    times.push_back(t);
    q(f, 0) = 0.15 * (1.0 - std::cos(M_PI * t));
    q(f, 1) = -0.2 + 0.1 * (1.0 - std::cos(0.5 * M_PI * t));
  }
  const PlayedRecording recording = Play(times, q);
  EXPECT_GE(recording.size(), 200u);  // one state per 100-Hz cycle over 2 s
  const JointTrajectory played = recording.ResampledAt(times, {"a", "b"});
  ASSERT_EQ(played.num_frames(), 101);
  EXPECT_EQ(played.joint_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(played.times_s, times);
  // Linear interpolation between 100-Hz states of a smooth curve: within a hair of it.
  // Within 2.5 mrad of it (1.1 measured): a state stamped one control cycle off would be
  // 4.7 mrad off where the first joint is fastest (0.47 rad/s).
  EXPECT_LT((played.positions - q).cwiseAbs().maxCoeff(), 2.5e-3);
  // The end of the motion holds the last state: at rest where the trajectory ends.
  EXPECT_NEAR(played.positions(100, 0), q(100, 0), 1e-5);
  EXPECT_NEAR(played.positions(100, 1), q(100, 1), 1e-5);
}

TEST(PlayedRecordingTest, ALimitedCommandIsRecordedAsPlayedNotAsAsked) {
  // A jump the governor spreads at 3 rad/s: the recording shows the ramp, not the step.
  Eigen::MatrixXd q(3, 2);
  q << 0.0, 0.0, 0.0, 0.0, 1.5, 0.0;
  const std::vector<double> times = {0.0, 1.0, 1.02};
  const PlayedRecording recording = Play(times, q, /*hold_s=*/1.0);
  const JointTrajectory played = recording.ResampledAt({0.0, 1.0, 1.02}, {"a", "b"});
  EXPECT_NEAR(played.positions(1, 0), 0.0, 1e-9);
  EXPECT_LT(played.positions(2, 0), 0.2);  // 20 ms into a 3-rad/s ramp
}

TEST(PlayedRecordingTest, RefusesTooLittleAndMismatchedNames) {
  PlayedRecording empty;
  EXPECT_THROW(empty.ResampledAt({0.0, 1.0}, {"a", "b"}), std::runtime_error);
  Eigen::MatrixXd q(2, 2);
  q << 0.0, 0.0, 0.1, 0.1;
  const PlayedRecording recording = Play({0.0, 0.5}, q);
  EXPECT_THROW(recording.ResampledAt({0.0, 0.5}, {"a"}), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
