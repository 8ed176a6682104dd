#include "core/motion/shape_adaptation.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/motion/bvh_reader.h"
#include "core/motion/npy_reader.h"
#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "tests/core/motion/humanoid58_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

const RobotModel& Humanoid() { return testing::Humanoid58(); }
const RetargetConfig& Config() { return testing::Humanoid58RetargetConfig(); }

std::string ConfigError(const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                           "_retarget.yaml";
  std::ofstream(path) << text;
  try {
    LoadRetargetConfig(path, Humanoid());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a refusal of:\n" << text;
  return {};
}

// Robot key points at configuration q (3 × K), root at the origin.
Eigen::Matrix3Xd RobotKeyPoints(const Eigen::VectorXd& q) {
  const auto poses = ForwardKinematics(Humanoid(), Eigen::Isometry3d::Identity(), q);
  Eigen::Matrix3Xd points(3, static_cast<Eigen::Index>(Config().key_points.size()));
  for (size_t i = 0; i < Config().key_points.size(); ++i) {
    points.col(static_cast<Eigen::Index>(i)) =
        MarkerPosition(Humanoid(), poses, Config().key_points[i].robot_marker);
  }
  return points;
}

TEST(RetargetConfigTest, ShippedConfigResolvesAgainstTheRobot) {
  const RetargetConfig& config = Config();
  ASSERT_EQ(config.key_points.size(), 10u);
  EXPECT_EQ(config.key_points[0].name, "pelvis");
  EXPECT_EQ(config.key_points[0].parent, -1);
  EXPECT_EQ(config.key_points[static_cast<size_t>(config.Find("left_wrist"))].parent,
            config.Find("left_elbow"));
  EXPECT_EQ(config.ik_joints.size(), 20u);
}

TEST(RetargetConfigTest, RefusesMalformedConfigs) {
  EXPECT_THAT(ConfigError("key_points:\n  - {name: pelvis, parent: \"\", robot_marker: pelvis}\n"
                          "  - {name: head, parent: neck, robot_marker: head}\nik_joints: []\n"),
              HasSubstr(":3: key point 'head': parent 'neck' is not an earlier key point"));
  EXPECT_THAT(ConfigError("key_points:\n  - {name: pelvis, parent: \"\", robot_marker: tail}\n"
                          "ik_joints: []\n"),
              HasSubstr(":2: key point 'pelvis': robot 'humanoid58' has no marker 'tail'"));
  EXPECT_THAT(ConfigError("key_points:\n  - {name: pelvis, parent: \"\", robot_marker: pelvis}\n"
                          "ik_joints: [tail_joint]\n"),
              HasSubstr(":3: ik_joints: 'tail_joint' is not a moving joint"));
  EXPECT_THAT(ConfigError("key_points:\n  - {name: pelvis, parent: \"\", robot_marker: pelvis, "
                          "colour: red}\nik_joints: []\n"),
              HasSubstr("unknown key 'colour'"));
  EXPECT_THAT(ConfigError("keypoints: []\n"), HasSubstr("unknown key 'keypoints'"));
}

TEST(RetargetConfigTest, ShippedGeneticSearchSettings) {
  const RetargetConfig& config = Config();
  EXPECT_TRUE(config.ga.enabled);
  EXPECT_EQ(config.seed, 1u);
  ASSERT_EQ(config.ga.stages.size(), 3u);
  EXPECT_EQ(config.ga.stages[0].name, "body");
  EXPECT_EQ(config.ga.stages[0].joints.size(), 6u);
  EXPECT_EQ(config.ga.stages[1].joints.size(), 6u);
  EXPECT_EQ(config.ga.stages[2].joints.size(), 8u);
  EXPECT_DOUBLE_EQ(config.ga.stages[2].threshold, 0.001);
  EXPECT_EQ(config.ga.population, 16);
}

TEST(RetargetConfigTest, RefusesMalformedGeneticSearchSettings) {
  const std::string head =
      "key_points:\n  - {name: pelvis, parent: \"\", robot_marker: pelvis}\nik_joints: []\n";
  EXPECT_THAT(ConfigError(head + "ga:\n  population: 2\n"),
              HasSubstr(":5: key 'ga.population': expected an integer >= 4, found '2'"));
  EXPECT_THAT(ConfigError(head + "ga:\n  mutation_rad: -1\n"),
              HasSubstr(":5: key 'ga.mutation_rad': expected a number > 0"));
  EXPECT_THAT(ConfigError(head + "ga:\n  popsize: 8\n"), HasSubstr("unknown key 'popsize'"));
  EXPECT_THAT(ConfigError(head + "ga:\n  stages:\n    - {name: body, joints: [tail_joint]}\n"),
              HasSubstr(":6: ga stage 'body': 'tail_joint' is not a moving joint"));
  EXPECT_THAT(ConfigError(head + "seed: minus one\n"),
              HasSubstr(":4: key 'seed': expected a non-negative integer"));
  // Accepted: a partial block keeps the other defaults.
  const std::string path = ::testing::TempDir() + "/partial_ga_retarget.yaml";
  std::ofstream(path) << head + "ga:\n  enabled: false\n  generations: 3\nseed: 42\n";
  const RetargetConfig config = LoadRetargetConfig(path, Humanoid());
  EXPECT_FALSE(config.ga.enabled);
  EXPECT_EQ(config.ga.generations, 3);
  EXPECT_EQ(config.ga.population, GaOptions{}.population);
  EXPECT_EQ(config.ga.stages.size(), 3u);
  EXPECT_EQ(config.seed, 42u);
}

TEST(KeepOutTest, AForearmThroughThePelvisIsMovedOutSideways) {
  const RetargetConfig& config = Config();
  ASSERT_FALSE(config.keep_out_boxes.empty());
  ASSERT_EQ(config.keep_out_segments.size(), 2u);
  const auto X =
      ForwardKinematics(Humanoid(), Eigen::Isometry3d::Identity(), Humanoid().default_positions());
  Eigen::Matrix3Xd points = RobotKeyPoints(Humanoid().default_positions());
  const int elbow = config.Find("left_elbow");
  const int wrist = config.Find("left_wrist");
  const int right_wrist = config.Find("right_wrist");
  // The left hand brought across the front of the pelvis: its wrist inside the pelvis box.
  points.col(elbow) = Eigen::Vector3d(0.05, 0.2, 0.05);
  points.col(wrist) = Eigen::Vector3d(0.05, 0.05, -0.02);
  const Eigen::Matrix3Xd before = points;
  KeepOutOfBoxes(config, X, &points);
  // Pelvis box (0.11, 0.13, 0.08) grown by 0.05: no point along the forearm is left in it.
  EXPECT_NE(points.col(wrist), before.col(wrist));
  for (const double t : {0.25, 0.5, 0.75, 1.0}) {
    const Eigen::Vector3d p = points.col(elbow) + t * (points.col(wrist) - points.col(elbow));
    EXPECT_TRUE(std::abs(p.x()) >= 0.16 - 1e-9 || std::abs(p.y()) >= 0.18 - 1e-9 ||
                std::abs(p.z()) >= 0.13 - 1e-9)
        << "t " << t << ": " << p.transpose();
  }
  EXPECT_EQ(points.col(elbow), before.col(elbow));
  // Arms hanging at the default pose are at most nudged outward off the thigh boxes (their
  // 0.07-m clearance covers fingers of a hand bent at the wrist).
  const Eigen::Vector3d nudge = points.col(right_wrist) - before.col(right_wrist);
  EXPECT_LE(nudge.y(), 0.0);
  EXPECT_LT(nudge.norm(), 0.015);
}

TEST(KeepOutTest, TheHandPastTheWristIsKeptOutToo) {
  const RetargetConfig& config = Config();
  ASSERT_EQ(config.keep_out_extensions_m.size(), 2u);
  EXPECT_DOUBLE_EQ(config.keep_out_extensions_m[0], 0.16);
  const auto X =
      ForwardKinematics(Humanoid(), Eigen::Isometry3d::Identity(), Humanoid().default_positions());
  Eigen::Matrix3Xd points = RobotKeyPoints(Humanoid().default_positions());
  const int elbow = config.Find("left_elbow");
  const int wrist = config.Find("left_wrist");
  // The forearm pointing down in front of the chest: the wrist just above the
  // grown pelvis box (top at z = 0.13), the hand 0.16 m further on inside it.
  points.col(elbow) = Eigen::Vector3d(0.14, 0.1, 0.35);
  points.col(wrist) = Eigen::Vector3d(0.14, 0.1, 0.2);
  const Eigen::Matrix3Xd before = points;
  RetargetConfig without = config;
  without.keep_out_extensions_m.assign(2, 0.0);
  Eigen::Matrix3Xd unchanged = points;
  KeepOutOfBoxes(without, X, &unchanged);
  EXPECT_EQ(unchanged.col(wrist), before.col(wrist));  // the forearm alone is clear
  KeepOutOfBoxes(config, X, &points);
  EXPECT_NE(points.col(wrist), before.col(wrist));
  const Eigen::Vector3d direction = (points.col(wrist) - points.col(elbow)).normalized();
  // Past the moved wrist the points are where the check put them up to the change of the
  // segment's length (well under a millimetre here).
  for (const double s : {0.0, 0.08, 0.16}) {
    const Eigen::Vector3d p = points.col(wrist) + s * direction;
    EXPECT_TRUE(std::abs(p.x()) >= 0.16 - 1e-4 || std::abs(p.y()) >= 0.18 - 1e-4 ||
                std::abs(p.z()) >= 0.13 - 1e-4)
        << "s " << s << ": " << p.transpose();
  }
}

TEST(KeepOutTest, AHandBentAtTheWristIsKeptOutAlongItsOwnDirection) {
  const RetargetConfig& config = Config();
  const auto X =
      ForwardKinematics(Humanoid(), Eigen::Isometry3d::Identity(), Humanoid().default_positions());
  Eigen::Matrix3Xd points = RobotKeyPoints(Humanoid().default_positions());
  const int elbow = config.Find("left_elbow");
  const int wrist = config.Find("left_wrist");
  // The forearm pointing forward beside the pelvis box (clear of it, and so is its extension),
  // the hand bent inward at the wrist toward -y: into the box.
  points.col(elbow) = Eigen::Vector3d(-0.15, 0.22, 0.05);
  points.col(wrist) = Eigen::Vector3d(0.1, 0.22, 0.05);
  const Eigen::Vector3d hand = -Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector3d> directions(config.keep_out_segments.size(), Eigen::Vector3d::Zero());
  directions[0] = hand;
  Eigen::Matrix3Xd along = points;
  KeepOutOfBoxes(config, X, &along);
  EXPECT_EQ(along.col(wrist), points.col(wrist));  // along the forearm: clear
  Eigen::Matrix3Xd bent = points;
  KeepOutOfBoxes(config, X, &bent, &directions);
  EXPECT_NE(bent.col(wrist), points.col(wrist));
  // Pelvis box (0.11, 0.13, 0.08) grown by 0.05: the bent hand's points are outside it.
  for (const double s : {0.04, 0.08, 0.12, 0.16}) {
    const Eigen::Vector3d p = bent.col(wrist) + s * hand;
    EXPECT_TRUE(std::abs(p.x()) >= 0.16 - 1e-6 || std::abs(p.y()) >= 0.18 - 1e-6 ||
                std::abs(p.z()) >= 0.13 - 1e-6)
        << "s " << s << ": " << p.transpose();
  }
}

TEST(RetargetConfigTest, OrientationKeysTakeTheLinksNeutralOrientation) {
  const RetargetConfig& config = Config();
  ASSERT_EQ(config.orientation_keys.size(), 3u);
  // humanoid58's link frames are parallel to the pelvis at q = 0, its neutral pose.
  for (const OrientationKey& key : config.orientation_keys) {
    EXPECT_TRUE(key.R_world_link_neutral.isApprox(Eigen::Matrix3d::Identity(), 1e-12))
        << Humanoid().link(key.link).name;
  }
  EXPECT_GT(config.orientation_keys[1].weight, 0.0);
  const std::string cut =
      "key_points:\n  - {name: pelvis, parent: \"\", robot_marker: pelvis}\n"
      "  - {name: left_wrist, parent: pelvis, robot_marker: left_wrist}\nik_joints: []\n";
  const std::string path = ::testing::TempDir() + "/neutral_rpy_retarget.yaml";
  std::ofstream(path) << cut
                      << "orientations:\n  - {key_point: left_wrist, link: left_wrist_pitch_link, "
                         "neutral_rpy: [0, 0, 1.5707963267948966]}\n";
  const RetargetConfig turned = LoadRetargetConfig(path, Humanoid());
  EXPECT_TRUE((turned.orientation_keys[0].R_world_link_neutral * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  for (const std::string bad : {"neutral_rpy: [0, 0]", "neutral_rpy: [0, x, 0]",
                                "neutral_rpy: [0, 0, 9]", "rest_offset_rpy: [0, 0, 0]"}) {
    std::ofstream(path)
        << cut << "orientations:\n  - {key_point: left_wrist, link: left_wrist_pitch_link, " << bad
        << "}\n";
    EXPECT_THROW(LoadRetargetConfig(path, Humanoid()), std::runtime_error) << bad;
  }
  // The retired key says what replaced it.
  EXPECT_THAT(ConfigError(cut + "orientations:\n  - {key_point: left_wrist, link: "
                                "left_wrist_pitch_link, rest_offset_rpy: [0, 0, 0]}\n"),
              HasSubstr("'rest_offset_rpy' is no longer read: give the link's orientation in the "
                        "neutral pose as 'neutral_rpy'"));
}

TEST(KeepOutTest, RefusesMalformedBoxes) {
  const std::string head =
      "key_points:\n  - {name: pelvis, parent: \"\", robot_marker: pelvis}\nik_joints: []\n";
  EXPECT_THAT(ConfigError(head + "keep_out:\n  boxes:\n    - {link: tail, half_extents: [1, 1, "
                                 "1]}\n  segments: []\n"),
              HasSubstr(":6: keep_out box: robot 'humanoid58' has no link 'tail'"));
  EXPECT_THAT(ConfigError(head + "keep_out:\n  boxes: []\n  segments: [[pelvis, hand]]\n"),
              HasSubstr("keep_out.segments: 'hand' is not a key point"));
  EXPECT_THAT(ConfigError(head + "keep_out:\n  boxes: []\n  segments: [[pelvis, pelvis, -1]]\n"),
              HasSubstr("keep_out.segments: expected an extension >= 0 m, found '-1'"));
  EXPECT_THAT(ConfigError(head + "keep_out:\n  boxes: []\n  segments: [[pelvis, pelvis, far]]\n"),
              HasSubstr("keep_out.segments: expected an extension in metres, found 'far'"));
  EXPECT_THAT(ConfigError(head + "keep_out:\n  boxes:\n    - {link: pelvis, half_extents: [1, "
                                 "1]}\n  segments: []\n"),
              HasSubstr("key 'half_extents': expected [x, y, z]"));
}

TEST(ShapeAdaptationTest, RobotLengthsAndHumanDirections) {
  const std::vector<double> lengths = RobotSegmentLengths(Humanoid(), Config());
  EXPECT_EQ(lengths[0], 0.0);
  for (size_t i = 1; i < lengths.size(); ++i) EXPECT_GT(lengths[i], 0.01) << i;
  // A human T: everything doubled in size. Adaptation keeps directions, takes robot lengths.
  const Eigen::Matrix3Xd robot0 = RobotKeyPoints(Humanoid().default_positions());
  const Eigen::Matrix3Xd human = 2.0 * robot0;
  const Eigen::Vector3d root(1.0, 2.0, 0.93);
  const Eigen::Matrix3Xd adapted = AdaptShape(human, Config(), lengths, root);
  EXPECT_TRUE(adapted.col(0).isApprox(root));
  for (size_t i = 1; i < Config().key_points.size(); ++i) {
    const int parent = Config().key_points[i].parent;
    const auto c = static_cast<Eigen::Index>(i);
    EXPECT_NEAR((adapted.col(c) - adapted.col(parent)).norm(), lengths[i], 1e-12);
  }
}

TEST(ShapeAdaptationTest, RecoversTheRobotFromAHumanScaledSkeletonWithinOneCentimetre) {
  // Motions from humanoid58's own FK, stretched per segment like a differently built human:
  // shape adaptation must give the robot's own key points back.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> stretch(0.8, 1.3);
  const std::vector<double> lengths = RobotSegmentLengths(Humanoid(), Config());
  const RobotModel& model = Humanoid();
  double worst = 0.0;
  double worst_mean = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q = model.default_positions();
    for (const std::string& joint : Config().ik_joints) {
      const int k = model.FindPosition(joint);
      const double mid = 0.5 * (model.lower_limits()[k] + model.upper_limits()[k]);
      const double half = 0.4 * (model.upper_limits()[k] - model.lower_limits()[k]);
      q[k] = mid + half * u(rng);
    }
    const Eigen::Matrix3Xd robot = RobotKeyPoints(q);
    Eigen::Matrix3Xd human = robot;
    for (size_t i = 1; i < Config().key_points.size(); ++i) {
      const int parent = Config().key_points[i].parent;
      const auto c = static_cast<Eigen::Index>(i);
      human.col(c) = human.col(parent) + stretch(rng) * (robot.col(c) - robot.col(parent));
    }
    const Eigen::Matrix3Xd adapted = AdaptShape(human, Config(), lengths, robot.col(0));
    const Eigen::VectorXd errors = (adapted - robot).colwise().norm().transpose();
    worst = std::max(worst, errors.maxCoeff());
    worst_mean = std::max(worst_mean, errors.mean());
  }
  EXPECT_LT(worst_mean, 0.01) << "mean key-point error of the worst pose";
  // Only the head moves off its segment: the head joints turn about centres 3 and 6 cm above
  // the neck point, so the neck-to-head distance changes a little with head pitch and roll.
  EXPECT_LT(worst, 0.015);
}

TEST(JointMapTest, BuiltInMapsFitTheRealSkeletons) {
  const std::string shared = REHEARSE_SHARED_DATA_DIR;
  const std::string npy = shared + "/motions/humanml3d/012314.npy";
  const std::string bvh = shared + "/motions/cmu/131_01.bvh";
  if (!std::filesystem::exists(npy) || !std::filesystem::exists(bvh)) {
    GTEST_SKIP() << "third-party data absent under " << shared;
  }
  const HumanMotion humanml3d = ReadHumanMl3dNpy(npy);
  EXPECT_EQ(DetectJointMap(humanml3d.skeleton).name, "humanml3d");
  const HumanMotion cmu = ReadBvh(bvh);
  EXPECT_EQ(DetectJointMap(cmu.skeleton).name, "cmu");
  for (const HumanMotion* motion : {&humanml3d, &cmu}) {
    const auto points = HumanKeyPoints(*motion, DetectJointMap(motion->skeleton), Config());
    ASSERT_EQ(static_cast<int>(points.size()), motion->num_frames());
    const Eigen::Matrix3Xd& p = points[0];
    // Head above pelvis; left shoulder on the left (+y) of the right one.
    EXPECT_GT(p(2, Config().Find("head")), p(2, Config().Find("pelvis")) + 0.3) << motion->source;
    EXPECT_GT(p(1, Config().Find("left_shoulder")), p(1, Config().Find("right_shoulder")))
        << motion->source;
  }
}

TEST(JointMapTest, RestPosesTurnTheNeutralPoseIntoTheSkeletonsRestPose) {
  // A T-pose skeleton: the left arm out along +y, palm down, is R_x(+90 deg) from hanging.
  const std::string path = ::testing::TempDir() + "/tpose_map.yaml";
  std::ofstream(path) << "name: tpose\njoints: {left_wrist: lw, right_wrist: rw}\n"
                         "rest_pose_rpy: {left_wrist: [1.5707963267948966, 0, 0]}\n";
  const JointMap map = LoadJointMap(path);
  const RetargetConfig& config = Config();
  const OrientationKey& left = config.orientation_keys[1];
  const OrientationKey& right = config.orientation_keys[2];
  const Eigen::Matrix3d R_left = RestPoseLinkOrientation(left, config, map);
  // The palm's fingers (link -z) point out along +y, its palm normal (link -y) down.
  EXPECT_TRUE((R_left * -Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE((R_left * -Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  // Unlisted: the neutral pose; the built-in CMU map lists none (its rest pose is neutral).
  EXPECT_TRUE(RestPoseLinkOrientation(right, config, map).isApprox(right.R_world_link_neutral));
  EXPECT_TRUE(BuiltInJointMap("cmu").rest_poses.empty());
  for (const std::string bad :
       {"rest_pose_rpy: {left_wrist: [1, 2]}\n", "rest_pose_rpy: {left_wrist: [1, nan, 0]}\n",
        "rest_pose_rpy: {head: [0, 0, 0]}\n", "rest_pose_rpy: [0, 0, 0]\n"}) {
    std::ofstream(path) << "name: tpose\njoints: {left_wrist: lw}\n" << bad;
    try {
      LoadJointMap(path);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(path + ":")) << bad;
      EXPECT_THAT(e.what(), HasSubstr("rest_pose_rpy")) << bad;
    }
  }
}

TEST(JointMapTest, UnknownSkeletonAndMissingJointsAreNamed) {
  HumanSkeleton skeleton;
  skeleton.names = {"root", "spine"};
  skeleton.parents = {-1, 0};
  try {
    DetectJointMap(skeleton);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("humanml3d lacks"));
    EXPECT_THAT(e.what(), HasSubstr("--joint-map"));
  }
  HumanMotion motion;
  motion.skeleton = skeleton;
  motion.source = "odd.bvh";
  EXPECT_THROW(HumanKeyPoints(motion, BuiltInJointMap("cmu"), Config()), std::runtime_error);
  EXPECT_THROW(BuiltInJointMap("smplx"), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
