#include "core/safety/joint_checks.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/trajectory/joint_trajectory.h"
#include "tests/core/safety/test_robot.h"

namespace rehearse::core {
namespace {

using testing::MakeMotion;
using testing::MakeTwoJointRobot;

// A gentle sine within every limit: 0.5 rad amplitude at 0.2 Hz (peak 0.63 rad/s, 0.8 rad/s²).
Eigen::Vector2d Gentle(double t) {
  return {0.5 * std::sin(2 * M_PI * 0.2 * t), 0.05 + 0.02 * std::sin(2 * M_PI * 0.2 * t)};
}

TEST(JointPositionCheckTest, PassesWithinLimits) {
  const auto robot = MakeTwoJointRobot();
  const BoundTrajectory motion = MakeMotion(300, 30.0, Gentle);
  const CheckOutcome outcome = JointPositionCheck({}).Run({*robot, motion});
  EXPECT_TRUE(outcome.passed);
  EXPECT_TRUE(outcome.violations.empty());
}

TEST(JointPositionCheckTest, TripsPastTheLimitAndMergesTheRun) {
  const auto robot = MakeTwoJointRobot();
  // The hinge goes to 1.2 rad (limit 1.0) between about t = 0.8 s and 1.7 s.
  const BoundTrajectory motion = MakeMotion(
      90, 30.0, [](double t) { return Eigen::Vector2d(1.2 * std::sin(M_PI * t / 2.5), 0.05); });
  const CheckOutcome outcome = JointPositionCheck({}).Run({*robot, motion});
  ASSERT_FALSE(outcome.passed);
  ASSERT_EQ(outcome.violations.size(), 1u) << "consecutive frames form one violation";
  const Violation& v = outcome.violations[0];
  EXPECT_EQ(v.subject, "hinge");
  EXPECT_EQ(v.check, "joint_position");
  EXPECT_DOUBLE_EQ(v.limit, 1.0);
  EXPECT_NEAR(v.value, 1.2, 1e-3);
  EXPECT_NEAR(v.time_s, 1.25, 1.0 / 30.0) << "worst frame is the peak";
  EXPECT_LT(v.first_frame, v.frame);
  EXPECT_GT(v.last_frame, v.frame);
  EXPECT_EQ(v.unit, "rad");
}

TEST(JointPositionCheckTest, MarginTightensTheLimit) {
  const auto robot = MakeTwoJointRobot();
  const BoundTrajectory motion =
      MakeMotion(30, 30.0, [](double) { return Eigen::Vector2d(0.97, 0.05); });
  EXPECT_TRUE(JointPositionCheck({0.0}).Run({*robot, motion}).passed);
  const CheckOutcome outcome = JointPositionCheck({0.05}).Run({*robot, motion});
  ASSERT_FALSE(outcome.passed);
  EXPECT_DOUBLE_EQ(outcome.violations[0].limit, 0.95);
}

TEST(JointPositionCheckTest, PrismaticBelowLowerLimitInMetres) {
  const auto robot = MakeTwoJointRobot();
  const BoundTrajectory motion =
      MakeMotion(10, 30.0, [](double) { return Eigen::Vector2d(0.0, -0.01); });
  const CheckOutcome outcome = JointPositionCheck({}).Run({*robot, motion});
  ASSERT_EQ(outcome.violations.size(), 1u);
  EXPECT_EQ(outcome.violations[0].subject, "slide");
  EXPECT_EQ(outcome.violations[0].unit, "m");
}

TEST(JointVelocityCheckTest, PassesGentleAndTripsFastSwing) {
  const auto robot = MakeTwoJointRobot();
  EXPECT_TRUE(JointVelocityCheck({}).Run({*robot, MakeMotion(300, 30.0, Gentle)}).passed);
  // 0.9 rad amplitude at 1 Hz peaks at 5.65 rad/s against a 2 rad/s limit.
  const BoundTrajectory fast = MakeMotion(
      60, 30.0, [](double t) { return Eigen::Vector2d(0.9 * std::sin(2 * M_PI * t), 0.05); });
  const CheckOutcome outcome = JointVelocityCheck({}).Run({*robot, fast});
  ASSERT_FALSE(outcome.passed);
  EXPECT_EQ(outcome.violations[0].subject, "hinge");
  EXPECT_NEAR(std::abs(outcome.violations[0].value), 0.9 * 2 * M_PI, 0.2);
  EXPECT_DOUBLE_EQ(outcome.violations[0].limit, 2.0);
  EXPECT_GT(outcome.figures.at("max_fraction_of_limit"), 2.5);
}

TEST(JointVelocityCheckTest, ScaleAndOverrides) {
  const auto robot = MakeTwoJointRobot();
  // Peak 1.5 rad/s: passes at the limit, fails at half of it, passes with an override.
  const BoundTrajectory motion = MakeMotion(120, 60.0, [](double t) {
    return Eigen::Vector2d(1.5 / (2 * M_PI) * std::sin(2 * M_PI * t), 0.05);
  });
  EXPECT_TRUE(JointVelocityCheck({1.0, {}}).Run({*robot, motion}).passed);
  EXPECT_FALSE(JointVelocityCheck({0.5, {}}).Run({*robot, motion}).passed);
  EXPECT_TRUE(JointVelocityCheck({0.5, {{"hinge", 1.6}}}).Run({*robot, motion}).passed);
}

TEST(JointAccelerationCheckTest, UsesNonUniformTimes) {
  const auto robot = MakeTwoJointRobot();
  // q = t² has acceleration 2 everywhere, whatever the sampling.
  BoundTrajectory motion;
  motion.times_s = {0.0, 0.1, 0.15, 0.3, 0.32, 0.5};
  motion.q.resize(6, 2);
  for (int i = 0; i < 6; ++i) {
    const double t = motion.times_s[static_cast<size_t>(i)];
    motion.q.row(i) << t * t, 0.05;
  }
  SafetyConfig::JointAcceleration params;
  params.default_limit_rad_s2 = 2.01;
  EXPECT_TRUE(JointAccelerationCheck(params).Run({*robot, motion}).passed);
  params.default_limit_rad_s2 = 1.99;
  const CheckOutcome outcome = JointAccelerationCheck(params).Run({*robot, motion});
  ASSERT_FALSE(outcome.passed);
  EXPECT_NEAR(outcome.violations[0].value, 2.0, 1e-9);
  EXPECT_EQ(outcome.violations[0].first_frame, 1);
  EXPECT_EQ(outcome.violations[0].last_frame, 4);
}

TEST(JointAccelerationCheckTest, TripsOnAJump) {
  const auto robot = MakeTwoJointRobot();
  // A 0.3 rad step between two frames at 30 fps: 0.3·900 = 270 rad/s² at the step.
  const BoundTrajectory motion =
      MakeMotion(30, 30.0, [](double t) { return Eigen::Vector2d(t < 0.5 ? 0.0 : 0.3, 0.05); });
  const CheckOutcome outcome = JointAccelerationCheck({}).Run({*robot, motion});
  ASSERT_FALSE(outcome.passed);
  EXPECT_EQ(outcome.violations[0].subject, "hinge");
  EXPECT_GT(std::abs(outcome.violations[0].value), 200.0);
  EXPECT_TRUE(JointAccelerationCheck({}).Run({*robot, MakeMotion(300, 30.0, Gentle)}).passed);
}

TEST(ValidateJointOverridesTest, RefusesUnknownJoint) {
  const auto robot = MakeTwoJointRobot();
  EXPECT_NO_THROW(ValidateJointOverrides({{"hinge", 3.0}}, *robot, "joint_velocity.overrides"));
  EXPECT_THROW(ValidateJointOverrides({{"elbow", 3.0}}, *robot, "joint_velocity.overrides"),
               std::invalid_argument);
  EXPECT_THROW(ValidateJointOverrides({{"hinge", -1.0}}, *robot, "joint_velocity.overrides"),
               std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
