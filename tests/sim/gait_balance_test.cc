// The gate on a walk of the kinematic gait cycle (core/motion/gait_cycle.h): the dynamic
// balance criterion passes the gait and still trips on motions that would fall.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/motion/gait_cycle.h"
#include "core/robot/urdf_loader.h"
#include "core/trajectory/joint_trajectory.h"
#include "sim/checks.h"
#include "sim/kinematic_checks.h"
#include "sim/physics_replay.h"

namespace rehearse::sim {
namespace {

const core::RobotModel& Humanoid() {
  static const auto loaded =
      core::LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return *loaded.model;
}

constexpr double kFps = 30.0;

// 1 s standing, 4 s walking 1.4 m forward, 1 s standing, through the gait cycle.
core::BoundTrajectory GaitWalk(const core::GaitParameters& params) {
  const core::RobotModel& model = Humanoid();
  const int a = 30;
  const int b = 150;
  const int frames = 181;
  std::vector<core::BasePose> bases;
  for (int f = 0; f < frames; ++f) {
    const double t = std::clamp(f / kFps - 1.0, 0.0, 4.0);
    core::BasePose base;
    base.position_m << 0.35 * t, 0.0, 0.93;
    bases.push_back(base);
  }
  Eigen::MatrixXd q = model.default_positions().transpose().replicate(frames, 1);
  const std::vector<core::GaitSegment> segments = {
      {core::GaitMode::kStanding, 0, a - 1, 0.0, 0.0, 0},
      {core::GaitMode::kWalking, a, b, 0.35, 0.0, 0},
      {core::GaitMode::kStanding, b + 1, frames - 1, 0.0, 0.0, 0}};
  const core::GaitCycleResult result =
      core::ApplyGaitCycle(model, params, segments, kFps, &bases, &q);
  EXPECT_GE(result.steps.size(), 6u);
  core::BoundTrajectory motion;
  for (int f = 0; f < frames; ++f) motion.times_s.push_back(f / kFps);
  motion.q = q;
  motion.base_poses = bases;
  motion.source = "gait_walk";
  return motion;
}

core::CheckOutcome Balance(const core::BoundTrajectory& motion, double zmp_window_s = 0.1) {
  core::SafetyConfig::Balance params;
  params.zmp_window_s = zmp_window_s;
  return BalanceCheck(params, {}).Run({Humanoid(), motion});
}

TEST(GaitBalanceTest, TheGaitPassesTheDynamicCriterionButNotTheQuasiStaticOne) {
  const core::BoundTrajectory walk = GaitWalk({});
  const core::CheckOutcome dynamic = Balance(walk);
  EXPECT_TRUE(dynamic.passed) << dynamic.violations.size() << " violations, first at "
                              << (dynamic.violations.empty() ? 0.0 : dynamic.violations[0].time_s);
  EXPECT_GT(dynamic.figures.at("min_support_margin_m"), 0.0);
  ASSERT_FALSE(dynamic.notes.empty());
  EXPECT_NE(dynamic.notes.back().find("zero-moment point"), std::string::npos);
  std::printf("gait walk: dynamic balance min margin %.1f mm\n",
              1000.0 * dynamic.figures.at("min_support_margin_m"));
  // In single support the centre of mass swings only part of the way over the stance foot:
  // quasi-statically that is a fall, dynamically it is walking.
  const core::CheckOutcome quasi_static = Balance(walk, 0.0);
  ASSERT_FALSE(quasi_static.passed);
  EXPECT_EQ(quasi_static.violations[0].subject, "center_of_mass");
}

TEST(GaitBalanceTest, AGaitWithoutSwayTrips) {
  core::GaitParameters params;
  params.sway = false;  // the pelvis stays on the path between the feet
  const core::CheckOutcome outcome = Balance(GaitWalk(params));
  ASSERT_FALSE(outcome.passed);
  EXPECT_EQ(outcome.violations[0].subject, "zero_moment_point");
}

TEST(GaitBalanceTest, LeaningFarOutOnOneFootTrips) {
  // The same walk, but through one single support the base is held 12 cm out beyond the
  // stance foot, still and upright: the zero-moment point is the centre of mass, off the foot.
  core::BoundTrajectory walk = GaitWalk({});
  const int f0 = 44;  // inside the first single support (right foot down, 1.40-1.47 s)
  std::vector<core::BasePose>& bases = *walk.base_poses;
  const core::BasePose held = bases[static_cast<size_t>(f0)];
  for (int f = f0; f < f0 + 3; ++f) {
    bases[static_cast<size_t>(f)] = held;
    bases[static_cast<size_t>(f)].position_m.y() -= 0.12;
    walk.q.row(f) = walk.q.row(f0);
  }
  const core::CheckOutcome outcome = Balance(walk);
  EXPECT_FALSE(outcome.passed);
  // And a foot lifted with the centre of mass between the feet (assets' lift_foot.csv does
  // this over 2 s) trips both ways: at rest the zero-moment point is the centre of mass.
  core::BoundTrajectory lift = GaitWalk({});
  const core::RobotModel& model = Humanoid();
  for (int f = 0; f < lift.num_frames(); ++f) {
    (*lift.base_poses)[static_cast<size_t>(f)] = core::BasePose{};
    (*lift.base_poses)[static_cast<size_t>(f)].position_m << 0.0, 0.0, 0.90;
    Eigen::VectorXd q = model.default_positions();
    q[model.FindPosition("left_hip_pitch_joint")] = -0.4;
    q[model.FindPosition("left_knee_pitch_joint")] = 0.8;
    q[model.FindPosition("left_ankle_pitch_joint")] = -0.4;  // sole level, 3 cm up
    q[model.FindPosition("right_knee_pitch_joint")] = 0.3;
    q[model.FindPosition("right_hip_pitch_joint")] = -0.15;
    q[model.FindPosition("right_ankle_pitch_joint")] = -0.15;
    lift.q.row(f) = q.transpose();
  }
  EXPECT_FALSE(Balance(lift).passed);
  EXPECT_FALSE(Balance(lift, 0.0).passed);
}

TEST(GaitBalanceTest, RefusesANegativeZmpWindow) {
  core::SafetyConfig config;
  config.balance.zmp_window_s = -0.1;
  try {
    ValidateSafetyConfig(config, Humanoid());
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("balance.zmp_window_s"), std::string::npos);
  }
  config.balance.zmp_window_s = 0.0;
  EXPECT_NO_THROW(ValidateSafetyConfig(config, Humanoid()));
}

TEST(GaitBalanceTest, PhysicsReplayOfTheGait) {
  const core::BoundTrajectory walk = GaitWalk({});
  const core::CheckOutcome outcome =
      PhysicsReplayCheck(core::SafetyConfig::PhysicsReplay{}, {}).Run({Humanoid(), walk});
  std::printf(
      "gait walk physics replay: %s, max assist force %.0f N, mean %.0f N, torque %.0f N m,"
      " tracking %.3f rad\n",
      outcome.passed ? "pass" : "fail", outcome.figures.at("max_assist_force_n"),
      outcome.figures.at("mean_assist_force_n"), outcome.figures.at("max_assist_torque_nm"),
      outcome.figures.at("max_tracking_error_rad"));
  EXPECT_TRUE(outcome.passed) << (outcome.violations.empty() ? "" : outcome.violations[0].what);
}

}  // namespace
}  // namespace rehearse::sim
