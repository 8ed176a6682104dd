#include "core/motion/genetic_search.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "tests/core/motion/humanoid58_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

const RobotModel& Humanoid() { return testing::Humanoid58(); }

const Eigen::Isometry3d kXWorldRoot = [] {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0.93);
  return X;
}();

// A gesture of both arms, the waist and the head.
Eigen::VectorXd Gesture() {
  const RobotModel& model = Humanoid();
  Eigen::VectorXd q = model.default_positions();
  q[model.FindPosition("waist_yaw_joint")] = 0.2;
  q[model.FindPosition("head_yaw_joint")] = -0.3;
  q[model.FindPosition("right_shoulder_pitch_joint")] = -0.9;
  q[model.FindPosition("right_shoulder_roll_joint")] = -0.4;
  q[model.FindPosition("right_elbow_pitch_joint")] = -1.1;
  q[model.FindPosition("left_shoulder_pitch_joint")] = -0.4;
  q[model.FindPosition("left_shoulder_roll_joint")] = 0.5;
  q[model.FindPosition("left_elbow_pitch_joint")] = -0.7;
  return q;
}

std::vector<MarkerTarget> TargetsAt(const Eigen::VectorXd& q) {
  const auto X = ForwardKinematics(Humanoid(), kXWorldRoot, q);
  std::vector<MarkerTarget> targets;
  for (const char* name : {"torso", "neck", "head", "left_shoulder", "left_elbow", "left_wrist",
                           "right_shoulder", "right_elbow", "right_wrist"}) {
    const int marker = Humanoid().FindMarker(name);
    targets.push_back({marker, MarkerPosition(Humanoid(), X, marker), 1.0});
  }
  return targets;
}

// The gesture with some joints pushed off, as an IK stuck a little away would leave it.
Eigen::VectorXd Perturbed() {
  Eigen::VectorXd q = Gesture();
  q[Humanoid().FindPosition("waist_yaw_joint")] += 0.08;
  q[Humanoid().FindPosition("right_shoulder_roll_joint")] -= 0.1;
  q[Humanoid().FindPosition("left_elbow_pitch_joint")] += 0.12;
  return q;
}

void ExpectWithinLimits(const Eigen::VectorXd& q) {
  const Eigen::VectorXd lower = Humanoid().lower_limits();
  const Eigen::VectorXd upper = Humanoid().upper_limits();
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    EXPECT_GE(q[k], lower[k]) << Humanoid().position_names()[static_cast<size_t>(k)];
    EXPECT_LE(q[k], upper[k]) << Humanoid().position_names()[static_cast<size_t>(k)];
  }
}

TEST(GaFitnessTest, ZeroWhenMetAndNearTheMeanErrorWhenClose) {
  const std::vector<MarkerTarget> targets = {{0, Eigen::Vector3d(1, 0, 0), 1.0},
                                             {1, Eigen::Vector3d(0, 1, 0), 1.0}};
  EXPECT_DOUBLE_EQ(
      GaFitness({Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}, targets, {}, 0.1), 0.0);
  const double f =
      GaFitness({Eigen::Vector3d(1.01, 0, 0), Eigen::Vector3d(0, 1, 0.03)}, targets, {}, 0.1);
  EXPECT_NEAR(f, 1.0 - 0.5 * (std::exp(-0.01) + std::exp(-0.03)), 1e-12);
  EXPECT_NEAR(f, 0.02, 3e-4);
  // An orientation error of 0.1 rad counts like 1 cm at 0.1 m/rad.
  EXPECT_NEAR(GaFitness({Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)}, targets, {0.1}, 0.1),
              (1.0 - std::exp(-0.01)) / 3.0, 1e-12);
}

TEST(GeneticLocalSearchTest, ImprovesAnOffConfigurationWithinLimits) {
  const GeneticLocalSearch ga(Humanoid(), GaOptions{});
  const GaFrameResult result =
      ga.Refine(kXWorldRoot, TargetsAt(Gesture()), {}, Perturbed(), nullptr, 0.05, 7);
  ASSERT_EQ(result.f_before.size(), 3u);
  EXPECT_GT(result.f_before[0], 0.01);
  // Each stage's f is no worse than before it, and the search as a whole gains a lot.
  EXPECT_LE(result.f_after[0], result.f_before[0]);
  EXPECT_LE(result.f_after[1], result.f_after[0] + 1e-12);
  EXPECT_LE(result.f_after[2], result.f_after[1] + 1e-12);
  EXPECT_LT(result.f_after[2], 0.5 * result.f_before[0]);
  EXPECT_GE(result.rounds, 1);
  EXPECT_GT(result.evaluations, 100);
  ExpectWithinLimits(result.q);
}

TEST(GeneticLocalSearchTest, SameSeedSameResultOtherSeedOtherSearch) {
  const GeneticLocalSearch ga(Humanoid(), GaOptions{});
  const auto targets = TargetsAt(Gesture());
  const GaFrameResult a = ga.Refine(kXWorldRoot, targets, {}, Perturbed(), nullptr, 0.05, 11);
  const GaFrameResult b = ga.Refine(kXWorldRoot, targets, {}, Perturbed(), nullptr, 0.05, 11);
  const GaFrameResult c = ga.Refine(kXWorldRoot, targets, {}, Perturbed(), nullptr, 0.05, 12);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.f_after, b.f_after);
  EXPECT_NE(a.q, c.q);
}

TEST(GeneticLocalSearchTest, LeavesAConfigurationThatMeetsTheThresholds) {
  const GeneticLocalSearch ga(Humanoid(), GaOptions{});
  const GaFrameResult result =
      ga.Refine(kXWorldRoot, TargetsAt(Gesture()), {}, Gesture(), nullptr, 0.05, 1);
  EXPECT_EQ(result.rounds, 0);
  EXPECT_EQ(result.q, Gesture());
  EXPECT_LT(result.f_after[2], 1e-9);
}

TEST(GeneticLocalSearchTest, NeverStepsFasterThanTheSpeedBudgetFromThePreviousFrame) {
  GaOptions options;
  options.speed_fraction = 0.5;
  const GeneticLocalSearch ga(Humanoid(), options);
  // The previous frame is the IK result itself, at 120 fps: the budget is 0.5 · v / 120.
  const double dt = 1.0 / 120.0;
  const Eigen::VectorXd q_previous = Perturbed();
  const GaFrameResult result =
      ga.Refine(kXWorldRoot, TargetsAt(Gesture()), {}, Perturbed(), &q_previous, dt, 3);
  const Eigen::VectorXd velocity = Humanoid().velocity_limits();
  for (Eigen::Index k = 0; k < result.q.size(); ++k) {
    EXPECT_LE(std::abs(result.q[k] - q_previous[k]), 0.5 * velocity[k] * dt + 1e-12)
        << Humanoid().position_names()[static_cast<size_t>(k)];
  }
  EXPECT_LT(result.f_after[2], result.f_before[0]);
}

TEST(GeneticLocalSearchTest, UsesOrientationTargets) {
  const RobotModel& model = Humanoid();
  const int head = model.FindLink("head_pitch_link");
  ASSERT_GE(head, 0);
  const auto X = ForwardKinematics(model, kXWorldRoot, Gesture());
  const std::vector<OrientationTarget> orientations = {
      {head, Eigen::Quaterniond(X[static_cast<size_t>(head)].linear()), 0.3}};
  // Head yaw off by 0.2 rad: the markers barely see it, the orientation does.
  Eigen::VectorXd q = Gesture();
  q[model.FindPosition("head_yaw_joint")] += 0.2;
  const GeneticLocalSearch ga(model, GaOptions{});
  const int yaw = model.FindPosition("head_yaw_joint");
  const GaFrameResult with =
      ga.Refine(kXWorldRoot, TargetsAt(Gesture()), orientations, q, nullptr, 0.05, 5);
  const GaFrameResult without =
      ga.Refine(kXWorldRoot, TargetsAt(Gesture()), {}, q, nullptr, 0.05, 5);
  const double error_with = std::abs(with.q[yaw] - Gesture()[yaw]);
  EXPECT_LT(error_with, 0.15);
  EXPECT_LT(error_with, std::abs(without.q[yaw] - Gesture()[yaw]) - 0.05);
}

TEST(GeneticLocalSearchTest, RefusesBadOptions) {
  GaOptions options;
  options.population = 2;
  EXPECT_THAT([&] { GeneticLocalSearch(Humanoid(), options); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("population")));
  options = GaOptions{};
  options.stages = {{"body", {"tail_joint"}, 0.001}};
  EXPECT_THAT([&] { GeneticLocalSearch(Humanoid(), options); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("'tail_joint'")));
}

}  // namespace
}  // namespace rehearse::core
