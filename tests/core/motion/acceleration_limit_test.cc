#include "core/motion/acceleration_limit.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

// Two joints at 120 fps over 2 s: "a" steps by 0.6 rad over two frames at t = 1 s (speed
// 36 rad/s, acceleration about 4300 rad/s²), "b" moves slowly.
JointTrajectory SteppingTrack() {
  JointTrajectory track;
  track.joint_names = {"a", "b"};
  track.positions.resize(241, 2);
  for (int f = 0; f <= 240; ++f) {
    track.times_s.push_back(f / 120.0);
    track.positions(f, 0) = f < 120 ? 0.0 : f == 120 ? 0.3 : 0.6;
    track.positions(f, 1) = 0.2 * std::sin(f / 120.0);
  }
  return track;
}

MotionBounds Bounds(double velocity, double acceleration) {
  MotionBounds bounds;
  bounds.lower = Eigen::Vector2d(-1.0, -1.0);
  bounds.upper = Eigen::Vector2d(1.0, 1.0);
  bounds.velocity = Eigen::Vector2d(velocity, velocity);
  bounds.acceleration = Eigen::Vector2d(acceleration, acceleration);
  return bounds;
}

double WorstSpeed(const JointTrajectory& track, int column) {
  double worst = 0.0;
  for (int f = 1; f < track.num_frames(); ++f) {
    worst = std::max(worst,
                     std::abs(track.positions(f, column) - track.positions(f - 1, column)) * 120.0);
  }
  return worst;
}

TEST(LimitJointMotionTest, BringsAStepWithinSpeedAndAcceleration) {
  JointTrajectory track = SteppingTrack();
  const JointTrajectory before = track;
  const MotionLimitReport report = LimitJointMotion(&track, Bounds(3.0, 20.0), 0.9);
  ASSERT_EQ(report.joints.size(), 1u);
  EXPECT_EQ(report.joints[0], "a");
  EXPECT_GT(report.worst_acceleration_ratio_before, 100.0);
  EXPECT_GT(report.worst_speed_ratio_before, 10.0);
  // Within both limits, near the 0.9 aimed at (the solver's last residuals use some of the
  // room), and solved rather than shrunk.
  EXPECT_LE(WorstAccelerationRatio(track, 0, 20.0), 0.95);
  EXPECT_GE(WorstAccelerationRatio(track, 0, 20.0), 0.85);
  EXPECT_LE(WorstSpeed(track, 0), 0.95 * 3.0);
  EXPECT_LE(report.worst_acceleration_ratio_after, 0.95);
  EXPECT_EQ(report.columns_shrunk, 0);
  // Close to the input: the step is made around t = 1 s and the ends are where they were.
  EXPECT_NEAR(track.positions(0, 0), 0.0, 1e-4);
  EXPECT_NEAR(track.positions(240, 0), 0.6, 1e-4);
  EXPECT_NEAR(track.positions(120, 0), 0.3, 0.02);
  EXPECT_GT(report.frames_changed, 10);
  EXPECT_LT(report.frames_changed, 120);
  EXPECT_GT(report.max_change, 0.05);
  // The slow joint is left bit-identical.
  EXPECT_EQ(track.positions.col(1), before.positions.col(1));
}

TEST(LimitJointMotionTest, KeepsThePositionLimits) {
  // A bang into the upper limit: the best track near it must not overshoot it.
  JointTrajectory track = SteppingTrack();
  track.positions.col(0) *= 1.0 / 0.6;  // steps 0 → 1 = the upper limit
  LimitJointMotion(&track, Bounds(3.0, 20.0), 0.9);
  EXPECT_LE(track.positions.col(0).maxCoeff(), 1.0);
  EXPECT_GE(track.positions.col(0).minCoeff(), -1.0);
  EXPECT_LE(WorstAccelerationRatio(track, 0, 20.0), 1.0);
}

TEST(LimitJointMotionTest, LeavesATrackWithinItsLimitsAlone) {
  JointTrajectory track = SteppingTrack();
  track.positions.col(0).setZero();
  const JointTrajectory before = track;
  const MotionLimitReport report = LimitJointMotion(&track, Bounds(3.0, 20.0), 0.9);
  EXPECT_TRUE(report.joints.empty());
  EXPECT_EQ(report.frames_changed, 0);
  EXPECT_EQ(report.iterations, 0);
  EXPECT_LT(report.worst_acceleration_ratio_before, 0.9);
  EXPECT_EQ(track.positions, before.positions);
}

TEST(LimitJointMotionTest, HandlesUnevenTimesAndContinuousJoints) {
  JointTrajectory track = SteppingTrack();
  for (size_t f = 0; f < track.times_s.size(); ++f) {
    track.times_s[f] += (f % 2 == 0 ? 0.0 : 0.002);
  }
  MotionBounds bounds = Bounds(3.0, 20.0);
  bounds.lower[0] = -std::numeric_limits<double>::infinity();
  bounds.upper[0] = std::numeric_limits<double>::infinity();
  const MotionLimitReport report = LimitJointMotion(&track, bounds, 0.9);
  EXPECT_LE(WorstAccelerationRatio(track, 0, 20.0), 1.0);
  EXPECT_LE(report.worst_acceleration_ratio_after, 1.0);
  EXPECT_TRUE(track.positions.allFinite());
}

TEST(LimitJointMotionTest, AStoppedSolverStillEndsWithinTheLimits) {
  // Ten iterations cannot converge: the fallback must still meet the full limits.
  JointTrajectory track = SteppingTrack();
  const MotionLimitReport report = LimitJointMotion(&track, Bounds(3.0, 20.0), 0.9, 10);
  EXPECT_EQ(report.columns_shrunk, 1);
  EXPECT_LE(WorstAccelerationRatio(track, 0, 20.0), 1.0);
  EXPECT_LE(WorstSpeed(track, 0), 3.0);
  EXPECT_GE(track.positions.col(0).minCoeff(), -1.0);
  EXPECT_LE(track.positions.col(0).maxCoeff(), 1.0);
}

TEST(LimitJointMotionTest, RefusesBadArguments) {
  JointTrajectory track = SteppingTrack();
  MotionBounds bounds = Bounds(3.0, 20.0);
  EXPECT_THROW(LimitJointMotion(&track, bounds, 0.0), std::invalid_argument);
  EXPECT_THROW(LimitJointMotion(&track, bounds, 1.5), std::invalid_argument);
  bounds.acceleration[1] = 0.0;
  EXPECT_THROW(LimitJointMotion(&track, bounds, 0.9), std::invalid_argument);
  bounds = Bounds(3.0, 20.0);
  bounds.velocity = Eigen::Vector3d(1.0, 1.0, 1.0);
  EXPECT_THROW(LimitJointMotion(&track, bounds, 0.9), std::invalid_argument);
  track.times_s[5] = track.times_s[4];
  EXPECT_THROW(LimitJointMotion(&track, Bounds(3.0, 20.0), 0.9), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
