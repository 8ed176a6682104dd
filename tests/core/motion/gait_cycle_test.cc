#include "core/motion/gait_cycle.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/motion/leg_ik.h"
#include "core/motion/retarget.h"
#include "core/robot/kinematics.h"
#include "tests/core/motion/humanoid58_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

const RobotModel& Humanoid() { return testing::Humanoid58(); }

constexpr double kFps = 30.0;

// A root path: standing, then along a path given per time, then standing; base at the
// standing height with the given heading. The segments are given, not classified.
struct Walk {
  std::vector<BasePose> bases;
  Eigen::MatrixXd q;
  std::vector<GaitSegment> segments;
};

template <typename PathFn>
Walk MakeWalk(double stand_s, double move_s, GaitMode mode, PathFn path) {
  Walk walk;
  const int a = static_cast<int>(std::lround(stand_s * kFps));
  const int b = a + static_cast<int>(std::lround(move_s * kFps));
  const int frames = b + a + 1;
  for (int f = 0; f < frames; ++f) {
    const double t = std::clamp(f / kFps - stand_s, 0.0, move_s);
    const Eigen::Vector3d xyyaw = path(t);
    BasePose base;
    base.position_m << xyyaw.x(), xyyaw.y(), 0.93;
    base.orientation = Eigen::AngleAxisd(xyyaw.z(), Eigen::Vector3d::UnitZ());
    walk.bases.push_back(base);
  }
  walk.q = Humanoid().default_positions().transpose().replicate(frames, 1);
  walk.segments = {{GaitMode::kStanding, 0, a - 1, 0.0, 0.0, 0},
                   {mode, a, b, 0.0, 0.0, 0},
                   {GaitMode::kStanding, b + 1, frames - 1, 0.0, 0.0, 0}};
  return walk;
}

Walk StraightWalk() {
  return MakeWalk(1.0, 4.0, GaitMode::kWalking,
                  [](double t) { return Eigen::Vector3d(0.35 * t, 0.0, 0.0); });
}

// Sole poses per frame from forward kinematics of the output.
std::vector<Eigen::Isometry3d> Soles(const Walk& walk, const std::string& marker) {
  const RobotModel& model = Humanoid();
  const int m = model.FindMarker(marker);
  const int link = model.markers()[static_cast<size_t>(m)].link;
  std::vector<Eigen::Isometry3d> soles;
  for (size_t f = 0; f < walk.bases.size(); ++f) {
    const auto X = ForwardKinematics(model, walk.bases[f].ToIsometry(),
                                     walk.q.row(static_cast<Eigen::Index>(f)).transpose());
    Eigen::Isometry3d sole = X[static_cast<size_t>(link)];
    sole.translation() = MarkerPosition(model, X, m);
    soles.push_back(sole);
  }
  return soles;
}

bool InSwing(const GaitCycleResult& result, int foot, double t) {
  for (const Footstep& step : result.steps) {
    if (step.foot == foot && t > step.lift_s && t < step.land_s) return true;
  }
  return false;
}

TEST(GaitCycleTest, FootstepsFollowThePathAlternateAndNeverCross) {
  Walk walk = StraightWalk();
  const GaitCycleResult result =
      ApplyGaitCycle(Humanoid(), GaitParameters{}, walk.segments, kFps, &walk.bases, &walk.q);
  ASSERT_GE(result.steps.size(), 6u);  // 1.4 m in steps of at most 0.25 m
  EXPECT_EQ(result.steps_per_segment[0], 0);
  EXPECT_EQ(result.steps_per_segment[1], static_cast<int>(result.steps.size()));
  EXPECT_EQ(result.steps_per_segment[2], 0);
  for (size_t i = 1; i < result.steps.size(); ++i) {
    EXPECT_NE(result.steps[i].foot, result.steps[i - 1].foot) << "step " << i;
    EXPECT_GT(result.steps[i].lift_s, result.steps[i - 1].land_s);
  }
  EXPECT_LE(result.longest_step_m, 0.25 + 0.09 + 1e-9);
  EXPECT_LT(result.max_sole_error_m, 1e-4);
  const auto left = Soles(walk, "left_foot");
  const auto right = Soles(walk, "right_foot");
  // Final feet side by side at the stance around the end of the path (x = 1.4 m).
  EXPECT_NEAR(left.back().translation().x(), 1.4, 0.03);
  EXPECT_NEAR(right.back().translation().x(), 1.4, 0.03);
  EXPECT_NEAR(left.back().translation().y(), 0.09, 0.03);
  EXPECT_NEAR(right.back().translation().y(), -0.09, 0.03);
  for (size_t f = 0; f < left.size(); ++f) {
    // Never crossing: the left sole stays left of the right one by more than a foot's width.
    EXPECT_GT(left[f].translation().y() - right[f].translation().y(), 0.12) << "frame " << f;
  }
  // The base keeps the path: same end, never more than a sway away from it.
  EXPECT_NEAR(walk.bases.back().position_m.x(), 1.4, 1e-9);
  for (const BasePose& base : walk.bases) {
    EXPECT_LT(std::abs(base.position_m.y()), 0.08);
    EXPECT_GT(base.position_m.x(), -0.03);
    EXPECT_LT(base.position_m.x(), 1.43);
  }
}

TEST(GaitCycleTest, ASideStepOpensTheFeetInsteadOfCrossingThem) {
  // 0.5 m to the left in 2 s: the left foot leads, and no landing foot comes closer across the
  // stance foot than min_step_width_m. Without the foothold rule the right foot, placed at the
  // base's later position, landed left of the left foot.
  Walk walk = MakeWalk(1.0, 2.0, GaitMode::kWalking,
                       [](double t) { return Eigen::Vector3d(0.0, 0.25 * t, 0.0); });
  const GaitParameters params;
  const GaitCycleResult result =
      ApplyGaitCycle(Humanoid(), params, walk.segments, kFps, &walk.bases, &walk.q);
  ASSERT_GE(result.steps.size(), 3u);
  EXPECT_EQ(result.steps.front().foot, 0);
  EXPECT_GT(result.footholds_moved, 0);
  const auto left = Soles(walk, "left_foot");
  const auto right = Soles(walk, "right_foot");
  for (size_t f = 0; f < left.size(); ++f) {
    EXPECT_GT(left[f].translation().y() - right[f].translation().y(),
              params.min_step_width_m - 0.01)
        << "frame " << f;
  }
  EXPECT_NEAR(left.back().translation().y(), 0.5 + 0.09, 0.03);
  EXPECT_NEAR(right.back().translation().y(), 0.5 - 0.09, 0.03);
}

TEST(GaitCycleTest, StanceFeetStayFlatAndStillAndSwingFeetClearTheFloor) {
  Walk walk = StraightWalk();
  const GaitParameters params;
  const GaitCycleResult result =
      ApplyGaitCycle(Humanoid(), params, walk.segments, kFps, &walk.bases, &walk.q);
  const std::vector<std::string> markers = {"left_foot", "right_foot"};
  for (int foot = 0; foot < 2; ++foot) {
    const auto soles = Soles(walk, markers[static_cast<size_t>(foot)]);
    double max_slip = 0.0;
    double max_tilt = 0.0;
    double max_stance_z = 0.0;
    for (size_t f = 0; f < soles.size(); ++f) {
      const double t = static_cast<double>(f) / kFps;
      // Flat in stance and in swing.
      max_tilt = std::max(max_tilt, std::acos(std::min(1.0, soles[f].linear()(2, 2))));
      if (InSwing(result, foot, t)) continue;
      max_stance_z = std::max(max_stance_z, std::abs(soles[f].translation().z()));
      if (f > 0 && !InSwing(result, foot, (static_cast<double>(f) - 1) / kFps)) {
        max_slip = std::max(max_slip, (soles[f].translation() - soles[f - 1].translation()).norm());
      }
    }
    EXPECT_LT(max_slip, 1e-4) << markers[static_cast<size_t>(foot)];
    EXPECT_LT(max_stance_z, 1e-4) << markers[static_cast<size_t>(foot)];
    EXPECT_LT(max_tilt, 1e-3) << markers[static_cast<size_t>(foot)];
    // Every swing lifts the sole to the swing height, and never below the floor.
    for (const Footstep& step : result.steps) {
      if (step.foot != foot) continue;
      double highest = 0.0;
      for (size_t f = 0; f < soles.size(); ++f) {
        const double t = static_cast<double>(f) / kFps;
        if (t <= step.lift_s || t >= step.land_s) continue;
        highest = std::max(highest, soles[f].translation().z());
        EXPECT_GT(soles[f].translation().z(), -1e-4);
      }
      EXPECT_GT(highest, 0.8 * params.swing_height_m) << "step at " << step.lift_s << " s";
    }
  }
}

TEST(GaitCycleTest, LegsStayInsideTheirPositionAndSpeedLimits) {
  Walk walk = StraightWalk();
  ApplyGaitCycle(Humanoid(), GaitParameters{}, walk.segments, kFps, &walk.bases, &walk.q);
  const RobotModel& model = Humanoid();
  const Eigen::VectorXd lower = model.lower_limits();
  const Eigen::VectorXd upper = model.upper_limits();
  const Eigen::VectorXd speed = model.velocity_limits();
  double worst_ratio = 0.0;
  bool knees_bent = false;
  for (Eigen::Index f = 0; f < walk.q.rows(); ++f) {
    for (Eigen::Index k = 0; k < walk.q.cols(); ++k) {
      EXPECT_GE(walk.q(f, k), lower[k] - 1e-12);
      EXPECT_LE(walk.q(f, k), upper[k] + 1e-12);
      if (f > 0) {
        worst_ratio =
            std::max(worst_ratio, std::abs(walk.q(f, k) - walk.q(f - 1, k)) * kFps / speed[k]);
      }
    }
    knees_bent |= walk.q(f, model.FindPosition("left_knee_pitch_joint")) > 0.2;
  }
  EXPECT_LT(worst_ratio, 0.95);  // what Retarget's own speed pass allows
  EXPECT_TRUE(knees_bent);
  // The first and last frames stand at rest in the stance (the legs solved to it); without
  // standing balance, standing frames keep it exactly.
  const double tolerance = 1e-3;
  EXPECT_LT((walk.q.row(0) - model.default_positions().transpose()).cwiseAbs().maxCoeff(),
            tolerance);
  EXPECT_LT(
      (walk.q.row(walk.q.rows() - 1) - model.default_positions().transpose()).cwiseAbs().maxCoeff(),
      tolerance);
  Walk still = StraightWalk();
  GaitParameters params;
  params.balance_standing = false;
  ApplyGaitCycle(Humanoid(), params, still.segments, kFps, &still.bases, &still.q);
  EXPECT_TRUE(still.q.row(0).isApprox(model.default_positions().transpose()));
  EXPECT_TRUE(still.q.row(still.q.rows() - 1).isApprox(model.default_positions().transpose()));
}

TEST(GaitCycleTest, StandingBalancesTheUpperBodysMotionWithTheBaseOverStillFeet) {
  // Standing only, the arms thrown forward and back at 1 Hz: with standing balance the base
  // moves against them so that the cart-table zero-moment point stays nearer the middle of the
  // feet, and the soles do not move.
  const RobotModel& model = Humanoid();
  Walk walk =
      MakeWalk(3.0, 0.0, GaitMode::kStanding, [](double) { return Eigen::Vector3d::Zero(); });
  const int frames = static_cast<int>(walk.bases.size());
  walk.segments = {{GaitMode::kStanding, 0, frames - 1, 0.0, 0.0, 0}};
  for (int f = 0; f < frames; ++f) {
    const double swing = 1.2 * std::sin(2.0 * M_PI * f / kFps);
    walk.q(f, model.FindPosition("left_shoulder_pitch_joint")) = swing;
    walk.q(f, model.FindPosition("right_shoulder_pitch_joint")) = swing;
  }
  auto zmp_spread = [&](const Walk& w) {
    // Largest distance of the zero-moment point from the feet's middle (the origin) (m).
    std::vector<Eigen::Vector3d> com;
    for (int f = 0; f < frames; ++f) {
      com.push_back(
          CenterOfMass(model, ForwardKinematics(model, w.bases[static_cast<size_t>(f)].ToIsometry(),
                                                w.q.row(f).transpose())));
    }
    double worst = 0.0;
    for (int f = 1; f + 1 < frames; ++f) {
      const Eigen::Vector3d& c = com[static_cast<size_t>(f)];
      const Eigen::Vector3d acc =
          (com[static_cast<size_t>(f + 1)] - 2.0 * c + com[static_cast<size_t>(f - 1)]) * kFps *
          kFps;
      const Eigen::Vector2d p = c.head<2>() - c.z() / 9.81 * acc.head<2>();
      worst = std::max(worst, p.norm());
    }
    return worst;
  };
  Walk unbalanced = walk;
  const double before = zmp_spread(unbalanced);
  const GaitCycleResult result =
      ApplyGaitCycle(model, GaitParameters{}, walk.segments, kFps, &walk.bases, &walk.q);
  EXPECT_TRUE(result.steps.empty());
  const double after = zmp_spread(walk);
  double base_moved = 0.0;
  for (const BasePose& base : walk.bases)
    base_moved = std::max(base_moved, base.position_m.head<2>().norm());
  std::printf(
      "standing with swinging arms: zero-moment point up to %.1f mm from the feet's middle, "
      "%.1f mm balanced (the base moved up to %.1f mm, sole error %.3f mm)\n",
      1000.0 * before, 1000.0 * after, 1000.0 * base_moved, 1000.0 * result.max_sole_error_m);
  EXPECT_LT(after, 0.7 * before);
  const auto left = Soles(walk, "left_foot");
  const auto start = Soles(unbalanced, "left_foot");
  for (size_t f = 0; f < left.size(); ++f) {
    EXPECT_LT((left[f].translation() - start[f].translation()).norm(), 1e-3) << "frame " << f;
  }
  // Without it the legs and base are left alone.
  Walk off = unbalanced;
  GaitParameters params;
  params.balance_standing = false;
  ApplyGaitCycle(model, params, off.segments, kFps, &off.bases, &off.q);
  EXPECT_TRUE(off.q.isApprox(unbalanced.q));
}

TEST(GaitCycleTest, IsDeterministic) {
  Walk a = StraightWalk();
  Walk b = StraightWalk();
  ApplyGaitCycle(Humanoid(), GaitParameters{}, a.segments, kFps, &a.bases, &a.q);
  ApplyGaitCycle(Humanoid(), GaitParameters{}, b.segments, kFps, &b.bases, &b.q);
  EXPECT_EQ(a.q, b.q);
  for (size_t f = 0; f < a.bases.size(); ++f) {
    EXPECT_EQ(a.bases[f].position_m, b.bases[f].position_m);
  }
}

TEST(GaitCycleTest, TurningInPlaceStepsInYaw) {
  Walk walk = MakeWalk(1.0, 3.0, GaitMode::kTurning,
                       [](double t) { return Eigen::Vector3d(0.0, 0.0, 0.5 * M_PI * t / 3.0); });
  const GaitParameters params;
  const GaitCycleResult result =
      ApplyGaitCycle(Humanoid(), params, walk.segments, kFps, &walk.bases, &walk.q);
  ASSERT_GE(result.steps.size(), 5u);  // π/2 in turns of at most 0.35 rad
  // Left foot first into a left turn; every step turns the foot, none by too much.
  EXPECT_EQ(result.steps.front().foot, 0);
  double turned = 0.0;
  for (const Footstep& step : result.steps) {
    const double yaw = step.to_yaw_rad - step.from_yaw_rad;
    EXPECT_GT(yaw, 0.05);
    EXPECT_LT(yaw, 2.0 * params.max_turn_per_step_rad + 1e-9);
    EXPECT_LT((step.to_xy).norm(), 0.2);  // in place
    turned = std::max(turned, step.to_yaw_rad);
  }
  EXPECT_NEAR(turned, 0.5 * M_PI, 1e-6);
  EXPECT_LT(result.max_sole_error_m, 1e-4);
  const auto left = Soles(walk, "left_foot");
  const Eigen::Matrix3d R = left.back().linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.5 * M_PI, 1e-3);
  EXPECT_NEAR(left.back().translation().x(), -0.09, 0.01);
}

TEST(GaitCycleTest, ARunTooShortToStepKeepsTheFeetWhereTheyStood) {
  // A whole motion of 0.3 s of walking: no room for two steps.
  Walk walk;
  for (int f = 0; f < 10; ++f) {
    BasePose base;
    base.position_m << 0.05 * f / kFps, 0.0, 0.93;
    walk.bases.push_back(base);
  }
  walk.q = Humanoid().default_positions().transpose().replicate(10, 1);
  walk.segments = {{GaitMode::kWalking, 0, 9, 0.05, 0.0, 0}};
  const GaitCycleResult result =
      ApplyGaitCycle(Humanoid(), GaitParameters{}, walk.segments, kFps, &walk.bases, &walk.q);
  EXPECT_TRUE(result.steps.empty());
  ASSERT_EQ(result.notes.size(), 1u);
  EXPECT_THAT(result.notes[0], HasSubstr("too short to step"));
  const auto left = Soles(walk, "left_foot");
  // Straight legs cannot follow the base the whole 1.5 cm: within a millimetre.
  EXPECT_LT((left.back().translation() - left.front().translation()).norm(), 1e-3);
  EXPECT_LT(result.max_sole_error_m, 1e-3);
}

TEST(LegIkTest, ReachesPosesOfItsOwnForwardKinematics) {
  const RobotModel& model = Humanoid();
  const LegIk leg(model, "left_foot", "left_knee_pitch_joint");
  ASSERT_EQ(leg.q_indices().size(), 6u);
  Eigen::VectorXd q_goal = model.default_positions();
  const double values[] = {0.2, -0.3, -0.6, 1.0, -0.4, 0.1};
  for (size_t i = 0; i < 6; ++i) q_goal[leg.q_indices()[i]] = values[i];
  const Eigen::Isometry3d goal = leg.SolePose(q_goal);
  Eigen::VectorXd q = model.default_positions();
  const LegIkResult solved = leg.Solve(goal, &q);
  EXPECT_LT(solved.position_error_m, 1e-6);
  EXPECT_LT(solved.orientation_error_rad, 1e-5);
  EXPECT_TRUE(leg.SolePose(q).isApprox(goal, 1e-6));
  // A sole out of reach stops at the nearest pose, inside the limits.
  Eigen::Isometry3d far = goal;
  far.translation().z() -= 0.5;
  const LegIkResult stretched = leg.Solve(far, &q);
  EXPECT_GT(stretched.position_error_m, 0.3);
  for (int k : leg.q_indices()) {
    EXPECT_GE(q[k], model.lower_limits()[k]);
    EXPECT_LE(q[k], model.upper_limits()[k]);
  }
  EXPECT_THROW(LegIk(model, "nose", "left_knee_pitch_joint"), std::runtime_error);
  EXPECT_THROW(LegIk(model, "left_foot", "right_knee_pitch_joint"), std::runtime_error);
  EXPECT_THROW(LegIk(model, "neck", "head_yaw_joint"), std::runtime_error);  // 4 joints
}

TEST(GaitCycleTest, RetargetStepsInTheWalkingAndTurningSegmentsOfARealClip) {
  const std::string path = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "third-party data absent: " << path;
  const HumanMotion motion = ReadHumanMotion(path);
  RetargetConfig config = testing::Humanoid58RetargetConfig();
  config.ga.enabled = false;
  const RetargetResult result =
      Retarget(motion, Humanoid(), config, DetectJointMap(motion.skeleton));
  int moving_steps = 0;
  for (const GaitSegment& segment : result.segments) {
    if (segment.mode == GaitMode::kStanding) {
      EXPECT_EQ(segment.steps, 0);
    } else {
      moving_steps += segment.steps;
    }
  }
  EXPECT_GE(moving_steps, 10);
  EXPECT_THAT(result.notes, ::testing::Contains(HasSubstr("gait cycle in walking and turning")));
  // The legs move: some frame bends a knee well past the stance.
  const Eigen::VectorXd knee =
      result.trajectory.positions.col(Humanoid().FindPosition("left_knee_pitch_joint"));
  EXPECT_GT(knee.maxCoeff(), 0.5);
}

class GaitParametersTest : public ::testing::Test {
 protected:
  // Loads a retarget.yaml that is humanoid58's own plus `gait_block`.
  RetargetConfig Load(const std::string& gait_block) {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("gait_params_" + name + ".yaml");
    std::ifstream in(testing::kHumanoid58Dir + "/retarget.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The shipped file has its own gait block at the end: drop it.
    text = text.substr(0, text.find("\ngait:") + 1);
    std::ofstream(path) << text << gait_block;
    return LoadRetargetConfig(path.string(), Humanoid());
  }
  std::string Error(const std::string& gait_block) {
    try {
      Load(gait_block);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(GaitParametersTest, ReadsTheKeysAndRefusesBadOnes) {
  const RetargetConfig config = Load(
      "gait:\n  step_length_m: 0.3\n  sway: false\n  legs:\n    left: {foot_marker: left_foot, "
      "knee: left_knee_pitch_joint}\n");
  EXPECT_DOUBLE_EQ(config.gait.step_length_m, 0.3);
  EXPECT_FALSE(config.gait.sway);
  EXPECT_DOUBLE_EQ(config.gait.step_duration_s, GaitParameters{}.step_duration_s);
  EXPECT_THAT(Error("gait:\n  stride: 1\n"), HasSubstr("key 'gait.stride': unknown key"));
  EXPECT_THAT(Error("gait:\n  step_length_m: -0.1\n"),
              HasSubstr("key 'gait.step_length_m': expected a number in (0, 1]"));
  EXPECT_THAT(Error("gait:\n  double_support_fraction: 0.9\n"),
              HasSubstr("gait.double_support_fraction"));
  EXPECT_THAT(Error("gait:\n  sway: maybe\n"), HasSubstr("gait.sway"));
  EXPECT_THAT(Error("gait:\n  step_duration_s: 0.3\n"), HasSubstr("gait.min_step_duration_s"));
  // The re-timed pace must be one the steps can walk (0.25 m / 0.35 s = 0.714 m/s).
  EXPECT_THAT(Error("gait:\n  max_speed_m_s: 0.9\n"),
              HasSubstr("key 'gait.max_speed_m_s': expected at most step_length_m / "
                        "min_step_duration_s = 0.714 m/s, found 0.9"));
  EXPECT_THAT(Error("gait:\n  max_yaw_rate_rad_s: 2\n"), HasSubstr("gait.max_yaw_rate_rad_s"));
  EXPECT_THAT(Error("gait:\n  min_step_width_m: 0.3\n"),
              HasSubstr("key 'gait.min_step_width_m': expected at most step_width_m"));
  EXPECT_THAT(Error("gait:\n  catch_up_rate: 0.5\n"), HasSubstr("gait.catch_up_rate"));
  EXPECT_DOUBLE_EQ(Load("gait:\n  max_side_speed_m_s: 0.1\n").gait.max_side_speed_m_s, 0.1);
  EXPECT_THAT(Error("gait:\n  legs:\n    left: {foot_marker: nose}\n"),
              HasSubstr("has no marker 'nose'"));
  EXPECT_THAT(Error("gait:\n  legs:\n    left: {knee: right_knee_pitch_joint}\n"),
              HasSubstr("knee 'right_knee_pitch_joint' is not a revolute joint on the leg"));
  EXPECT_THAT(Error("gait:\n  legs:\n    middle: {}\n"),
              HasSubstr("key 'gait.legs.middle': unknown key"));
}

}  // namespace
}  // namespace rehearse::core
