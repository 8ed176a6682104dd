#include "sim/physics_replay.h"

#include <cmath>
#include <filesystem>
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"

namespace rehearse::sim {
namespace {

using ::testing::HasSubstr;

const core::RobotModel& Humanoid() {
  static const auto loaded =
      core::LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return *loaded.model;
}

// A motion of `seconds` at 30 fps; `pose` sets named joints at time t.
core::BoundTrajectory Motion(double seconds,
                             const std::function<void(double, Eigen::VectorXd*)>& pose) {
  const core::RobotModel& model = Humanoid();
  core::BoundTrajectory motion;
  const int frames = static_cast<int>(std::round(seconds * 30)) + 1;
  motion.q.resize(frames, model.num_positions());
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    motion.times_s.push_back(t);
    Eigen::VectorXd q = model.default_positions();
    pose(t, &q);
    motion.q.row(f) = q.transpose();
  }
  return motion;
}

int Q(const std::string& joint) { return Humanoid().FindPosition(joint); }

// The default physics rate.
const double kRateHz = core::SafetyConfig::PhysicsReplay{}.rate_hz;

double Ramp(double t, double t0, double t1) {
  return t <= t0 ? 0.0 : t >= t1 ? 1.0 : 0.5 - 0.5 * std::cos(M_PI * (t - t0) / (t1 - t0));
}

core::CheckOutcome Replay(const core::BoundTrajectory& motion,
                          core::SafetyConfig::PhysicsReplay params = {}) {
  return PhysicsReplayCheck(params, {}).Run({Humanoid(), motion});
}

bool HasViolation(const core::CheckOutcome& outcome, const std::string& what_prefix) {
  for (const core::Violation& v : outcome.violations) {
    if (v.what.rfind(what_prefix, 0) == 0) return true;
  }
  return false;
}

TEST(PhysicsReplayTest, StandingStillStandsTheWholeClip) {
  const core::CheckOutcome outcome = Replay(Motion(3.0, [](double, Eigen::VectorXd*) {}));
  EXPECT_TRUE(outcome.passed) << (outcome.violations.empty() ? "" : outcome.violations[0].what);
  EXPECT_EQ(outcome.figures.at("sim_steps"), 3.0 * kRateHz);
  EXPECT_LT(outcome.figures.at("max_tracking_error_rad"), 0.1);
  // Standing on flat feet, the stance is held by the stable-PD prediction nearly throughout.
  EXPECT_GT(outcome.figures.at("held_stance_fraction"), 0.95);
}

TEST(PhysicsReplayTest, HeldStanceAndBulletContactsAtTheFineRateAgree) {
  // The same gesture with the stance held at 120 Hz (the default) and with the feet on
  // Bullet's contacts alone at 240 Hz (hold_stance off): the robot moves the same.
  const auto motion = Motion(3.0, [](double t, Eigen::VectorXd* q) {
    (*q)[Q("right_shoulder_pitch_joint")] = -1.2 * Ramp(t, 0.0, 1.5);
    (*q)[Q("waist_yaw_joint")] = 0.3 * Ramp(t, 0.5, 2.0);
  });
  const core::CheckOutcome held = Replay(motion);
  core::SafetyConfig::PhysicsReplay fine;
  fine.rate_hz = 240.0;
  fine.hold_stance = false;
  const core::CheckOutcome contacts = Replay(motion, fine);
  ASSERT_TRUE(held.passed);
  ASSERT_TRUE(contacts.passed);
  EXPECT_EQ(contacts.figures.at("held_stance_fraction"), 0.0);
  EXPECT_NEAR(held.figures.at("max_tracking_error_rad"),
              contacts.figures.at("max_tracking_error_rad"), 0.02);
}

TEST(PhysicsReplayTest, ASlowGesturePasses) {
  const auto motion = Motion(3.0, [](double t, Eigen::VectorXd* q) {
    (*q)[Q("right_shoulder_pitch_joint")] = -1.2 * Ramp(t, 0.0, 1.5);
    (*q)[Q("right_elbow_pitch_joint")] = -1.0 * Ramp(t, 0.5, 2.0);
    (*q)[Q("head_yaw_joint")] = 0.4 * Ramp(t, 0.0, 2.0);
  });
  EXPECT_TRUE(Replay(motion).passed);
}

TEST(PhysicsReplayTest, LeaningPastTheToesFalls) {
  const auto motion = Motion(3.0, [](double t, Eigen::VectorXd* q) {
    (*q)[Q("waist_pitch_joint")] = 1.2 * Ramp(t, 0.0, 1.5);
    (*q)[Q("left_shoulder_pitch_joint")] = -1.5 * Ramp(t, 0.0, 1.5);
    (*q)[Q("right_shoulder_pitch_joint")] = -1.5 * Ramp(t, 0.0, 1.5);
  });
  const core::CheckOutcome outcome = Replay(motion);
  ASSERT_FALSE(outcome.passed);
  EXPECT_TRUE(HasViolation(outcome, "fall:"));
  EXPECT_EQ(outcome.violations[0].subject, "pelvis");
  EXPECT_LT(outcome.figures.at("sim_steps"), 3.0 * kRateHz) << "the replay stops at the fall";
  EXPECT_THAT(outcome.notes.back(), HasSubstr("replay stopped"));
}

TEST(PhysicsReplayTest, ATrackingErrorBeyondTheBoundFails) {
  // A 2-rad shoulder swing in 0.15 s asks for more than the 60 N·m actuator delivers.
  const auto motion = Motion(2.0, [](double t, Eigen::VectorXd* q) {
    (*q)[Q("right_shoulder_pitch_joint")] = -2.0 * Ramp(t, 0.5, 0.65);
  });
  core::SafetyConfig::PhysicsReplay params;
  params.max_tracking_error_rad = 0.2;
  const core::CheckOutcome outcome = Replay(motion, params);
  ASSERT_FALSE(outcome.passed);
  EXPECT_TRUE(HasViolation(outcome, "tracking error"));
  bool saturated = false;
  for (const std::string& note : outcome.notes) {
    saturated = saturated || note.rfind("right_shoulder_pitch_joint at its effort limit", 0) == 0;
  }
  EXPECT_TRUE(saturated) << "effort saturation is reported";
}

TEST(PhysicsReplayTest, ABaseTrajectoryIsAssistedAndTheForceReported) {
  // Standing on one leg with the base held by its trajectory: quasi-statically it would tip,
  // but the replay assists the base like a gait controller and reports what that took.
  core::BoundTrajectory motion = Motion(3.0, [](double t, Eigen::VectorXd* q) {
    const double s = Ramp(t, 0.0, 1.0);
    (*q)[Q("left_hip_pitch_joint")] = -0.4 * s;
    (*q)[Q("left_knee_pitch_joint")] = 0.8 * s;
    (*q)[Q("left_ankle_pitch_joint")] = -0.4 * s;
  });
  motion.base_poses.emplace(static_cast<size_t>(motion.num_frames()));
  for (core::BasePose& base : *motion.base_poses) base.position_m.z() = 0.93;
  const core::CheckOutcome outcome = Replay(motion);
  EXPECT_TRUE(outcome.passed);
  EXPECT_GT(outcome.figures.at("max_assist_force_n"), 1.0);
  EXPECT_GT(outcome.figures.at("max_assist_torque_nm"), 1.0);

  // Without the base trajectory the same motion stands free, on one foot, and falls.
  motion.base_poses.reset();
  EXPECT_FALSE(Replay(motion).passed);
}

TEST(PhysicsReplayTest, IsDeterministic) {
  const auto motion = Motion(2.0, [](double t, Eigen::VectorXd* q) {
    (*q)[Q("waist_yaw_joint")] = 0.5 * std::sin(2 * M_PI * 0.5 * t);
  });
  const core::CheckOutcome a = Replay(motion);
  const core::CheckOutcome b = Replay(motion);
  EXPECT_EQ(a.figures, b.figures);
  EXPECT_EQ(a.passed, b.passed);
}

TEST(PhysicsReplayTest, AVendorRobotStandsThroughTheWholeGate) {
  const std::string shared = REHEARSE_SHARED_DATA_DIR;
  const std::string urdf = shared + "/robots/unitree_h1/urdf/h1.urdf";
  if (!std::filesystem::exists(urdf)) GTEST_SKIP() << "third-party data absent: " << urdf;
  core::UrdfLoadOptions options;
  options.packages["h1_description"] = shared + "/robots/unitree_h1";
  const auto h1 = core::LoadRobotModel(urdf, options).model;
  core::BoundTrajectory motion;
  motion.q.setZero(61, h1->num_positions());
  for (int f = 0; f < 61; ++f) {
    motion.times_s.push_back(f / 30.0);
    motion.q(f, h1->FindPosition("left_shoulder_pitch_joint")) = -0.5 * Ramp(f / 30.0, 0.0, 2.0);
  }
  const core::CheckOutcome outcome = PhysicsReplayCheck({}, {}).Run({*h1, motion});
  EXPECT_TRUE(outcome.passed) << (outcome.violations.empty() ? "" : outcome.violations[0].what);
  EXPECT_EQ(outcome.figures.at("sim_steps"), 2.0 * kRateHz);
}

TEST(PhysicsReplayTest, FingerJointsAreTheHandJoints) {
  const std::vector<std::string> fingers = FingerJoints(Humanoid());
  EXPECT_EQ(fingers.size(), 26u);
  for (const std::string& name : fingers) EXPECT_TRUE(name[0] == 'L' || name[0] == 'R') << name;
}

}  // namespace
}  // namespace rehearse::sim
