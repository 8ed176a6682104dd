#include "core/motion/retarget.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "tests/core/motion/humanoid58_fixture.h"

namespace rehearse::core {
namespace {

const RobotModel& Humanoid() { return testing::Humanoid58(); }
const RetargetConfig& Config() { return testing::Humanoid58RetargetConfig(); }

// A "human" that is the robot itself: a slow two-arm gesture by humanoid58's own FK, written
// as a skeleton with the HumanML3D joint names the built-in map expects.
HumanMotion RobotAsHuman(int frames, double fps) {
  const RobotModel& model = Humanoid();
  const JointMap map = BuiltInJointMap("humanml3d");
  const std::vector<std::pair<std::string, std::string>> joint_marker = {
      {"pelvis", "waist"},
      {"spine3", "torso"},
      {"neck", "neck"},
      {"head", "head"},
      {"left_shoulder", "left_shoulder"},
      {"left_elbow", "left_elbow"},
      {"left_wrist", "left_wrist"},
      {"right_shoulder", "right_shoulder"},
      {"right_elbow", "right_elbow"},
      {"right_wrist", "right_wrist"},
      {"left_hip", "left_hip"},
      {"right_hip", "right_hip"}};
  HumanMotion motion;
  motion.fps = fps;
  motion.source = "robot_as_human";
  for (const auto& [joint, marker] : joint_marker) {
    motion.skeleton.names.push_back(joint);
    motion.skeleton.parents.push_back(motion.skeleton.names.size() == 1 ? -1 : 0);
  }
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  X_world_root.translation() = Eigen::Vector3d(0.3, -0.2, 0.93);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    Eigen::VectorXd q = model.default_positions();
    q[model.FindPosition("right_shoulder_pitch_joint")] = -0.8 - 0.4 * std::sin(t);
    q[model.FindPosition("right_elbow_pitch_joint")] = -1.0 + 0.3 * std::sin(1.3 * t);
    q[model.FindPosition("left_shoulder_roll_joint")] = 0.4 + 0.2 * std::sin(0.7 * t);
    q[model.FindPosition("left_elbow_pitch_joint")] = -0.6;
    q[model.FindPosition("waist_yaw_joint")] = 0.2 * std::sin(0.5 * t);
    const auto poses = ForwardKinematics(model, X_world_root, q);
    Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(joint_marker.size()));
    for (size_t j = 0; j < joint_marker.size(); ++j) {
      p.col(static_cast<Eigen::Index>(j)) =
          MarkerPosition(model, poses, model.FindMarker(joint_marker[j].second));
    }
    motion.positions_m.push_back(p);
  }
  return motion;
}

TEST(RetargetTest, RecoversTheRobotsOwnMotion) {
  const HumanMotion motion = RobotAsHuman(90, 30.0);
  const RetargetResult result =
      Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton));
  EXPECT_LT(result.mean_error_m, 0.01);
  ASSERT_EQ(result.segments.size(), 1u);
  EXPECT_EQ(result.segments[0].mode, GaitMode::kStanding);
  const JointTrajectory& out = result.trajectory;
  EXPECT_EQ(out.num_frames(), 90);
  EXPECT_EQ(out.num_joints(), 58);
  ASSERT_TRUE(out.base_poses.has_value());
  EXPECT_NEAR((*out.base_poses)[0].position_m.z(), 0.93, 1e-12);
  EXPECT_NEAR((*out.base_poses)[0].position_m.x(), 0.3, 1e-6);
}

TEST(RetargetTest, ResamplesToTheRequestedRate) {
  const HumanMotion motion = RobotAsHuman(61, 20.0);
  RetargetOptions options;
  options.fps = 30.0;
  const RetargetResult result =
      Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton), options);
  EXPECT_EQ(result.trajectory.num_frames(), 91);
  EXPECT_NEAR(result.trajectory.duration_s(), 3.0, 1e-9);
}

TEST(RetargetTest, RealMotionStaysWithinJointLimits) {
  const std::string path = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "third-party data absent: " << path;
  const HumanMotion motion = ReadHumanMotion(path);
  const RetargetResult result =
      Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton));
  const Eigen::VectorXd lower = Humanoid().lower_limits();
  const Eigen::VectorXd upper = Humanoid().upper_limits();
  for (int f = 0; f < result.trajectory.num_frames(); ++f) {
    for (int k = 0; k < Humanoid().num_positions(); ++k) {
      ASSERT_GE(result.trajectory.positions(f, k), lower[k] - 1e-9);
      ASSERT_LE(result.trajectory.positions(f, k), upper[k] + 1e-9);
    }
  }
  EXPECT_GE(result.segments.size(), 2u) << "the clip walks and turns";
  EXPECT_EQ(result.segments.back().last_frame, motion.num_frames() - 1);
}

TEST(RetargetTest, RefusesUnknownFileTypes) {
  EXPECT_THROW(ReadHumanMotion("motion.fbx"), std::runtime_error);
}

}  // namespace
}  // namespace rehearse::core
