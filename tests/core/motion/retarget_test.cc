#include "core/motion/retarget.h"

#include <cmath>
#include <cstdio>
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

// Every coordinate within its position limits and every frame-to-frame step within its URDF
// velocity limit.
void ExpectWithinPositionAndVelocityLimits(const JointTrajectory& out) {
  const Eigen::VectorXd lower = Humanoid().lower_limits();
  const Eigen::VectorXd upper = Humanoid().upper_limits();
  const Eigen::VectorXd velocity = Humanoid().velocity_limits();
  ASSERT_EQ(out.num_joints(), Humanoid().num_positions());
  for (int f = 0; f < out.num_frames(); ++f) {
    for (int k = 0; k < out.num_joints(); ++k) {
      ASSERT_GE(out.positions(f, k), lower[k]) << out.joint_names[static_cast<size_t>(k)];
      ASSERT_LE(out.positions(f, k), upper[k]) << out.joint_names[static_cast<size_t>(k)];
      if (f == 0) continue;
      const double dt =
          out.times_s[static_cast<size_t>(f)] - out.times_s[static_cast<size_t>(f - 1)];
      ASSERT_LE(std::abs(out.positions(f, k) - out.positions(f - 1, k)) / dt,
                velocity[k] * (1.0 + 1e-9))
          << out.joint_names[static_cast<size_t>(k)] << " at frame " << f;
    }
  }
}

TEST(RetargetTest, GeneticSearchIsSeededAndDoesNotLoseAccuracy) {
  const HumanMotion motion = RobotAsHuman(60, 30.0);
  const JointMap map = DetectJointMap(motion.skeleton);
  // Targets the IK meets exactly need no search; a shorter robot arm (scaled lengths come from
  // the robot, so offset the human wrist instead) leaves residuals for it.
  HumanMotion off = motion;
  const int wrist = off.skeleton.Find("right_wrist");
  for (Eigen::Matrix3Xd& p : off.positions_m) p.col(wrist) += Eigen::Vector3d(0.0, -0.04, 0.03);
  const RetargetResult a = Retarget(off, Humanoid(), Config(), map);
  const RetargetResult b = Retarget(off, Humanoid(), Config(), map);
  RetargetConfig other_seed = Config();
  other_seed.seed = 99;
  const RetargetResult c = Retarget(off, Humanoid(), other_seed, map);
  RetargetConfig no_ga = Config();
  no_ga.ga.enabled = false;
  const RetargetResult d = Retarget(off, Humanoid(), no_ga, map);

  ASSERT_TRUE(a.ga.enabled);
  EXPECT_EQ(a.trajectory.positions, b.trajectory.positions);
  EXPECT_NE(a.trajectory.positions, c.trajectory.positions);
  EXPECT_EQ(a.ga.stages, (std::vector<std::string>{"body", "elbow", "wrist"}));
  EXPECT_GT(a.ga.frames_searched, 0);
  EXPECT_GT(a.ga.evaluations, 0);
  for (size_t s = 0; s < a.ga.stages.size(); ++s) {
    EXPECT_LE(a.ga.mean_f_after[s], a.ga.mean_f_before[s] + 1e-12) << a.ga.stages[s];
  }
  EXPECT_LT(a.ga.mean_f_after.back(), a.ga.mean_f_before.front());
  EXPECT_LE(a.mean_error_m, d.mean_error_m + 1e-3);
  EXPECT_FALSE(d.ga.enabled);
  EXPECT_EQ(d.ga.evaluations, 0);
  ExpectWithinPositionAndVelocityLimits(a.trajectory);
}

// 60 frames at 30 fps of humanoid58's own motion whose right arm jumps straight forward at
// frame 30: beyond human speed.
HumanMotion ArmJumpingForward() {
  HumanMotion motion = RobotAsHuman(60, 30.0);
  const int elbow = motion.skeleton.Find("right_elbow");
  const int wrist = motion.skeleton.Find("right_wrist");
  const int shoulder = motion.skeleton.Find("right_shoulder");
  for (int f = 30; f < 60; ++f) {
    Eigen::Matrix3Xd& p = motion.positions_m[static_cast<size_t>(f)];
    p.col(elbow) = p.col(shoulder) + Eigen::Vector3d(0.25, 0.0, 0.0);
    p.col(wrist) = p.col(shoulder) + Eigen::Vector3d(0.5, 0.0, 0.0);
  }
  return motion;
}

TEST(RetargetTest, AJumpInTheInputIsSpreadAtTheAllowedSpeedAndReported) {
  // The arm swings from one side to the other within a frame: beyond human speed, so the
  // joint-speed pass acts, and says so.
  HumanMotion motion = ArmJumpingForward();
  const RetargetResult result =
      Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton));
  EXPECT_GT(result.speed_limit.frames_limited, 0);
  EXPECT_GT(result.speed_limit.worst_ratio, 1.0);
  EXPECT_FALSE(result.speed_limit.joints.empty());
  bool noted = false;
  for (const std::string& note : result.notes) noted |= note.find("joint-speed pass") == 0;
  EXPECT_TRUE(noted);
  ExpectWithinPositionAndVelocityLimits(result.trajectory);
}

// Largest |second finite difference| / limit over every coordinate, as the gate computes it.
double WorstAcceleration(const JointTrajectory& out, double limit) {
  double worst = 0.0;
  for (Eigen::Index k = 0; k < out.num_joints(); ++k) {
    worst = std::max(worst, WorstAccelerationRatio(out, k, limit));
  }
  return worst;
}

TEST(RetargetTest, AJumpMeetsTheGatesAccelerationLimitWhenGiven) {
  // A limit stricter than the gate's default (which the speed pass and the smoothing already
  // meet at 30 fps here), so that the acceleration pass has to act.
  HumanMotion motion = ArmJumpingForward();
  const JointMap map = DetectJointMap(motion.skeleton);
  const RetargetResult plain = Retarget(motion, Humanoid(), Config(), map);
  EXPECT_GT(WorstAcceleration(plain.trajectory, 40.0), 1.0);  // the speed pass and smoothing alone
  EXPECT_FALSE(plain.motion_limit_run);
  RetargetOptions options;
  options.acceleration_limits = Eigen::VectorXd::Constant(Humanoid().num_positions(), 40.0);
  const RetargetResult limited = Retarget(motion, Humanoid(), Config(), map, options);
  EXPECT_TRUE(limited.motion_limit_run);
  EXPECT_FALSE(limited.motion_limit.joints.empty());
  EXPECT_GT(limited.motion_limit.worst_acceleration_ratio_before, 1.0);
  EXPECT_LE(WorstAcceleration(limited.trajectory, 40.0), 1.0);
  ExpectWithinPositionAndVelocityLimits(limited.trajectory);
  bool noted = false;
  for (const std::string& note : limited.notes) noted |= note.find("acceleration pass") == 0;
  EXPECT_TRUE(noted);
  // Still the motion: the arm gets there, a few frames later.
  EXPECT_LT(limited.mean_error_m, plain.mean_error_m + 0.02);
  options.acceleration_limits.resize(3);
  EXPECT_THROW(Retarget(motion, Humanoid(), Config(), map, options), std::invalid_argument);
}

TEST(RetargetTest, TheBaseHeadingDoesNotFollowTheHipsSwing) {
  // The hips swing ±0.3 rad at 3 Hz about the pelvis while the walker goes straight on: the
  // base turns no faster than 3 rad/s and accelerates its turn by no more than 15 rad/s².
  HumanMotion motion = RobotAsHuman(90, 30.0);
  const int pelvis = motion.skeleton.Find("pelvis");
  const int left_hip = motion.skeleton.Find("left_hip");
  const int right_hip = motion.skeleton.Find("right_hip");
  for (int f = 0; f < 90; ++f) {
    Eigen::Matrix3Xd& p = motion.positions_m[static_cast<size_t>(f)];
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.3 * std::sin(2.0 * M_PI * 3.0 * f / 30.0), Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    for (const int hip : {left_hip, right_hip}) {
      p.col(hip) = p.col(pelvis) + R * (p.col(hip) - p.col(pelvis));
    }
  }
  RetargetOptions options;
  const RetargetResult result =
      Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton), options);
  ASSERT_TRUE(result.trajectory.base_poses.has_value());
  std::vector<double> yaw;
  for (const BasePose& base : *result.trajectory.base_poses) {
    const Eigen::Matrix3d R = base.orientation.toRotationMatrix();
    yaw.push_back(std::atan2(R(1, 0), R(0, 0)));
  }
  const double dt = 1.0 / 30.0;
  double worst_rate = 0.0;
  double worst_acceleration = 0.0;
  for (size_t f = 1; f < yaw.size(); ++f) {
    const double rate = std::remainder(yaw[f] - yaw[f - 1], 2.0 * M_PI) / dt;
    worst_rate = std::max(worst_rate, std::abs(rate));
    if (f + 1 < yaw.size()) {
      const double next = std::remainder(yaw[f + 1] - yaw[f], 2.0 * M_PI) / dt;
      worst_acceleration = std::max(worst_acceleration, std::abs(next - rate) / dt);
    }
  }
  EXPECT_LE(worst_rate, 3.0 + 1e-6);
  EXPECT_LE(worst_acceleration, 15.0 + 1e-6);
  // The raw hip line turns at up to 0.3 · 2π · 3 ≈ 5.7 rad/s: without the limits the base
  // would follow it.
  options.base_heading_smoothing_s = 0.0;
  options.base_yaw_rate_limit_rad_s = 0.0;
  const RetargetResult raw =
      Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton), options);
  double raw_rate = 0.0;
  for (size_t f = 1; f < raw.trajectory.base_poses->size(); ++f) {
    const Eigen::Matrix3d R0 = (*raw.trajectory.base_poses)[f - 1].orientation.toRotationMatrix();
    const Eigen::Matrix3d R1 = (*raw.trajectory.base_poses)[f].orientation.toRotationMatrix();
    raw_rate = std::max(raw_rate, Eigen::AngleAxisd(R1 * R0.transpose()).angle() / dt);
  }
  EXPECT_GT(raw_rate, 3.0);
}

TEST(RetargetTest, RealClipsStayWithinPositionAndVelocityLimits) {
  const std::string shared = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/";
  bool any = false;
  for (const std::string name : {"humanml3d/012314.npy", "cmu/131_01.bvh"}) {
    const std::string path = shared + name;
    if (!std::filesystem::exists(path)) {
      std::printf("skipping %s: third-party data absent\n", path.c_str());
      continue;
    }
    any = true;
    HumanMotion motion = ReadHumanMotion(path);
    // The first 400 frames of the 120-fps CMU clip hold its worst IK basin change (near 2.5 s).
    if (motion.num_frames() > 400) motion.positions_m.resize(400);
    const RetargetResult result =
        Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton));
    SCOPED_TRACE(name);
    ExpectWithinPositionAndVelocityLimits(result.trajectory);
    EXPECT_LT(result.mean_error_m, 0.05);
    // With the gate's acceleration limit given, the output meets it too (CMU 131_01 changes
    // IK basin at 1.8-1.9 s with up to 236 rad/s² without the pass).
    RetargetOptions options;
    options.acceleration_limits = Eigen::VectorXd::Constant(Humanoid().num_positions(), 150.0);
    const RetargetResult limited =
        Retarget(motion, Humanoid(), Config(), DetectJointMap(motion.skeleton), options);
    ExpectWithinPositionAndVelocityLimits(limited.trajectory);
    EXPECT_LE(WorstAcceleration(limited.trajectory, 150.0), 1.0);
    EXPECT_LT(limited.mean_error_m, 0.05);
  }
  if (!any) GTEST_SKIP() << "third-party data absent under " << shared;
}

TEST(RetargetTest, HeadFollowsTheInputsHeadRotation) {
  // The robot as a human whose head turns and nods; the head key point barely moves with head
  // yaw, so only the rotation the input gives shows it.
  const RobotModel& model = Humanoid();
  HumanMotion motion = RobotAsHuman(30, 30.0);
  const int head_joint = motion.skeleton.Find("head");
  const int head_link = model.FindLink("head_pitch_link");
  ASSERT_EQ(Config().orientation_keys.size(), 1u);
  ASSERT_EQ(Config().orientation_keys[0].link, head_link);
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  X_world_root.translation() = Eigen::Vector3d(0.3, -0.2, 0.93);
  std::vector<double> yaw_truth;
  motion.orientations.emplace();
  for (int f = 0; f < motion.num_frames(); ++f) {
    Eigen::VectorXd q = model.default_positions();
    const double yaw = 0.6 * std::sin(f / 10.0);
    yaw_truth.push_back(yaw);
    q[model.FindPosition("head_yaw_joint")] = yaw;
    q[model.FindPosition("head_pitch_joint")] = 0.2;
    const auto poses = ForwardKinematics(model, X_world_root, q);
    // Rest pose upright and facing forward; the readers give M · R.
    std::vector<Eigen::Quaterniond> rotations(static_cast<size_t>(motion.skeleton.num_joints()),
                                              Eigen::Quaterniond(YUpToRobotFrame()));
    rotations[static_cast<size_t>(head_joint)] =
        Eigen::Quaterniond(poses[static_cast<size_t>(head_link)].linear() * YUpToRobotFrame());
    motion.orientations->push_back(rotations);
  }
  const RetargetResult with = Retarget(motion, model, Config(), DetectJointMap(motion.skeleton));
  HumanMotion positions_only = motion;
  positions_only.orientations.reset();
  const RetargetResult without =
      Retarget(positions_only, model, Config(), DetectJointMap(positions_only.skeleton));
  const int yaw_k = model.FindPosition("head_yaw_joint");
  double error_with = 0.0;
  double error_without = 0.0;
  for (int f = 0; f < motion.num_frames(); ++f) {
    error_with = std::max(error_with, std::abs(with.trajectory.positions(f, yaw_k) -
                                               yaw_truth[static_cast<size_t>(f)]));
    error_without = std::max(error_without, std::abs(without.trajectory.positions(f, yaw_k) -
                                                     yaw_truth[static_cast<size_t>(f)]));
  }
  EXPECT_LT(error_with, 0.1);
  EXPECT_GT(error_without, 0.3);
}

TEST(RetargetTest, RefusesUnknownFileTypes) {
  EXPECT_THROW(ReadHumanMotion("motion.fbx"), std::runtime_error);
}

}  // namespace
}  // namespace rehearse::core
