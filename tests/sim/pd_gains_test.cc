#include "sim/pd_gains.h"

#include <random>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"
#include "sim/robot_builder.h"
#include "tests/sim/sim_test_util.h"

namespace rehearse::sim {
namespace {

core::LoadedRobot LoadTestArm() { return core::LoadRobotModel(testing::TestData("test_arm.urdf")); }

RobotBuildOptions FixedFree() {
  RobotBuildOptions options;
  options.fixed_base = true;
  options.joint_limits = false;
  options.ground_collision = false;
  options.self_collision = false;
  return options;
}

TEST(PdGainsTest, MassMatrixMatchesBulletResponseToUnitTorques) {
  // At rest, without gravity, one step under torque e_k gives v = dt·M⁻¹e_k: Bullet's column
  // of M⁻¹ from the built multibody against ours from the URDF.
  const auto loaded = LoadTestArm();
  const core::RobotModel& model = *loaded.model;
  std::mt19937 rng(5);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
  const Eigen::MatrixXd M = JointSpaceMassMatrix(model, q);
  ASSERT_EQ(M.rows(), model.num_positions());
  EXPECT_LT((M - M.transpose()).norm(), 1e-14);
  const Eigen::MatrixXd M_inv = M.inverse();

  WorldOptions world_options;
  world_options.ground = false;
  world_options.gravity_world.setZero();
  for (int k = 0; k < model.num_positions(); ++k) {
    World world(world_options);
    SimRobot& robot = AddRobot(world, model, FixedFree());
    robot.SetState(Eigen::Isometry3d::Identity(), q);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.num_positions());
    tau[k] = 1.0;
    // A pure feed-forward torque through the PD path with zero gains.
    robot.SetPdTargets(q, Eigen::VectorXd::Zero(model.num_positions()), &tau);
    ASSERT_EQ(world.Step(), StepStatus::kOk);
    const Eigen::VectorXd column = robot.JointVelocities() / world.dt_s();
    EXPECT_LT((column - M_inv.col(k)).norm(), 1e-9 * M_inv.col(k).norm()) << "coordinate " << k;
  }
}

TEST(PdGainsTest, EffectiveInertiaOfAPendulumIsItsInertiaAboutTheAxis) {
  const auto loaded = core::LoadRobotModelFromString(R"(<?xml version="1.0"?>
<robot name="p">
  <link name="mount"/>
  <joint name="hinge" type="revolute">
    <parent link="mount"/><child link="bob"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="10"/>
  </joint>
  <link name="bob">
    <inertial><origin xyz="0 0 -0.5"/><mass value="2"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>)",
                                                     "p.urdf");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(1);
  EXPECT_NEAR(EffectiveJointInertia(*loaded.model, q)[0], 0.02 + 2.0 * 0.25, 1e-12);
  const PdGains gains = StablePdGains(*loaded.model, q, 1.0 / 240.0, 10.0);
  EXPECT_DOUBLE_EQ(gains.natural_frequency_rad_s, 10.0);
  EXPECT_NEAR(gains.kp[0], 0.52 * 100.0, 1e-9);
  EXPECT_NEAR(gains.kd[0], 2.0 * 0.52 * 10.0, 1e-9);
  // Asking for more than the step allows is capped: ω·dt = 0.5 · 0.83 for one joint at ζ = 1.
  const PdGains capped = StablePdGains(*loaded.model, q, 1.0 / 240.0, 1e4);
  EXPECT_NEAR(capped.natural_frequency_rad_s * (1.0 / 240.0), 0.5 * 2.0 * (std::sqrt(2.0) - 1.0),
              1e-12);
}

TEST(PdGainsTest, EffectiveInertiaNeverExceedsTheMassMatrixDiagonal) {
  const auto loaded = LoadTestArm();
  std::mt19937 rng(6);
  const Eigen::VectorXd q = testing::RandomConfiguration(*loaded.model, &rng);
  for (bool floating : {false, true}) {
    const Eigen::VectorXd m = EffectiveJointInertia(*loaded.model, q, floating);
    const Eigen::MatrixXd M = JointSpaceMassMatrix(*loaded.model, q, floating);
    const int offset = floating ? 6 : 0;
    for (int k = 0; k < m.size(); ++k) {
      EXPECT_GT(m[k], 0.0);
      EXPECT_LE(m[k], M(offset + k, offset + k) * (1.0 + 1e-12));
    }
  }
}

// Explicit PD hanging in the air under gravity: the largest joint speed over the last second.
double RestlessnessUnderExplicitPd(const core::RobotModel& model, const PdGains& gains) {
  World world;
  SimRobot& robot = AddRobot(world, model, FixedFree());
  const Eigen::VectorXd q0 = model.default_positions();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = 2.0;
  robot.SetState(X, q0);
  robot.SetPdGains(gains.kp, gains.kd);
  robot.SetPdTargets(q0, Eigen::VectorXd::Zero(model.num_positions()));
  double restless = 0.0;
  for (int i = 0; i < 3 * 240; ++i) {
    if (world.Step() != StepStatus::kOk) return 1e9;
    if (i >= 2 * 240) restless = std::max(restless, robot.JointVelocities().cwiseAbs().maxCoeff());
  }
  return restless;
}

TEST(PdGainsTest, StableGainsSettleAndFourTimesStifferOnesDoNot) {
  const auto loaded = LoadTestArm();
  const core::RobotModel& model = *loaded.model;
  const double dt = 1.0 / 240.0;
  const PdGains gains = StablePdGains(model, model.default_positions(), dt, 1e4);
  EXPECT_LT(gains.natural_frequency_rad_s, 0.5 / dt);
  EXPECT_LT(RestlessnessUnderExplicitPd(model, gains), 1e-6);
  // Beyond the stability limit (fraction 0.5 → 2 × the limit at ζ = 1).
  PdGains stiff = gains;
  stiff.kp *= 16.0;
  stiff.kd *= 4.0;
  EXPECT_GT(RestlessnessUnderExplicitPd(model, stiff), 1.0);
}

TEST(PdGainsTest, RefusesBadArguments) {
  const auto loaded = LoadTestArm();
  const Eigen::VectorXd q = loaded.model->default_positions();
  EXPECT_THROW(StablePdGains(*loaded.model, q, 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(StablePdGains(*loaded.model, q, 1.0 / 240, -1.0), std::invalid_argument);
  EXPECT_THROW(EffectiveJointInertia(*loaded.model, Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::sim
