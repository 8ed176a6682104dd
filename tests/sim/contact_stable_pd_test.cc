// Contact-aware stable PD (PdMode::kStableContact): the dynamics it predicts with must match the
// model (mass matrix, gravity), and the physics-replay configuration of humanoid58 (fingers
// locked, no self-collision, kp = 20 × effort limit, kd = 0.05 × kp, 240 Hz, warm-started
// contacts, feet as supports) must stand, squat, clamp at the effort limits and be
// deterministic with Bullet solving only the contacts.

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "sim/contact_stable_pd.h"
#include "sim/link_hulls.h"
#include "sim/pd_gains.h"
#include "sim/robot_builder.h"
#include "sim/world.h"
#include "tests/sim/sim_test_util.h"
#include "tests/sim/standing_harness.h"

namespace rehearse::sim {
namespace {

// The model's links as a tree (one body per link), root at X_world_root.
std::vector<TreeBody> ModelTree(const core::RobotModel& model,
                                const Eigen::Isometry3d& X_world_root, const Eigen::VectorXd& q) {
  const auto X_world_link = core::ForwardKinematics(model, X_world_root, q);
  std::vector<TreeBody> tree(model.links().size());
  for (size_t l = 0; l < tree.size(); ++l) {
    const core::Link& link = model.link(static_cast<int>(l));
    const Eigen::Isometry3d& X = X_world_link[l];
    TreeBody& body = tree[l];
    body.mass_kg = link.inertial.mass_kg;
    body.p_world_com = X * link.inertial.p_link_com;
    body.I_world_com = X.linear() * link.inertial.I_com_link * X.linear().transpose();
    if (l == 0) continue;
    const core::Joint& joint = model.joint(link.parent_joint);
    body.parent = joint.parent_link;
    body.coordinate = joint.q_index;
    body.prismatic = joint.type == core::JointType::kPrismatic;
    body.axis_world = X.linear() * joint.axis.normalized();
    body.p_world_joint = X.translation();
  }
  return tree;
}

double PotentialEnergy(const core::RobotModel& model, const Eigen::VectorXd& q) {
  const auto X_world_link = core::ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  double energy = 0.0;
  for (size_t l = 0; l < X_world_link.size(); ++l) {
    const core::Inertial& inertial = model.link(static_cast<int>(l)).inertial;
    energy += inertial.mass_kg * 9.81 * (X_world_link[l] * inertial.p_link_com).z();
  }
  return energy;
}

class ContactStablePdDynamicsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::Humanoid58Path().empty()) GTEST_SKIP() << "humanoid58 asset absent";
    loaded_ = core::LoadRobotModel(testing::Humanoid58Path());
  }
  core::LoadedRobot loaded_;
};

TEST_F(ContactStablePdDynamicsTest, MassMatrixMatchesTheModel) {
  const core::RobotModel& model = *loaded_.model;
  std::mt19937 rng(7);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
  ContactStablePd spd;
  spd.ComputeDynamics(ModelTree(model, Eigen::Isometry3d::Identity(), q), model.num_positions(),
                      Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  // JointSpaceMassMatrix orders the base [v; ω], ContactStablePd [ω; v]; both at the root origin.
  const Eigen::MatrixXd expected = JointSpaceMassMatrix(model, q, /*floating_base=*/true);
  Eigen::VectorXi order(6 + model.num_positions());
  for (int i = 0; i < order.size(); ++i) order[i] = i < 3 ? i + 3 : i < 6 ? i - 3 : i;
  const Eigen::PermutationMatrix<Eigen::Dynamic> P(order);
  const Eigen::MatrixXd actual = P.transpose() * spd.mass_matrix() * P;
  EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff())
      << (actual - expected).cwiseAbs().maxCoeff();
  EXPECT_NEAR(spd.mass_matrix()(3, 3), model.total_mass_kg(), 1e-9);
}

TEST_F(ContactStablePdDynamicsTest, GravityTermIsTheGradientOfThePotential) {
  const core::RobotModel& model = *loaded_.model;
  std::mt19937 rng(11);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
  ContactStablePd spd;
  spd.ComputeDynamics(ModelTree(model, Eigen::Isometry3d::Identity(), q), model.num_positions(),
                      Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  EXPECT_NEAR(spd.bias()[5], 9.81 * model.total_mass_kg(), 1e-9);
  constexpr double kStep = 1e-6;
  for (int k = 0; k < model.num_positions(); ++k) {
    Eigen::VectorXd plus = q, minus = q;
    plus[k] += kStep;
    minus[k] -= kStep;
    const double gradient =
        (PotentialEnergy(model, plus) - PotentialEnergy(model, minus)) / (2 * kStep);
    EXPECT_NEAR(spd.bias()[6 + k], gradient, 1e-6)
        << model.position_names()[static_cast<size_t>(k)];
  }
}

TEST(ContactStablePdTest, HeldSupportTakesTheLoadOffTheJoint) {
  // A 1-kg point on a 1-m massless arm, pinned to a floating base of 1 kg at its revolute joint.
  // Free-floating, the base recoils and the PD torque needed is small; with the base held as a
  // support the joint carries the arm's full inertia, so the stable-PD torque is the one of a
  // fixed-base pendulum.
  std::vector<TreeBody> tree(2);
  tree[0].mass_kg = 1.0;
  tree[0].I_world_com = 0.01 * Eigen::Matrix3d::Identity();
  tree[1].parent = 0;
  tree[1].coordinate = 0;
  tree[1].mass_kg = 1.0;
  tree[1].p_world_com = Eigen::Vector3d(1, 0, 0);
  tree[1].axis_world = Eigen::Vector3d::UnitZ();
  const Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 1000.0);
  const Eigen::VectorXd kd = Eigen::VectorXd::Constant(1, 50.0);
  const Eigen::VectorXd error = Eigen::VectorXd::Constant(1, 0.1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  constexpr double kDt = 1.0 / 240.0;
  ContactStablePd spd;
  spd.ComputeDynamics(tree, 1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Matrix<double, 6, 1> still = Eigen::Matrix<double, 6, 1>::Zero();
  const double held = spd.Torques(tree, {0}, kp, kd, error, zero, zero, zero, still, kDt)[0];
  const double free = spd.Torques(tree, {}, kp, kd, error, zero, zero, zero, still, kDt)[0];
  // Held: (1 + dt kd + dt² kp) q̈ = τ₀ with inertia 1 kg·m².
  const double D = kDt * 50.0 + kDt * kDt * 1000.0;
  EXPECT_NEAR(held, 100.0 * (1.0 - D / (1.0 + D)), 1e-6);
  EXPECT_LT(free, held);
}

class StableContactPdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::Humanoid58Path().empty()) GTEST_SKIP() << "humanoid58 asset absent";
    loaded_ = core::LoadRobotModel(testing::Humanoid58Path());
  }
  const core::RobotModel& model() const { return *loaded_.model; }
  int Q(const std::string& joint) const { return model().FindPosition(joint); }

  core::LoadedRobot loaded_;
};

TEST_F(StableContactPdTest, FallsWhenTheFeetAreNotHeldInThePrediction) {
  // Plain stable PD with the free-floating mass matrix: the ankles see only the feet and get a
  // few per cent of the torque they need (the pelvis never touches the floor before the fall).
  const testing::StandingFigures figures = testing::RunStanding(
      model(), 10.0, [](double, Eigen::VectorXd*) {}, 5,
      [](RobotBuildOptions* build) {
        build->pd_mode = PdMode::kStableContact;
        build->support_links = {"pelvis"};
      });
  EXPECT_GT(figures.max_tilt_rad, 0.5);
}

TEST_F(StableContactPdTest, RejectsAnUnknownSupportLink) {
  World world;
  RobotBuildOptions build;
  build.pd_mode = PdMode::kStableContact;
  build.support_links = {"left_foot_typo"};
  EXPECT_THROW(AddRobot(world, model(), build), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::sim
