#include "core/motion/upper_body_ik.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

const RobotModel& Humanoid() {
  static const LoadedRobot loaded =
      LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return *loaded.model;
}

// The retargeting markers of the upper body.
std::vector<int> UpperBodyMarkers() {
  std::vector<int> markers;
  for (const char* name : {"torso", "neck", "head", "left_shoulder", "right_shoulder", "left_elbow",
                           "right_elbow", "left_wrist", "right_wrist", "left_hand", "right_hand"}) {
    const int index = Humanoid().FindMarker(name);
    EXPECT_GE(index, 0) << name;
    markers.push_back(index);
  }
  return markers;
}

const Eigen::Isometry3d kXWorldRoot = [] {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.2, -0.1, 0.95);
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}();

// Marker targets where humanoid58 itself puts the markers at q.
std::vector<MarkerTarget> TargetsAt(const Eigen::VectorXd& q) {
  const std::vector<Eigen::Isometry3d> X = ForwardKinematics(Humanoid(), kXWorldRoot, q);
  std::vector<MarkerTarget> targets;
  for (const int marker : UpperBodyMarkers()) {
    targets.push_back({marker, MarkerPosition(Humanoid(), X, marker), 1.0});
  }
  return targets;
}

void Set(Eigen::VectorXd* q, const char* joint, double value) {
  const int k = Humanoid().FindPosition(joint);
  ASSERT_GE(k, 0) << joint;
  (*q)[k] = value;
}

// A mild, reachable upper-body pose: elbows bent (so the upper-arm yaw is observable), arms
// away from the singular straight-down pose, everything well inside the limits.
Eigen::VectorXd RandomPose(std::mt19937* rng) {
  struct Range {
    const char* joint;
    double lo;
    double hi;
  };
  static const Range kRanges[] = {
      {"waist_yaw_joint", -0.4, 0.4},
      {"waist_pitch_joint", -0.2, 0.4},
      {"waist_roll_joint", -0.2, 0.2},
      {"head_yaw_joint", -0.5, 0.5},
      {"head_roll_joint", -0.2, 0.2},
      {"head_pitch_joint", -0.3, 0.4},
      {"left_shoulder_pitch_joint", -1.2, 0.3},
      {"left_shoulder_roll_joint", 0.1, 0.8},
      {"left_shoulder_yaw_joint", -0.6, 0.6},
      {"left_elbow_pitch_joint", -1.6, -0.4},
      {"left_wrist_yaw_joint", -0.6, 0.6},
      {"left_wrist_roll_joint", -0.4, 0.4},
      {"left_wrist_pitch_joint", -0.4, 0.4},
      {"right_shoulder_pitch_joint", -1.2, 0.3},
      {"right_shoulder_roll_joint", -0.8, -0.1},
      {"right_shoulder_yaw_joint", -0.6, 0.6},
      {"right_elbow_pitch_joint", -1.6, -0.4},
      {"right_wrist_yaw_joint", -0.6, 0.6},
      {"right_wrist_roll_joint", -0.4, 0.4},
      {"right_wrist_pitch_joint", -0.4, 0.4},
  };
  Eigen::VectorXd q = Humanoid().default_positions();
  for (const Range& range : kRanges) {
    std::uniform_real_distribution<double> uniform(range.lo, range.hi);
    Set(&q, range.joint, uniform(*rng));
  }
  return q;
}

double LinkRotationError(const Eigen::VectorXd& q, int link, const Eigen::Matrix3d& R_target) {
  const std::vector<Eigen::Isometry3d> X = ForwardKinematics(Humanoid(), kXWorldRoot, q);
  return Eigen::AngleAxisd(X[static_cast<size_t>(link)].linear() * R_target.transpose()).angle();
}

double SolvedDistance(const UpperBodyIk& ik, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double sum_sq = 0.0;
  for (const int k : ik.solved_coordinates()) sum_sq += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(sum_sq);
}

void ExpectWithinLimits(const Eigen::VectorXd& q) {
  const Eigen::VectorXd lower = Humanoid().lower_limits();
  const Eigen::VectorXd upper = Humanoid().upper_limits();
  for (int k = 0; k < q.size(); ++k) {
    EXPECT_GE(q[k], lower[k]) << Humanoid().position_names()[static_cast<size_t>(k)];
    EXPECT_LE(q[k], upper[k]) << Humanoid().position_names()[static_cast<size_t>(k)];
  }
}

TEST(UpperBodyJointsTest, NamesTwentyMovingJointsOfHumanoid58) {
  const std::vector<std::string> joints = UpperBodyJoints();
  ASSERT_EQ(joints.size(), 20u);
  for (const std::string& name : joints) EXPECT_GE(Humanoid().FindPosition(name), 0) << name;
  const UpperBodyIk ik(Humanoid(), IkOptions{});
  EXPECT_EQ(ik.solved_coordinates().size(), 20u);
}

TEST(UpperBodyIkTest, RecoversRandomPosesFromTheDefaultPose) {
  const UpperBodyIk ik(Humanoid(), IkOptions{});
  std::mt19937 rng(20240611);
  Eigen::VectorXd seed = Humanoid().default_positions();
  // Coordinates outside the solved set must come back exactly as seeded.
  Set(&seed, "left_knee_pitch_joint", 0.4);
  Set(&seed, "R_index_proximal_joint", 0.3);
  for (int trial = 0; trial < 24; ++trial) {
    const Eigen::VectorXd q_true = RandomPose(&rng);
    const IkResult result = ik.Solve(kXWorldRoot, TargetsAt(q_true), {}, seed, seed);
    EXPECT_LE(result.rms_error_m, 0.01) << "trial " << trial;
    EXPECT_GT(result.iterations, 0) << "trial " << trial;
    ExpectWithinLimits(result.q);
    for (int k = 0; k < seed.size(); ++k) {
      const auto& solved = ik.solved_coordinates();
      if (std::find(solved.begin(), solved.end(), k) == solved.end()) {
        EXPECT_EQ(result.q[k], seed[k]) << "trial " << trial << " coordinate " << k;
      }
    }
  }
}

TEST(UpperBodyIkTest, TracksASmoothSequenceWarmStarted) {
  const UpperBodyIk ik(Humanoid(), IkOptions{});
  std::mt19937 rng(7);
  const Eigen::VectorXd a = RandomPose(&rng);
  const Eigen::VectorXd b = RandomPose(&rng);
  Eigen::VectorXd q_previous = Humanoid().default_positions();
  double worst_rms_m = 0.0;
  for (int frame = 0; frame <= 90; ++frame) {
    // Out to pose b and back to a over 3 s at 30 fps.
    const double s = 0.5 - 0.5 * std::cos(2.0 * M_PI * frame / 90.0);
    const Eigen::VectorXd q_true = (1.0 - s) * a + s * b;
    const IkResult result = ik.Solve(kXWorldRoot, TargetsAt(q_true), {}, q_previous, q_previous);
    EXPECT_LE(result.rms_error_m, 0.01) << "frame " << frame;
    worst_rms_m = std::max(worst_rms_m, result.rms_error_m);
    q_previous = result.q;
  }
  RecordProperty("worst_rms_mm", std::to_string(1000.0 * worst_rms_m));
}

TEST(UpperBodyIkTest, StaysWithinLimitsWhenTargetsNeedMore) {
  const UpperBodyIk ik(Humanoid(), IkOptions{});
  // Targets from an impossible pose: elbows hyperextended and the head turned past its limits.
  Eigen::VectorXd q_impossible = Humanoid().default_positions();
  Set(&q_impossible, "left_shoulder_roll_joint", 0.4);
  Set(&q_impossible, "right_shoulder_roll_joint", -0.4);
  Set(&q_impossible, "left_elbow_pitch_joint", 1.2);
  Set(&q_impossible, "right_elbow_pitch_joint", 1.2);
  Set(&q_impossible, "head_roll_joint", 1.0);
  std::vector<MarkerTarget> targets = TargetsAt(q_impossible);
  // And the right hand far behind the back, beyond reach.
  const std::vector<Eigen::Isometry3d> X =
      ForwardKinematics(Humanoid(), kXWorldRoot, Humanoid().default_positions());
  const int right_hand = Humanoid().FindMarker("right_hand");
  for (MarkerTarget& target : targets) {
    if (target.marker == right_hand) {
      target.p_world = X[0] * Eigen::Vector3d(-1.2, -0.2, 0.5);
    }
  }
  // A seed outside the limits is clamped into them.
  Eigen::VectorXd seed = Humanoid().default_positions();
  Set(&seed, "left_elbow_pitch_joint", 2.0);
  const IkResult result = ik.Solve(kXWorldRoot, targets, {}, seed, seed);
  ExpectWithinLimits(result.q);
  EXPECT_GT(result.rms_error_m, 0.05);
  EXPECT_GT(result.max_error_m, 0.5);  // the hand target is ~1 m out of reach
  EXPECT_GE(result.max_error_m, result.rms_error_m);
  // The hyperextended elbow ends at (or very near) its straight limit.
  const int elbow = Humanoid().FindPosition("left_elbow_pitch_joint");
  EXPECT_NEAR(result.q[elbow], Humanoid().upper_limits()[elbow], 0.05);
}

TEST(UpperBodyIkTest, HandOrientationTargetFixesTheWristSolution) {
  const UpperBodyIk ik(Humanoid(), IkOptions{});
  // The forearm twist (wrist yaw) barely moves the wrist and hand markers: positions alone
  // leave it to the smoothness pull, an orientation target pins it.
  std::mt19937 rng(99);
  Eigen::VectorXd q_true = RandomPose(&rng);
  Set(&q_true, "right_wrist_yaw_joint", 0.9);
  Set(&q_true, "right_wrist_roll_joint", 0.3);
  const int hand_link = Humanoid().FindLink("right_wrist_pitch_link");
  ASSERT_GE(hand_link, 0);
  const Eigen::Matrix3d R_true =
      ForwardKinematics(Humanoid(), kXWorldRoot, q_true)[static_cast<size_t>(hand_link)].linear();
  const Eigen::VectorXd seed = Humanoid().default_positions();
  const std::vector<MarkerTarget> targets = TargetsAt(q_true);

  const IkResult without = ik.Solve(kXWorldRoot, targets, {}, seed, seed);
  const IkResult with =
      ik.Solve(kXWorldRoot, targets, {{hand_link, Eigen::Quaterniond(R_true), 0.3}}, seed, seed);
  const double error_without = LinkRotationError(without.q, hand_link, R_true);
  const double error_with = LinkRotationError(with.q, hand_link, R_true);
  EXPECT_GT(error_without, 0.2);
  EXPECT_LT(error_with, 0.05);
  EXPECT_LT(error_with, 0.25 * error_without);
  EXPECT_LE(with.rms_error_m, 0.01);
  const int wrist_yaw = Humanoid().FindPosition("right_wrist_yaw_joint");
  EXPECT_GT(std::abs(with.q[wrist_yaw] - without.q[wrist_yaw]), 0.2);
}

TEST(UpperBodyIkTest, LargeSmoothnessWeightStaysNearThePreviousFrame) {
  std::mt19937 rng(3);
  const Eigen::VectorXd q_previous = RandomPose(&rng);
  const Eigen::VectorXd q_target = RandomPose(&rng);
  const std::vector<MarkerTarget> targets = TargetsAt(q_target);

  IkOptions light;
  light.smoothness_weight = 0.01;
  IkOptions heavy;
  heavy.smoothness_weight = 20.0;
  const UpperBodyIk ik_light(Humanoid(), light);
  const UpperBodyIk ik_heavy(Humanoid(), heavy);
  const IkResult r_light = ik_light.Solve(kXWorldRoot, targets, {}, q_previous, q_previous);
  const IkResult r_heavy = ik_heavy.Solve(kXWorldRoot, targets, {}, q_previous, q_previous);
  const double moved_light = SolvedDistance(ik_light, r_light.q, q_previous);
  const double moved_heavy = SolvedDistance(ik_heavy, r_heavy.q, q_previous);
  EXPECT_GT(moved_light, 0.5);
  EXPECT_LT(moved_heavy, 0.2 * moved_light);
  // The price is marker error: the heavy pull trades tracking for staying put.
  EXPECT_LE(r_light.rms_error_m, 0.01);
  EXPECT_GT(r_heavy.rms_error_m, r_light.rms_error_m);
}

TEST(UpperBodyIkTest, SameInputsGiveIdenticalResults) {
  std::mt19937 rng(11);
  const Eigen::VectorXd q_true = RandomPose(&rng);
  const std::vector<MarkerTarget> targets = TargetsAt(q_true);
  const Eigen::VectorXd seed = Humanoid().default_positions();
  const int head_link = Humanoid().FindLink("head_pitch_link");
  const std::vector<OrientationTarget> orientations = {
      {head_link, Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())), 0.3}};

  const UpperBodyIk ik_a(Humanoid(), IkOptions{});
  const UpperBodyIk ik_b(Humanoid(), IkOptions{});
  const IkResult first = ik_a.Solve(kXWorldRoot, targets, orientations, seed, seed);
  // Solve something else in between: no state may leak from one frame into the next.
  static_cast<void>(ik_a.Solve(kXWorldRoot, TargetsAt(RandomPose(&rng)), {}, q_true, q_true));
  const IkResult again = ik_a.Solve(kXWorldRoot, targets, orientations, seed, seed);
  const IkResult other = ik_b.Solve(kXWorldRoot, targets, orientations, seed, seed);
  for (int k = 0; k < seed.size(); ++k) {
    EXPECT_EQ(first.q[k], again.q[k]) << k;
    EXPECT_EQ(first.q[k], other.q[k]) << k;
  }
  EXPECT_EQ(first.rms_error_m, again.rms_error_m);
  EXPECT_EQ(first.iterations, again.iterations);
}

TEST(UpperBodyIkTest, PrintsNothing) {
  const UpperBodyIk ik(Humanoid(), IkOptions{});
  std::mt19937 rng(5);
  const Eigen::VectorXd seed = Humanoid().default_positions();
  const std::vector<MarkerTarget> targets = TargetsAt(RandomPose(&rng));
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  static_cast<void>(ik.Solve(kXWorldRoot, targets, {}, seed, seed));
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(UpperBodyIkTest, RefusesAnUnknownJointByName) {
  IkOptions options;
  options.joints = {"waist_yaw_joint", "left_elbow_twist_joint"};
  try {
    const UpperBodyIk ik(Humanoid(), options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'left_elbow_twist_joint'"));
  }
}

TEST(UpperBodyIkTest, RefusesAJointListedTwice) {
  IkOptions options;
  options.joints = {"head_yaw_joint", "head_yaw_joint"};
  EXPECT_THROW(UpperBodyIk(Humanoid(), options), std::invalid_argument);
}

TEST(UpperBodyIkTest, RefusesOutOfRangeOptions) {
  IkOptions options;
  options.huber_m = 0.0;
  EXPECT_THROW(UpperBodyIk(Humanoid(), options), std::invalid_argument);
  options = IkOptions{};
  options.smoothness_weight = -1.0;
  EXPECT_THROW(UpperBodyIk(Humanoid(), options), std::invalid_argument);
  options = IkOptions{};
  options.max_iterations = 0;
  EXPECT_THROW(UpperBodyIk(Humanoid(), options), std::invalid_argument);
}

TEST(UpperBodyIkTest, RefusesBadTargetsAndConfigurations) {
  const UpperBodyIk ik(Humanoid(), IkOptions{});
  const Eigen::VectorXd q = Humanoid().default_positions();
  const int num_markers = static_cast<int>(Humanoid().markers().size());
  const int num_links = static_cast<int>(Humanoid().links().size());
  EXPECT_THROW(static_cast<void>(ik.Solve(kXWorldRoot, {{num_markers, {0, 0, 1}, 1.0}}, {}, q, q)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(ik.Solve(kXWorldRoot, {{-1, {0, 0, 1}, 1.0}}, {}, q, q)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(ik.Solve(
                   kXWorldRoot, {}, {{num_links, Eigen::Quaterniond::Identity(), 0.3}}, q, q)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(ik.Solve(kXWorldRoot, {{0, {NAN, 0, 1}, 1.0}}, {}, q, q)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(ik.Solve(kXWorldRoot, {}, {}, Eigen::VectorXd::Zero(3), q)),
               std::invalid_argument);
  try {
    static_cast<void>(ik.Solve(kXWorldRoot, {{num_markers + 4, {0, 0, 1}, 1.0}}, {}, q, q));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(std::to_string(num_markers + 4)));
  }
}

}  // namespace
}  // namespace rehearse::core
