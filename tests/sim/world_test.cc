#include "sim/world.h"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"
#include "sim/robot_builder.h"
#include "tests/sim/sim_test_util.h"

namespace rehearse::sim {
namespace {

constexpr double kG = 9.81;

// A hinge about y at the origin of a fixed mount, carrying a bob of mass m whose centre of mass
// lies at distance L along `com_direction` ("0 0 -1": hanging; "1 0 0": horizontal). The bob's
// inertial frame is rotated and its inertia not diagonal, so the test also covers frames.
std::string PendulumUrdf(const std::string& com_xyz, double effort) {
  return R"(<?xml version="1.0"?>
<robot name="pendulum">
  <link name="mount">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="mount"/><child link="bob"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort=")" +
         std::to_string(effort) + R"(" velocity="10"/>
  </joint>
  <link name="bob">
    <inertial>
      <origin xyz=")" +
         com_xyz + R"(" rpy="0.3 -0.5 0.8"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="-0.0003" iyy="0.006" iyz="0.0002" izz="0.005"/>
    </inertial>
    <collision><origin xyz=")" +
         com_xyz + R"("/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
</robot>
)";
}

struct Pendulum {
  core::LoadedRobot loaded;
  double mass_kg = 0.0;
  double arm_m = 0.0;
  double inertia_about_axis = 0.0;  // kg·m² about the hinge axis
};

Pendulum MakePendulum(const std::string& com_xyz, double effort = 100.0) {
  Pendulum p;
  p.loaded = core::LoadRobotModelFromString(PendulumUrdf(com_xyz, effort), "pendulum.urdf");
  const core::Inertial& bob = p.loaded.model->link(p.loaded.model->FindLink("bob")).inertial;
  p.mass_kg = bob.mass_kg;
  p.arm_m = bob.p_link_com.norm();
  const Eigen::Vector3d c = bob.p_link_com;
  p.inertia_about_axis = bob.I_com_link(1, 1) + bob.mass_kg * (c.x() * c.x() + c.z() * c.z());
  return p;
}

RobotBuildOptions FixedNoLimits() {
  RobotBuildOptions options;
  options.fixed_base = true;
  options.joint_limits = false;
  options.ground_collision = false;
  return options;
}

TEST(WorldTest, RefusesBadOptions) {
  WorldOptions options;
  options.dt_s = 0.0;
  EXPECT_THROW(World{options}, std::invalid_argument);
  options = WorldOptions{};
  options.solver_iterations = 0;
  EXPECT_THROW(World{options}, std::invalid_argument);
}

TEST(WorldTest, StepAdvancesTimeByExactlyDt) {
  World world;
  for (int i = 0; i < 240; ++i) ASSERT_EQ(world.Step(), StepStatus::kOk);
  EXPECT_EQ(world.num_steps(), 240);
  EXPECT_DOUBLE_EQ(world.time_s(), 1.0);
}

TEST(WorldTest, PendulumMatchesSmallOscillationPeriod) {
  const Pendulum p = MakePendulum("0 0 -0.4");
  World world;
  SimRobot& robot = AddRobot(world, *p.loaded.model, FixedNoLimits());
  Eigen::VectorXd q(1);
  q << 0.05;
  robot.SetState(Eigen::Isometry3d::Identity(), q);
  const double expected_period_s =
      2.0 * M_PI * std::sqrt(p.inertia_about_axis / (p.mass_kg * kG * p.arm_m));

  // Times of downward zero crossings (q from + to −), linearly interpolated.
  std::vector<double> crossings;
  double previous = q[0];
  for (int i = 0; i < 240 * 10; ++i) {
    ASSERT_EQ(world.Step(), StepStatus::kOk);
    const double now = robot.JointPositions()[0];
    if (previous > 0.0 && now <= 0.0) {
      const double fraction = previous / (previous - now);
      crossings.push_back((static_cast<double>(i) + fraction) * world.dt_s());
    }
    previous = now;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured_period_s =
      (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured_period_s, expected_period_s, 0.01 * expected_period_s)
      << "expected " << expected_period_s << " s";
  // No damping: the amplitude stays (within integrator error).
  double amplitude = 0.0;
  for (int i = 0; i < 240 * 2; ++i) {
    ASSERT_EQ(world.Step(), StepStatus::kOk);
    amplitude = std::max(amplitude, std::abs(robot.JointPositions()[0]));
  }
  EXPECT_NEAR(amplitude, 0.05, 0.002);
}

class PdModeTest : public ::testing::TestWithParam<PdMode> {
 protected:
  RobotBuildOptions Options() const {
    RobotBuildOptions options = FixedNoLimits();
    options.pd_mode = GetParam();
    return options;
  }
};

INSTANTIATE_TEST_SUITE_P(BothModes, PdModeTest,
                         ::testing::Values(PdMode::kExplicitTorque, PdMode::kImplicit),
                         [](const ::testing::TestParamInfo<PdMode>& param_info) {
                           return param_info.param == PdMode::kImplicit ? std::string("Implicit")
                                                                        : std::string("Explicit");
                         });

TEST_P(PdModeTest, PdHoldsHorizontalArmWithSteadyStateErrorTauOverKp) {
  // COM at +x: gravity pulls the arm down, which is +q about +y.
  const Pendulum p = MakePendulum("0.4 0 0");
  World world;
  SimRobot& robot = AddRobot(world, *p.loaded.model, Options());
  robot.SetState(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(1));
  const double kp = 400.0;
  const double kd = 2.0 * std::sqrt(kp * p.inertia_about_axis);  // critically damped
  robot.SetPdGains(Eigen::VectorXd::Constant(1, kp), Eigen::VectorXd::Constant(1, kd));
  robot.SetPdTargets(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  for (int i = 0; i < 240 * 5; ++i) ASSERT_EQ(world.Step(), StepStatus::kOk);

  const double tau_g = p.mass_kg * kG * p.arm_m;
  const double q_ss = robot.JointPositions()[0];
  EXPECT_NEAR(q_ss, tau_g / kp, 0.01 * tau_g / kp);
  // Exactly: kp·q = τ_g·cos(q).
  EXPECT_NEAR(kp * q_ss, tau_g * std::cos(q_ss), 1e-6);
  EXPECT_NEAR(robot.JointVelocities()[0], 0.0, 1e-9);
  EXPECT_NEAR(robot.applied_torques()[0], -kp * q_ss, 1e-6 * kp * q_ss);
  EXPECT_FALSE(robot.saturated()[0]);
}

TEST_P(PdModeTest, PdTorqueClampsAtTheEffortLimit) {
  const Pendulum p = MakePendulum("0.4 0 0", /*effort=*/1.0);
  World world;
  SimRobot& robot = AddRobot(world, *p.loaded.model, Options());
  robot.SetState(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(1));
  robot.SetPdGains(Eigen::VectorXd::Constant(1, 1000.0), Eigen::VectorXd::Constant(1, 10.0));
  robot.SetPdTargets(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  ASSERT_EQ(world.Step(), StepStatus::kOk);
  // First step: at the target, no torque needed yet (explicit); implicitly the motor already
  // meets the fall within its limit.
  if (GetParam() == PdMode::kExplicitTorque) {
    EXPECT_FALSE(robot.saturated()[0]);
  }
  for (int i = 0; i < 60; ++i) ASSERT_EQ(world.Step(), StepStatus::kOk);
  // 1 N·m cannot hold 5.9 N·m of gravity: the motor pushes back at its limit and loses.
  EXPECT_TRUE(robot.saturated()[0]);
  EXPECT_NEAR(robot.applied_torques()[0], -1.0, 1e-12);
  EXPECT_GT(robot.JointPositions()[0], 0.3);
  EXPECT_GE(robot.saturation_counts()[0], 50);
  robot.ResetSaturationCounts();
  EXPECT_EQ(robot.saturation_counts()[0], 0);

  robot.DisablePd();
  ASSERT_EQ(world.Step(), StepStatus::kOk);
  EXPECT_DOUBLE_EQ(robot.applied_torques()[0], 0.0);
}

TEST(WorldTest, JointLimitStopsTheFall) {
  const Pendulum p = MakePendulum("0.4 0 0");
  World world;
  RobotBuildOptions options = FixedNoLimits();
  options.joint_limits = true;
  SimRobot& robot = AddRobot(world, *p.loaded.model, options);
  Eigen::VectorXd q(1);
  q << 2.9;  // limit at 3
  robot.SetState(Eigen::Isometry3d::Identity(), q);
  for (int i = 0; i < 240 * 3; ++i) ASSERT_EQ(world.Step(), StepStatus::kOk);
  EXPECT_LT(robot.JointPositions()[0], 3.0 + 0.01);
}

// Runs the test arm, dropped on the floor under PD, and returns every number of its state.
std::vector<double> RunArm(const core::RobotModel& model, int steps, PdMode mode) {
  World world;
  RobotBuildOptions options;
  options.self_collision = true;
  options.pd_mode = mode;
  SimRobot& robot = AddRobot(world, model, options);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.0, 0.3);
  X.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::VectorXd q_ref = Eigen::VectorXd::Constant(model.num_positions(), 0.05);
  robot.SetState(X, q_ref);
  robot.SetPdGains(Eigen::VectorXd::Constant(model.num_positions(), 5.0),
                   Eigen::VectorXd::Constant(model.num_positions(), 0.05));
  std::vector<double> trace;
  for (int i = 0; i < steps; ++i) {
    Eigen::VectorXd target = q_ref;
    target[0] = 0.5 * std::sin(0.01 * i);
    robot.SetPdTargets(target, Eigen::VectorXd::Zero(model.num_positions()));
    EXPECT_EQ(world.Step(), StepStatus::kOk);
    const Eigen::VectorXd q = robot.JointPositions();
    const Eigen::VectorXd v = robot.JointVelocities();
    const Eigen::Isometry3d base = robot.BasePose();
    const BaseVelocity base_velocity = robot.BaseVelocityWorld();
    trace.insert(trace.end(), q.data(), q.data() + q.size());
    trace.insert(trace.end(), v.data(), v.data() + v.size());
    trace.insert(trace.end(), base.matrix().data(), base.matrix().data() + 16);
    trace.insert(trace.end(), base_velocity.v_world_root.data(),
                 base_velocity.v_world_root.data() + 3);
    trace.insert(trace.end(), base_velocity.w_world_root.data(),
                 base_velocity.w_world_root.data() + 3);
  }
  return trace;
}

TEST_P(PdModeTest, SameInputsGiveBitIdenticalStates) {
  const auto loaded = core::LoadRobotModel(testing::TestData("test_arm.urdf"));
  const std::vector<double> a = RunArm(*loaded.model, 600, GetParam());
  const std::vector<double> b = RunArm(*loaded.model, 600, GetParam());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  // The run did something: the arm fell and moved.
  EXPECT_NE(a[a.size() - 1], a[a.size() / 2]);
}

// A 15 g fingertip on a hinge: stiff real-actuator gains are far beyond what explicit PD at
// 240 Hz tolerates (kp·dt²/I ≈ 11 > 4), while the implicit PD holds the target.
std::string FingertipUrdf() {
  return R"(<?xml version="1.0"?>
<robot name="fingertip">
  <link name="knuckle">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="flex" type="revolute">
    <parent link="knuckle"/><child link="phalanx"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="3" velocity="5"/>
  </joint>
  <link name="phalanx">
    <inertial>
      <origin xyz="0.02 0 0"/><mass value="0.015"/>
      <inertia ixx="3.7e-7" iyy="1.8e-6" izz="1.8e-6" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
)";
}

TEST(WorldTest, ImplicitPdIsStableWhereExplicitPdDiverges) {
  const auto loaded = core::LoadRobotModelFromString(FingertipUrdf(), "fingertip.urdf");
  const Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 5.0);
  const Eigen::VectorXd kd = Eigen::VectorXd::Constant(1, 0.05);
  const Eigen::VectorXd target = Eigen::VectorXd::Constant(1, 0.5);
  double worst_explicit = 0.0;
  double last_implicit = 0.0;
  for (PdMode mode : {PdMode::kExplicitTorque, PdMode::kImplicit}) {
    World world;
    RobotBuildOptions options = FixedNoLimits();
    options.pd_mode = mode;
    SimRobot& robot = AddRobot(world, *loaded.model, options);
    robot.SetPdGains(kp, kd);
    robot.SetPdTargets(target, Eigen::VectorXd::Zero(1));
    for (int i = 0; i < 240; ++i) {
      const StepStatus status = world.Step();
      const double error = std::abs(robot.JointPositions()[0] - target[0]);
      if (mode == PdMode::kExplicitTorque) {
        worst_explicit = std::max(worst_explicit, status == StepStatus::kOk ? error : 1e9);
      } else {
        ASSERT_EQ(status, StepStatus::kOk);
        last_implicit = error;
      }
    }
  }
  EXPECT_GT(worst_explicit, 1.0);
  // Static error: gravity torque / kp = 0.015·9.81·0.02 / 5 ≈ 0.6 mrad.
  EXPECT_LT(last_implicit, 1e-3);
}

TEST(WorldTest, FloatingBaseFallsFreely) {
  const auto loaded = core::LoadRobotModel(testing::TestData("test_arm.urdf"));
  WorldOptions options;
  options.ground = false;
  World world(options);
  SimRobot& robot = AddRobot(world, *loaded.model);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 10);
  robot.SetState(X, loaded.model->default_positions());
  const Eigen::Vector3d com0 = robot.CenterOfMassWorld();
  for (int i = 0; i < 240; ++i) ASSERT_EQ(world.Step(), StepStatus::kOk);
  // Symplectic Euler: after n steps the drop is g·dt²·n(n+1)/2.
  const double n = 240.0;
  const double dt = world.dt_s();
  const double drop = kG * dt * dt * n * (n + 1.0) / 2.0;
  const Eigen::Vector3d com1 = robot.CenterOfMassWorld();
  EXPECT_NEAR(com1.z(), com0.z() - drop, 1e-6);
  EXPECT_NEAR((com1 - com0).head<2>().norm(), 0.0, 1e-6);
}

TEST(WorldTest, SetStateGivesVelocitiesBack) {
  const auto loaded = core::LoadRobotModel(testing::TestData("test_arm.urdf"));
  const core::RobotModel& model = *loaded.model;
  World world;
  SimRobot& robot = AddRobot(world, model);
  std::mt19937 rng(21);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(model.num_positions(), -1.0, 1.0);
  BaseVelocity base_velocity;
  base_velocity.v_world_root = Eigen::Vector3d(0.1, -0.2, 0.3);
  base_velocity.w_world_root = Eigen::Vector3d(-0.5, 0.4, 0.2);
  robot.SetState(testing::RandomPose(&rng), q, &v, &base_velocity);
  EXPECT_LT((robot.JointVelocities() - v).cwiseAbs().maxCoeff(), 1e-12);
  const BaseVelocity back = robot.BaseVelocityWorld();
  EXPECT_LT((back.v_world_root - base_velocity.v_world_root).norm(), 1e-12);
  EXPECT_LT((back.w_world_root - base_velocity.w_world_root).norm(), 1e-12);
}

TEST(WorldTest, Humanoid58StandsUnderImplicitPd) {
  const std::string path = testing::Humanoid58Path();
  if (path.empty()) GTEST_SKIP() << "assets/robots/humanoid58/humanoid58.urdf not authored yet";
  const auto loaded = core::LoadRobotModel(path);
  const core::RobotModel& model = *loaded.model;
  World world;
  RobotBuildOptions options;
  options.self_collision = false;
  options.pd_mode = PdMode::kImplicit;
  const Eigen::VectorXd q0 = model.default_positions();
  for (int k = 0; k < model.num_positions(); ++k) {
    const std::string& name = model.joint(model.joint_of_q(k)).name;
    if (name.rfind("L_", 0) == 0 || name.rfind("R_", 0) == 0) options.locked_joints[name] = q0[k];
  }
  SimRobot& robot = AddRobot(world, model, options);
  Eigen::Isometry3d X_world_pelvis = Eigen::Isometry3d::Identity();
  X_world_pelvis.translation().z() = 0.93;  // soles on the floor (humanoid58 README)
  robot.SetState(X_world_pelvis, q0);
  const Eigen::VectorXd kp = model.effort_limits() / 0.05;
  robot.SetPdGains(kp, kp / 20.0);
  robot.SetPdTargets(q0, Eigen::VectorXd::Zero(model.num_positions()));
  for (int i = 0; i < 2 * 240; ++i) ASSERT_EQ(world.Step(), StepStatus::kOk);

  EXPECT_NEAR(robot.BasePose().translation().z(), 0.93, 0.005);
  double total_n = 0.0;
  for (const Contact& c : robot.GroundContacts()) {
    const std::string& link = model.link(c.link_a).name;
    EXPECT_TRUE(link == "left_ankle_roll_link" || link == "right_ankle_roll_link") << link;
    total_n += c.normal_force_n;
  }
  EXPECT_NEAR(total_n, model.total_mass_kg() * kG, 0.02 * model.total_mass_kg() * kG);
}

}  // namespace
}  // namespace rehearse::sim
