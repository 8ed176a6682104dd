#include "sim/kinematic_checks.h"

#include <cmath>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"
#include "sim/link_hulls.h"

namespace rehearse::sim {
namespace {

using ::testing::HasSubstr;

std::shared_ptr<const core::RobotModel> Load(const std::string& path) {
  return core::LoadRobotModel(path).model;
}

std::shared_ptr<const core::RobotModel> Stick() {
  static const auto model = Load(std::string(REHEARSE_TESTDATA_DIR) + "/stick_robot.urdf");
  return model;
}

std::shared_ptr<const core::RobotModel> Humanoid() {
  static const auto model =
      Load(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return model;
}

// A 2-s motion at 30 fps; `pose` sets named joints at time t (the rest stay 0).
core::BoundTrajectory Motion(
    const core::RobotModel& model,
    const std::function<void(double, core::RobotModel const&, Eigen::VectorXd*)>& pose) {
  core::BoundTrajectory motion;
  const int frames = 61;
  motion.q.setZero(frames, model.num_positions());
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    motion.times_s.push_back(t);
    Eigen::VectorXd q = model.default_positions();
    pose(t, model, &q);
    motion.q.row(f) = q.transpose();
  }
  return motion;
}

void Set(const core::RobotModel& model, Eigen::VectorXd* q, const std::string& joint, double v) {
  const int k = model.FindPosition(joint);
  ASSERT_GE(k, 0) << joint;
  (*q)[k] = v;
}

std::vector<core::BasePose> Bases(int frames, double z) {
  std::vector<core::BasePose> bases(static_cast<size_t>(frames));
  for (auto& b : bases) b.position_m.z() = z;
  return bases;
}

TEST(MotionBasePosesTest, FeetRestOnTheFloorWithoutABaseTrajectory) {
  const auto model = Humanoid();
  const LinkHulls hulls(*model);
  const auto feet = FindFootLinks(*model, hulls, {});
  ASSERT_EQ(feet.size(), 2u);
  EXPECT_EQ(model->link(feet[0]).name, "left_ankle_roll_link");
  // A squat lowers the base; the feet stay on the floor.
  const auto motion = Motion(*model, [](double t, const core::RobotModel& m, Eigen::VectorXd* q) {
    for (const std::string side : {"left", "right"}) {
      Set(m, q, side + "_hip_pitch_joint", -0.5 * t);
      Set(m, q, side + "_knee_pitch_joint", 1.0 * t);
      Set(m, q, side + "_ankle_pitch_joint", -0.5 * t);
    }
  });
  const auto bases = MotionBasePoses(*model, hulls, feet, motion);
  EXPECT_NEAR(bases.front().translation().z(), 0.93, 1e-6) << "standing pelvis height";
  EXPECT_LT(bases.back().translation().z(), 0.85);
}

TEST(SelfCollisionCheckTest, StandingPassesArmThroughTorsoTrips) {
  const auto model = Humanoid();
  const SelfCollisionCheck check({});
  const auto still = Motion(*model, [](double, const core::RobotModel&, Eigen::VectorXd*) {});
  EXPECT_TRUE(check.Run({*model, still}).passed);

  const auto through = Motion(*model, [](double t, const core::RobotModel& m, Eigen::VectorXd* q) {
    Set(m, q, "left_elbow_pitch_joint", -1.57);
    Set(m, q, "left_shoulder_yaw_joint", -1.57 * std::min(1.0, t));
  });
  const core::CheckOutcome outcome = check.Run({*model, through});
  ASSERT_FALSE(outcome.passed);
  EXPECT_THAT(outcome.violations[0].subject, HasSubstr("waist_roll_link"));
  EXPECT_GT(outcome.violations[0].value, 0.005);

  core::SafetyConfig::SelfCollision allowed;
  for (const auto& v : outcome.violations) allowed.allowed_pairs.push_back(v.subject);
  EXPECT_TRUE(SelfCollisionCheck(allowed).Run({*model, through}).passed);
}

TEST(SelfCollisionCheckTest, RefusesMalformedAllowedPair) {
  core::SafetyConfig::SelfCollision params;
  params.allowed_pairs = {"just_one_link"};
  EXPECT_THROW(SelfCollisionCheck{params}, std::invalid_argument);
}

TEST(GroundCheckTest, ArmAboveTheFloorPassesArmIntoTheFloorTrips) {
  const auto model = Stick();
  const GroundCheck check({});
  // Hanging down, the arm's tip is 0.85 − 0.8 = 0.05 m above the floor.
  const auto hanging = Motion(*model, [](double, const core::RobotModel&, Eigen::VectorXd*) {});
  EXPECT_TRUE(check.Run({*model, hanging}).passed);

  // A base trajectory 10 cm lower sinks the foot and the arm into the floor.
  core::BoundTrajectory sunk = hanging;
  sunk.base_poses = Bases(sunk.num_frames(), -0.10);
  const core::CheckOutcome outcome = check.Run({*model, sunk});
  ASSERT_FALSE(outcome.passed);
  bool foot_below = false;
  bool arm_touches = false;
  for (const auto& v : outcome.violations) {
    foot_below = foot_below || (v.subject == "foot" && v.what == "below the floor");
    arm_touches = arm_touches || v.subject == "arm";
  }
  EXPECT_TRUE(foot_below);
  EXPECT_TRUE(arm_touches);
}

TEST(GroundCheckTest, NonFootLinkTouchingTheFloorTrips) {
  const auto model = Stick();
  // A base 4.8 cm low brings the arm tip within 2 mm of the floor; a generous penetration
  // tolerance keeps the sunk foot from failing, so the arm's touch is the only violation.
  core::SafetyConfig::Ground params;
  params.penetration_tolerance_m = 0.2;
  core::BoundTrajectory motion =
      Motion(*model, [](double, const core::RobotModel&, Eigen::VectorXd*) {});
  motion.base_poses = Bases(motion.num_frames(), -0.048);
  const core::CheckOutcome outcome = GroundCheck(params).Run({*model, motion});
  ASSERT_FALSE(outcome.passed);
  EXPECT_EQ(outcome.violations[0].subject, "arm");
  EXPECT_EQ(outcome.violations[0].what, "non-foot link touches the floor");
}

TEST(GroundCheckTest, RefusesUnknownFootLink) {
  core::SafetyConfig::Ground params;
  params.foot_links = {"hoof"};
  const auto model = Stick();
  const auto motion = Motion(*model, [](double, const core::RobotModel&, Eigen::VectorXd*) {});
  EXPECT_THROW(GroundCheck(params).Run({*model, motion}), std::invalid_argument);
}

TEST(BalanceCheckTest, ArmOverTheFootPassesArmFarOutTrips) {
  const auto model = Stick();
  const BalanceCheck check({}, {});
  // The arm hangs at y = 0.1, outside the 10-cm-wide foot: the CoM sits at y ≈ 0.04, inside.
  const auto hanging = Motion(*model, [](double, const core::RobotModel&, Eigen::VectorXd*) {});
  const core::CheckOutcome pass = check.Run({*model, hanging});
  EXPECT_TRUE(pass.passed);
  EXPECT_GT(pass.figures.at("min_support_margin_m"), 0.0);
  // Raised sideways (roll −90°), the 8-kg arm pulls the CoM to y ≈ 0.04 + 0.4·8/19 ≈ 0.21.
  const auto out = Motion(*model, [](double t, const core::RobotModel& m, Eigen::VectorXd* q) {
    Set(m, q, "shoulder_roll", -1.57 * std::min(1.0, t));
  });
  const core::CheckOutcome fail = check.Run({*model, out});
  ASSERT_FALSE(fail.passed);
  EXPECT_EQ(fail.violations[0].subject, "center_of_mass");
  EXPECT_LT(fail.violations[0].value, 0.0);
}

TEST(BalanceCheckTest, NoFootOnTheFloorTrips) {
  const auto model = Stick();
  core::BoundTrajectory lifted =
      Motion(*model, [](double, const core::RobotModel&, Eigen::VectorXd*) {});
  lifted.base_poses = Bases(lifted.num_frames(), 0.2);
  const core::CheckOutcome outcome = BalanceCheck({}, {}).Run({*model, lifted});
  ASSERT_FALSE(outcome.passed);
  EXPECT_EQ(outcome.violations[0].what, "no foot touches the floor");
}

}  // namespace
}  // namespace rehearse::sim
