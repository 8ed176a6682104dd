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

TEST(ContactStablePdTest, ClampedTorquesSolveAgainWithTheLimitAsTheTorque) {
  // The pendulum of HeldSupportTakesTheLoadOffTheJoint with the base held, without gravity: a
  // 10 N·m limit below the PD torque makes the joint a 10 N·m torque source, and the prediction
  // is that of 10 N·m on 1 kg·m² (not of the unclamped torque).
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
  const Eigen::Matrix<double, 6, 1> still = Eigen::Matrix<double, 6, 1>::Zero();
  constexpr double kDt = 1.0 / 240.0;
  ContactStablePd spd;
  spd.ComputeDynamics(tree, 1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const double unclamped = spd.Torques(tree, {0}, kp, kd, error, zero, zero, zero, still, kDt)[0];
  ASSERT_GT(unclamped, 10.0);
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, 10.0);
  const double clamped =
      spd.ClampedTorques(tree, {0}, kp, kd, error, zero, zero, zero, still, kDt, limit, nullptr)[0];
  EXPECT_DOUBLE_EQ(clamped, 10.0);
  EXPECT_TRUE(spd.saturated()[0]);
  EXPECT_TRUE(spd.consistent());
  EXPECT_NEAR(spd.accelerations()[6], 10.0, 1e-6);
  // The hold on the base cancels the motor's reaction on it, −10 N·m about z.
  ASSERT_EQ(spd.support_wrenches().size(), 6);
  EXPECT_NEAR(spd.support_wrenches()[2], 10.0, 1e-6);
  // A limit above the PD torque changes nothing.
  const Eigen::VectorXd loose = Eigen::VectorXd::Constant(1, 1e6);
  EXPECT_NEAR(
      spd.ClampedTorques(tree, {0}, kp, kd, error, zero, zero, zero, still, kDt, loose, nullptr)[0],
      unclamped, 1e-9);
  EXPECT_FALSE(spd.saturated()[0]);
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

// Held stance at 120 Hz with released steps split in two, as the physics replay runs it.
void HeldStance(RobotBuildOptions* build) {
  build->pd_mode = PdMode::kStableContact;
  build->hold_supports = true;
  build->support_links = {"left_ankle_roll_link", "right_ankle_roll_link"};
}
void At120HzSplitInTwo(WorldOptions* world) {
  world->dt_s = 1.0 / 120.0;
  world->release_substeps = 2;
}

TEST_F(StableContactPdTest, HeldStanceCarriesTheWholeWeight) {
  WorldOptions world_options;
  world_options.solver_iterations = 5;
  world_options.warm_start_contacts = true;
  At120HzSplitInTwo(&world_options);
  World world(world_options);
  RobotBuildOptions build;
  build.self_collision = false;
  HeldStance(&build);
  SimRobot& robot = AddRobot(world, model(), build);
  const Eigen::VectorXd q0 = model().default_positions();
  const Eigen::VectorXd kp = 20.0 * model().effort_limits();
  robot.SetPdGains(kp, 0.05 * kp);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 0.93;
  robot.SetState(X, q0);
  robot.SetPdTargets(q0, Eigen::VectorXd::Zero(q0.size()));
  for (int step = 0; step < 120; ++step) ASSERT_EQ(world.Step(), StepStatus::kOk);
  ASSERT_EQ(robot.held_supports().size(), 2u);
  EXPECT_GT(robot.held_steps(), 110);
  // The held feet report the hold's normal force: together the robot's weight.
  double total_n = 0.0;
  for (const Contact& contact : robot.GroundContacts()) total_n += contact.normal_force_n;
  EXPECT_NEAR(total_n, 9.81 * model().total_mass_kg(), 0.03 * 9.81 * model().total_mass_kg());
}

TEST_F(StableContactPdTest, HeldStanceStandsAnElbowStepWithSaturation) {
  const int elbow = Q("right_elbow_pitch_joint");
  const testing::StandingFigures figures = testing::RunStanding(
      model(), 2.0, [elbow](double t, Eigen::VectorXd* q) { (*q)[elbow] = t >= 0.2 ? -1.5 : 0.0; },
      5, HeldStance, At120HzSplitInTwo);
  testing::ExpectStands(figures);
  EXPECT_GT(figures.saturated_steps, 0);
  EXPECT_LE(figures.max_abs_torque_over_limit, 1.0 + 1e-9);
  EXPECT_GT(figures.held_steps, figures.steps * 9 / 10);
}

TEST_F(StableContactPdTest, TheHoldIsReleasedWhenTheRobotTips) {
  // Leaning past the toes: the centre of pressure the hold would need leaves the soles, the
  // feet go to Bullet's contacts (in 240-Hz substeps) and the robot falls.
  const int waist = Q("waist_pitch_joint");
  const int left = Q("left_shoulder_pitch_joint");
  const int right = Q("right_shoulder_pitch_joint");
  const testing::StandingFigures figures = testing::RunStanding(
      model(), 3.0,
      [&](double t, Eigen::VectorXd* q) {
        (*q)[waist] = 1.2 * testing::Ramp(t, 0.0, 1.5);
        (*q)[left] = -1.5 * testing::Ramp(t, 0.0, 1.5);
        (*q)[right] = -1.5 * testing::Ramp(t, 0.0, 1.5);
      },
      5, HeldStance, At120HzSplitInTwo);
  EXPECT_GT(figures.max_tilt_rad, 0.5);
  EXPECT_GT(figures.split_steps, 0);
  EXPECT_LT(figures.held_steps, figures.steps - figures.split_steps / 2);
}

TEST_F(StableContactPdTest, TheHoldNeedsFriction) {
  // A fast waist twist on a floor of friction 0.05: the torsion and shear the hold would need
  // exceed friction, so those steps are released (and split), far more than at friction 1.
  const int waist = Q("waist_yaw_joint");
  auto twist = [waist](double t, Eigen::VectorXd* q) {
    (*q)[waist] = 0.8 * std::sin(2 * M_PI * 1.0 * t);
  };
  const testing::StandingFigures grippy =
      testing::RunStanding(model(), 2.0, twist, 5, HeldStance, At120HzSplitInTwo);
  const testing::StandingFigures slippery = testing::RunStanding(
      model(), 2.0, twist, 5,
      [](RobotBuildOptions* build) {
        HeldStance(build);
        build->friction = 0.05;
      },
      At120HzSplitInTwo);
  EXPECT_GT(slippery.split_steps, grippy.split_steps + 20);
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
