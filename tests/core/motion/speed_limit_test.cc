#include "core/motion/speed_limit.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

// Two joints at 100 fps: "a" jumps by 1 rad at frame 50, "b" moves slowly.
JointTrajectory JumpingTrack() {
  JointTrajectory track;
  track.joint_names = {"a", "b"};
  track.positions.resize(101, 2);
  for (int f = 0; f <= 100; ++f) {
    track.times_s.push_back(f / 100.0);
    track.positions(f, 0) = f < 50 ? 0.0 : 1.0;
    track.positions(f, 1) = 0.2 * std::sin(f / 100.0);
  }
  return track;
}

double WorstSpeed(const JointTrajectory& track, int column) {
  double worst = 0.0;
  for (int f = 1; f < track.num_frames(); ++f) {
    worst = std::max(worst, std::abs(track.positions(f, column) - track.positions(f - 1, column)) /
                                (track.times_s[static_cast<size_t>(f)] -
                                 track.times_s[static_cast<size_t>(f - 1)]));
  }
  return worst;
}

TEST(LimitJointSpeedTest, SpreadsAJumpAroundItsFrameAtTheAllowedSpeed) {
  JointTrajectory track = JumpingTrack();
  const JointTrajectory before = track;
  const SpeedLimitReport report = LimitJointSpeed(&track, Eigen::Vector2d(10.0, 10.0), 0.9);
  EXPECT_EQ(report.frames_limited, 1);
  EXPECT_EQ(report.values_limited, 1);
  EXPECT_NEAR(report.worst_ratio, 100.0 / 9.0, 1e-9);
  ASSERT_EQ(report.joints.size(), 1u);
  EXPECT_EQ(report.joints[0], "a");
  EXPECT_LE(WorstSpeed(track, 0), 9.0 + 1e-9);
  // Centred: halfway at the jump, the ends untouched, and within the input's range.
  EXPECT_NEAR(0.5 * (track.positions(49, 0) + track.positions(50, 0)), 0.5, 1e-9);
  EXPECT_EQ(track.positions(0, 0), 0.0);
  EXPECT_EQ(track.positions(100, 0), 1.0);
  EXPECT_GE(track.positions.col(0).minCoeff(), 0.0);
  EXPECT_LE(track.positions.col(0).maxCoeff(), 1.0);
  EXPECT_EQ(track.positions.col(1), before.positions.col(1));
}

TEST(LimitJointSpeedTest, LeavesASlowTrackAlone) {
  JointTrajectory track = JumpingTrack();
  track.positions.col(0).setZero();
  const JointTrajectory before = track;
  const SpeedLimitReport report = LimitJointSpeed(&track, Eigen::Vector2d(10.0, 10.0), 0.9);
  EXPECT_EQ(report.frames_limited, 0);
  EXPECT_LT(report.worst_ratio, 1.0);
  EXPECT_EQ(track.positions, before.positions);
}

TEST(LimitJointSpeedTest, RefusesMismatchedLimits) {
  JointTrajectory track = JumpingTrack();
  EXPECT_THROW(LimitJointSpeed(&track, Eigen::Vector3d(1, 1, 1), 0.9), std::invalid_argument);
  EXPECT_THROW(LimitJointSpeed(&track, Eigen::Vector2d(1, 1), 0.0), std::invalid_argument);
}

TEST(SmoothTrajectoryTest, KeepsRangeAndNeverRaisesTheSpeed) {
  JointTrajectory track = JumpingTrack();
  // Jitter on "b", as a noisy solver would leave it.
  for (int f = 0; f < track.num_frames(); ++f) track.positions(f, 1) += f % 2 ? 0.01 : -0.01;
  const double speed_before = WorstSpeed(track, 1);
  const double a_speed_before = WorstSpeed(track, 0);
  SmoothTrajectory(&track, 3);
  EXPECT_LT(WorstSpeed(track, 1), 0.5 * speed_before);
  EXPECT_LE(WorstSpeed(track, 0), a_speed_before);
  EXPECT_GE(track.positions.col(0).minCoeff(), 0.0);
  EXPECT_LE(track.positions.col(0).maxCoeff(), 1.0);
  EXPECT_EQ(track.positions(0, 0), 0.0);
  EXPECT_EQ(track.positions(100, 0), 1.0);
}

}  // namespace
}  // namespace rehearse::core
