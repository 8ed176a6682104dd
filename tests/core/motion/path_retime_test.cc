#include "core/motion/path_retime.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace rehearse::core {
namespace {

constexpr double kFps = 30.0;

struct Path {
  std::vector<BasePose> bases;
  std::vector<GaitSegment> segments;
};

// `stand_before` s standing, `move_s` s along xy(t) (and heading yaw(t)), `stand_after` s
// standing at the end of it; segments given.
Path MakePath(double stand_before, double move_s, double stand_after,
              const std::function<Eigen::Vector3d(double)>& xy_yaw) {
  Path path;
  const int a = static_cast<int>(std::lround(stand_before * kFps));
  const int b = a + static_cast<int>(std::lround(move_s * kFps));
  const int frames = b + 1 + static_cast<int>(std::lround(stand_after * kFps));
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d p = xy_yaw(std::clamp(f / kFps - stand_before, 0.0, move_s));
    BasePose base;
    base.position_m << p.x(), p.y(), 0.93;
    base.orientation = Eigen::AngleAxisd(p.z(), Eigen::Vector3d::UnitZ());
    path.bases.push_back(base);
  }
  if (a > 0) path.segments.push_back({GaitMode::kStanding, 0, a - 1, 0.0, 0.0, 0});
  path.segments.push_back({GaitMode::kWalking, a, std::min(b, frames - 1), 0.0, 0.0, 0});
  if (b + 1 < frames)
    path.segments.push_back({GaitMode::kStanding, b + 1, frames - 1, 0.0, 0.0, 0});
  return path;
}

Eigen::Vector3d Forward(double v, double t) { return {v * t, 0.0, 0.0}; }

// Largest speed over the floor between frames `step` apart (m/s).
double FastestSpeed(const std::vector<BasePose>& bases, int step) {
  double fastest = 0.0;
  for (size_t f = static_cast<size_t>(step); f < bases.size(); ++f) {
    const double d = (bases[f].position_m - bases[f - static_cast<size_t>(step)].position_m).norm();
    fastest = std::max(fastest, d * kFps / step);
  }
  return fastest;
}

TEST(PathRetimeTest, APathWithinTheLimitsIsLeftAlone) {
  Path path = MakePath(1.0, 3.0, 1.0, [](double t) { return Forward(0.4, t); });
  const std::vector<BasePose> before = path.bases;
  const PathRetiming timing = RetimeBasePath(path.segments, kFps, {}, &path.bases);
  EXPECT_FALSE(timing.retimed);
  EXPECT_LT(timing.worst_demand, 1.0);
  ASSERT_EQ(timing.segments.size(), path.segments.size());
  for (size_t s = 0; s < path.segments.size(); ++s) {
    EXPECT_EQ(timing.segments[s].first_frame, path.segments[s].first_frame);
    EXPECT_EQ(timing.source_segment[s], static_cast<int>(s));
  }
  for (size_t f = 0; f < before.size(); ++f) {
    EXPECT_EQ(path.bases[f].position_m, before[f].position_m);
    EXPECT_DOUBLE_EQ(timing.source_frame[f], static_cast<double>(f));
  }
}

TEST(PathRetimeTest, AFastWalkIsWalkedBehindAtTheRobotsPaceAndCaughtUpWhileTheHumanStands) {
  // 1.2 m/s for 2 s (2.4 m), then 5 s standing: the robot walks at 0.6 m/s, about 4 s.
  Path path = MakePath(1.0, 2.0, 5.0, [](double t) { return Forward(1.2, t); });
  const std::vector<BasePose> human = path.bases;
  const PathRetiming timing = RetimeBasePath(path.segments, kFps, {}, &path.bases);
  ASSERT_TRUE(timing.retimed);
  EXPECT_NEAR(timing.worst_demand, 2.0, 0.05);
  // Never ahead of the human, never faster than the limit (over a tenth of a second).
  for (size_t f = 0; f < human.size(); ++f) {
    EXPECT_LE(timing.source_frame[f], static_cast<double>(f) + 1e-9);
    EXPECT_LE(path.bases[f].position_m.x(), human[f].position_m.x() + 1e-9);
  }
  EXPECT_LT(FastestSpeed(path.bases, 3), 0.6 * 1.05);
  EXPECT_GT(FastestSpeed(path.bases, 3), 0.6 * 0.9);
  EXPECT_GT(timing.max_lag_s, 1.5);
  EXPECT_GT(timing.max_lag_m, 1.0);
  // Caught up: the same end, and the robot's walk lasts about twice the human's.
  EXPECT_NEAR(path.bases.back().position_m.x(), 2.4, 1e-9);
  EXPECT_NEAR(timing.end_short_m, 0.0, 1e-9);
  ASSERT_EQ(timing.segments.size(), 3u);
  EXPECT_EQ(timing.segments[1].mode, GaitMode::kWalking);
  const double robot_walk_s =
      (timing.segments[1].last_frame - timing.segments[1].first_frame + 1) / kFps;
  EXPECT_GT(robot_walk_s, 3.5);
  EXPECT_LT(robot_walk_s, 4.6);
  EXPECT_EQ(timing.segments[2].last_frame, static_cast<int>(human.size()) - 1);
}

TEST(PathRetimeTest, AWalkStillGoingAtTheEndStopsShortAndStandsForTheHold) {
  Path path = MakePath(1.0, 4.0, 0.0, [](double t) { return Forward(1.0, t); });
  const PathRetiming timing = RetimeBasePath(path.segments, kFps, {}, &path.bases);
  ASSERT_TRUE(timing.retimed);
  EXPECT_GT(timing.end_short_m, 1.0);
  EXPECT_GT(timing.end_lag_s, 1.0);
  ASSERT_GE(timing.segments.size(), 3u);
  EXPECT_EQ(timing.segments.back().mode, GaitMode::kStanding);
  EXPECT_EQ(timing.source_segment.back(), -1);
  // Still over the hold (0.4 s) at the end.
  const int frames = static_cast<int>(path.bases.size());
  const Eigen::Vector3d last = path.bases.back().position_m;
  for (int f = frames - 12; f < frames; ++f) {
    EXPECT_NEAR((path.bases[static_cast<size_t>(f)].position_m - last).norm(), 0.0, 1e-9);
  }
}

TEST(PathRetimeTest, AMotionStartingOnTheMoveWaitsForTheHoldFirst) {
  Path path = MakePath(0.0, 3.0, 2.0, [](double t) { return Forward(0.4, t); });
  const PathRetiming timing = RetimeBasePath(path.segments, kFps, {}, &path.bases);
  ASSERT_TRUE(timing.retimed);
  ASSERT_GE(timing.segments.size(), 2u);
  EXPECT_EQ(timing.segments[0].mode, GaitMode::kStanding);
  EXPECT_EQ(timing.source_segment[0], -1);
  EXPECT_EQ(timing.segments[0].last_frame, 11);
  for (int f = 0; f < 12; ++f) {
    EXPECT_NEAR(path.bases[static_cast<size_t>(f)].position_m.x(), 0.0, 1e-9);
  }
  // Caught up in the standing at the end.
  EXPECT_NEAR(path.bases.back().position_m.x(), 1.2, 1e-9);
}

TEST(PathRetimeTest, SidewaysAndTurningShareTheBudget) {
  // 0.3 m/s is within the forward limit but not the sideways one (0.2 m/s).
  Path forward = MakePath(1.0, 3.0, 2.0, [](double t) { return Forward(0.3, t); });
  EXPECT_FALSE(RetimeBasePath(forward.segments, kFps, {}, &forward.bases).retimed);
  Path sideways = MakePath(1.0, 3.0, 2.0, [](double t) { return Eigen::Vector3d(0, 0.3 * t, 0); });
  const PathRetiming side = RetimeBasePath(sideways.segments, kFps, {}, &sideways.bases);
  EXPECT_TRUE(side.retimed);
  EXPECT_NEAR(side.worst_demand, 1.5, 0.05);
  EXPECT_LT(FastestSpeed(sideways.bases, 3), 0.2 * 1.05);
  // 0.4 m/s forward while turning at 0.4 rad/s: 0.4/0.6 + 0.4/0.8 > 1.
  Path arc = MakePath(1.0, 3.0, 2.0, [](double t) {
    return Eigen::Vector3d(std::sin(0.4 * t), 1.0 - std::cos(0.4 * t), 0.4 * t);
  });
  const PathRetiming turning = RetimeBasePath(arc.segments, kFps, {}, &arc.bases);
  EXPECT_TRUE(turning.retimed);
  EXPECT_NEAR(turning.worst_demand, 0.4 / 0.6 + 0.4 / 0.8, 0.05);
}

TEST(PathRetimeTest, RefusesBadArguments) {
  Path path = MakePath(1.0, 1.0, 1.0, [](double t) { return Forward(0.4, t); });
  PathRetimeLimits limits;
  limits.max_speed_m_s = 0.0;
  EXPECT_THROW(RetimeBasePath(path.segments, kFps, limits, &path.bases), std::invalid_argument);
  limits = {};
  limits.catch_up_rate = 0.5;
  EXPECT_THROW(RetimeBasePath(path.segments, kFps, limits, &path.bases), std::invalid_argument);
  EXPECT_THROW(RetimeBasePath(path.segments, 0.0, {}, &path.bases), std::invalid_argument);
  std::vector<GaitSegment> short_segments = path.segments;
  short_segments.back().last_frame -= 1;
  EXPECT_THROW(RetimeBasePath(short_segments, kFps, {}, &path.bases), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
