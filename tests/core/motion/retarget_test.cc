#include "core/motion/retarget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/motion/bvh_reader.h"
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
  ASSERT_FALSE(Config().orientation_keys.empty());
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

// humanoid58's config with the orientation keys on these links removed.
RetargetConfig WithoutOrientationOf(const std::vector<std::string>& links) {
  RetargetConfig config = Config();
  std::erase_if(config.orientation_keys, [&](const OrientationKey& key) {
    return std::find(links.begin(), links.end(), Humanoid().link(key.link).name) != links.end();
  });
  return config;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           name;
  std::ofstream(path) << text;
  return path;
}

// A CMU-named stick skeleton (cm) standing as CMU's does at zero channels: arms hanging, the
// hands continuing the forearms. Channels per joint: Hips 6, every other joint 3 (Z X Y).
// Frames: the left elbow bent 60° forward, the left wrist twisting about the forearm by
// twist_deg · sin(f / 8): a rotation the joint positions cannot show.
std::string TwistingWristBvh(int frames, double twist_deg) {
  auto joint = [](const std::string& name, const std::string& offset, const std::string& inner) {
    return "JOINT " + name + "\n{\nOFFSET " + offset +
           "\nCHANNELS 3 Zrotation Xrotation Yrotation\n" + inner + "}\n";
  };
  auto end = [](const std::string& offset) { return "End Site\n{\nOFFSET " + offset + "\n}\n"; };
  const std::string arms =
      joint("LeftShoulder", "18 10 0",
            joint("LeftElbow", "0 -28 0", joint("LeftWrist", "0 -25 0", end("0 -15 0")))) +
      joint("RightShoulder", "-18 10 0",
            joint("RightElbow", "0 -28 0", joint("RightWrist", "0 -25 0", end("0 -15 0"))));
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n"
      "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n" +
      joint("LeftHip", "10 -8 0", end("0 -80 0")) + joint("RightHip", "-10 -8 0", end("0 -80 0")) +
      joint("Chest2", "0 40 0",
            joint("Neck", "0 15 0", joint("Head", "0 10 0", end("0 15 0"))) + arms) +
      "}\n";
  // 39 values: Hips 6, LeftHip 3, RightHip 3, Chest2 3, Neck 3, Head 3, LeftShoulder 3,
  // LeftElbow 3, LeftWrist 3, RightShoulder 3, RightElbow 3, RightWrist 3.
  std::ostringstream motion;
  motion << "MOTION\nFrames: " << frames << "\nFrame Time: 0.033333\n";
  for (int f = 0; f < frames; ++f) {
    std::vector<double> v(39, 0.0);
    v[1] = 92.0;
    v[24 + 1] = -60.0;                          // LeftElbow Xrotation: forearm forward
    v[27 + 2] = twist_deg * std::sin(f / 8.0);  // LeftWrist Yrotation: about the forearm
    for (const double x : v) motion << x << ' ';
    motion << '\n';
  }
  return text + motion.str();
}

// The robot-frame rotation of the twisting left wrist from its rest pose at frame f.
Eigen::Matrix3d TwistingWristRotation(int f, double twist_deg) {
  const Eigen::Matrix3d R_bvh =
      (Eigen::AngleAxisd(-60.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(twist_deg * std::sin(f / 8.0) * M_PI / 180.0, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  return YUpToRobotFrame() * R_bvh * YUpToRobotFrame().transpose();
}

// Largest angle (deg) between the output's left palm link and `expected` per frame.
double WorstLeftHandAngleDeg(const RetargetResult& result,
                             const std::vector<Eigen::Matrix3d>& expected) {
  const RobotModel& model = Humanoid();
  const int palm = model.FindLink("left_wrist_pitch_link");
  double worst = 0.0;
  for (int f = 0; f < result.trajectory.num_frames(); ++f) {
    const auto poses = ForwardKinematics(
        model, (*result.trajectory.base_poses)[static_cast<size_t>(f)].ToIsometry(),
        result.trajectory.positions.row(f).transpose());
    const Eigen::Matrix3d R = poses[static_cast<size_t>(palm)].linear();
    worst = std::max(
        worst,
        Eigen::AngleAxisd(R * expected[static_cast<size_t>(f)].transpose()).angle() * 180.0 / M_PI);
  }
  return worst;
}

TEST(RetargetTest, HandFollowsAWristTwistThePositionsCannotShow) {
  const int frames = 40;
  const double twist_deg = 60.0;
  const HumanMotion motion = ReadBvh(WriteTemp("twist.bvh", TwistingWristBvh(frames, twist_deg)));
  const JointMap map = DetectJointMap(motion.skeleton);
  ASSERT_EQ(map.name, "cmu");
  // The base stands facing +x (the skeleton faces BVH +z), so the expected world orientation
  // of the palm is the wrist's rotation from the rest pose times the palm at the rest pose.
  int left = -1;
  for (size_t o = 0; o < Config().orientation_keys.size(); ++o) {
    if (Humanoid().link(Config().orientation_keys[o].link).name == "left_wrist_pitch_link") {
      left = static_cast<int>(o);
    }
  }
  ASSERT_GE(left, 0) << "retarget.yaml has no left hand orientation";
  const Eigen::Matrix3d R_rest =
      RestPoseLinkOrientation(Config().orientation_keys[static_cast<size_t>(left)], Config(), map);
  std::vector<Eigen::Matrix3d> expected;
  for (int f = 0; f < frames; ++f) expected.push_back(TwistingWristRotation(f, twist_deg) * R_rest);

  const RetargetResult with = Retarget(motion, Humanoid(), Config(), map);
  const RetargetResult without =
      Retarget(motion, Humanoid(), WithoutOrientationOf({"left_wrist_pitch_link"}), map);
  const double worst_with = WorstLeftHandAngleDeg(with, expected);
  const double worst_without = WorstLeftHandAngleDeg(without, expected);
  std::printf("left palm vs the input's wrist: worst %.1f deg with the hand key, %.1f without\n",
              worst_with, worst_without);
  EXPECT_LT(worst_with, 5.0);
  EXPECT_GT(worst_without, 30.0);
  // The report measures the same thing.
  ASSERT_EQ(with.orientation_errors.size(), Config().orientation_keys.size());
  EXPECT_EQ(with.orientation_errors[static_cast<size_t>(left)].link, "left_wrist_pitch_link");
  EXPECT_LT(with.orientation_errors[static_cast<size_t>(left)].max_deg, 5.0);
  // Following the hand costs the key points next to nothing.
  EXPECT_LT(with.mean_error_m, without.mean_error_m + 0.005);
}

TEST(RetargetTest, TheSkeletonsRestPoseGivesThePalmsRestOrientation) {
  // All channels zero: the target is the palm's rest-pose orientation, and the robot reaches it.
  std::string text = TwistingWristBvh(10, 0.0);
  std::string zeros;
  for (int i = 0; i < 39; ++i) zeros += i == 1 ? "92 " : "0 ";
  text = text.substr(0, text.find("Frame Time"));
  text += "Frame Time: 0.033333\n";
  for (int f = 0; f < 10; ++f) text += zeros + "\n";
  const std::string path = WriteTemp("rest.bvh", text);
  const HumanMotion at_rest = ReadBvh(path);
  const JointMap map = DetectJointMap(at_rest.skeleton);
  const RetargetResult result = Retarget(at_rest, Humanoid(), Config(), map);
  const RobotModel& model = Humanoid();
  for (size_t o = 0; o < Config().orientation_keys.size(); ++o) {
    const OrientationKey& key = Config().orientation_keys[o];
    const Eigen::Matrix3d R_rest = RestPoseLinkOrientation(key, Config(), map);
    const int last = result.trajectory.num_frames() - 1;
    const auto poses = ForwardKinematics(
        model, (*result.trajectory.base_poses)[static_cast<size_t>(last)].ToIsometry(),
        result.trajectory.positions.row(last).transpose());
    const double angle_deg =
        Eigen::AngleAxisd(poses[static_cast<size_t>(key.link)].linear() * R_rest.transpose())
            .angle() *
        180.0 / M_PI;
    EXPECT_LT(angle_deg, 3.0) << model.link(key.link).name;
    EXPECT_LT(result.orientation_errors[o].max_deg, 3.0) << model.link(key.link).name;
  }
}

TEST(RetargetTest, TheCmuRestPoseIsTheRobotsNeutralPoseForTheHands) {
  // The derivation of the hands' rest offsets: CMU 131_01 at zero channels has its arms hanging,
  // fingers down and thumbs forward, as humanoid58's palms at q = 0. The hand frame (fingers,
  // thumb side) from the skeleton's finger and thumb offsets must equal the palm frame from the
  // robot's knuckle marker and thumb base, turned by the offset the config and map give.
  const std::string path = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/cmu/131_01.bvh";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "third-party data absent: " << path;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string hierarchy = text.str().substr(0, text.str().find("MOTION"));
  // One frame at the rest pose: as many zeros as the hierarchy has channels.
  int channels = 0;
  std::istringstream words(hierarchy);
  for (std::string word; words >> word;) {
    if (word == "CHANNELS") {
      int count = 0;
      words >> count;
      channels += count;
    }
  }
  const std::string rest_path = WriteTemp(
      "131_01_rest.bvh", hierarchy + "MOTION\nFrames: 1\nFrame Time: 0.0083333\n" + [&] {
        std::string zeros;
        for (int i = 0; i < channels; ++i) zeros += "0 ";
        return zeros + "\n";
      }());
  const HumanMotion rest = ReadBvh(rest_path);
  const JointMap map = DetectJointMap(rest.skeleton);
  ASSERT_EQ(map.name, "cmu");
  const RobotModel& model = Humanoid();
  const auto X_zero = ForwardKinematics(model, Eigen::Isometry3d::Identity(),
                                        Eigen::VectorXd::Zero(model.num_positions()));
  // Columns: fingers, thumb side (orthogonal to the fingers), their cross product.
  auto frame = [](const Eigen::Vector3d& fingers, const Eigen::Vector3d& thumb) {
    const Eigen::Vector3d x = fingers.normalized();
    const Eigen::Vector3d y = (thumb - thumb.dot(x) * x).normalized();
    Eigen::Matrix3d A;
    A << x, y, x.cross(y);
    return A;
  };
  for (const std::string side : {"left", "right"}) {
    const std::string hand = side == "left" ? "l" : "r";
    const std::string H = side == "left" ? "L" : "R";
    auto p = [&](const std::string& joint) {
      const int j = rest.skeleton.Find(joint);
      EXPECT_GE(j, 0) << joint;
      return Eigen::Vector3d(rest.positions_m[0].col(j));
    };
    // The arm hangs: elbow and wrist straight below the shoulder (no T-pose).
    const Eigen::Vector3d shoulder = p(side == "left" ? "LeftShoulder" : "RightShoulder");
    const Eigen::Vector3d wrist = p(side == "left" ? "LeftWrist" : "RightWrist");
    EXPECT_GT((shoulder - wrist).normalized().z(), 0.999) << side;
    const Eigen::Matrix3d A_human =
        frame(p(H + "Fingers") - p(hand + "hand"), p(H + "Thumb_end") - p(H + "Thumb"));
    const int palm = model.FindLink(side + "_wrist_pitch_link");
    const auto marker = [&](const std::string& name) {
      return MarkerPosition(model, X_zero, model.FindMarker(name));
    };
    const Eigen::Vector3d thumb_base =
        X_zero[static_cast<size_t>(model.FindLink(H + "_thumb_proximal_yaw_link"))].translation();
    const Eigen::Matrix3d A_robot = frame(marker(side + "_hand") - marker(side + "_wrist"),
                                          thumb_base - marker(side + "_wrist"));
    // The palm's orientation with the skeleton at rest, derived from the two hand frames.
    const Eigen::Matrix3d derived =
        A_human * A_robot.transpose() * X_zero[static_cast<size_t>(palm)].linear();
    const OrientationKey* key = nullptr;
    for (const OrientationKey& k : Config().orientation_keys) {
      if (k.link == palm) key = &k;
    }
    ASSERT_NE(key, nullptr) << side;
    const double angle_deg =
        Eigen::AngleAxisd(RestPoseLinkOrientation(*key, Config(), map) * derived.transpose())
            .angle() *
        180.0 / M_PI;
    EXPECT_LT(angle_deg, 1.0) << side;
  }
}

TEST(RetargetTest, PositionsOnlyInputIsUnchangedByTheHandKeys) {
  // HumanML3D has no rotations: the orientation keys change nothing and report nothing.
  const HumanMotion motion = RobotAsHuman(40, 20.0);
  ASSERT_FALSE(motion.orientations.has_value());
  const JointMap map = DetectJointMap(motion.skeleton);
  const RetargetResult with = Retarget(motion, Humanoid(), Config(), map);
  const RetargetResult without =
      Retarget(motion, Humanoid(),
               WithoutOrientationOf({"left_wrist_pitch_link", "right_wrist_pitch_link"}), map);
  EXPECT_TRUE(with.orientation_errors.empty());
  EXPECT_EQ(with.trajectory.positions, without.trajectory.positions);
  const std::string path = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "third-party data absent: " << path;
  const HumanMotion real = ReadHumanMotion(path);
  const JointMap real_map = DetectJointMap(real.skeleton);
  const RetargetResult real_with = Retarget(real, Humanoid(), Config(), real_map);
  const RetargetResult real_without =
      Retarget(real, Humanoid(),
               WithoutOrientationOf({"left_wrist_pitch_link", "right_wrist_pitch_link"}), real_map);
  EXPECT_TRUE(real_with.orientation_errors.empty());
  EXPECT_EQ(real_with.trajectory.positions, real_without.trajectory.positions);
}

TEST(RetargetTest, Cmu131HandsFollowTheInputWithoutLosingTheKeyPoints) {
  const std::string path = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/cmu/131_01.bvh";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "third-party data absent: " << path;
  const HumanMotion motion = ReadHumanMotion(path);
  const JointMap map = DetectJointMap(motion.skeleton);
  const RetargetResult with = Retarget(motion, Humanoid(), Config(), map);
  RetargetConfig measured_only = Config();
  for (OrientationKey& key : measured_only.orientation_keys) {
    if (Humanoid().link(key.link).name != "head_pitch_link") key.weight = 0.0;
  }
  const RetargetResult without = Retarget(motion, Humanoid(), measured_only, map);
  ASSERT_EQ(with.orientation_errors.size(), 3u);
  for (size_t o = 1; o < 3; ++o) {
    std::printf("%s: mean %.1f / max %.1f deg (measured only: %.1f / %.1f)\n",
                with.orientation_errors[o].link.c_str(), with.orientation_errors[o].mean_deg,
                with.orientation_errors[o].max_deg, without.orientation_errors[o].mean_deg,
                without.orientation_errors[o].max_deg);
    EXPECT_LT(with.orientation_errors[o].mean_deg, 30.0);
    EXPECT_GT(without.orientation_errors[o].mean_deg, 60.0);
  }
  EXPECT_LT(with.mean_error_m, without.mean_error_m + 0.002);
}

TEST(RetargetTest, RefusesUnknownFileTypes) {
  EXPECT_THROW(ReadHumanMotion("motion.fbx"), std::runtime_error);
}

}  // namespace
}  // namespace rehearse::core
