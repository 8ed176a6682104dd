#include <string>

#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "sim/robot_builder.h"
#include "tests/sim/sim_test_util.h"

namespace rehearse::sim {
namespace {

// A chain lower → (hinge) → spacer → (hinge) → upper → (hinge) → finger. The spacer has mass
// but no geometry, so lower is upper's nearest ancestor with geometry; their boxes overlap at
// the joint by 30 mm, as real neighbouring links do. The finger hangs back down into lower:
// a genuine overlap between links that are not neighbours. `spacer_geometry` gives the spacer a
// small sphere far away from everything, which makes lower and upper non-neighbours.
std::string ChainUrdf(bool spacer_geometry) {
  const std::string spacer_collision =
      spacer_geometry
          ? R"(<collision><origin xyz="0.5 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>)"
          : "";
  return R"(<?xml version="1.0"?>
<robot name="chain">
  <link name="lower">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <origin xyz="0 0 0.1"/><parent link="lower"/><child link="spacer"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="spacer">
    <inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    )" + spacer_collision +
         R"(
  </link>
  <joint name="j2" type="revolute">
    <origin xyz="0 0 0"/><parent link="spacer"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="upper">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.03"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j3" type="revolute">
    <origin xyz="0.2 0 0.1"/><parent link="upper"/><child link="finger"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <link name="finger">
    <inertial><mass value="0.2"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.2 0 -0.2"/><geometry><box size="0.04 0.04 0.04"/></geometry></collision>
  </link>
</robot>
)";
}

core::LoadedRobot LoadChain(bool spacer_geometry) {
  return core::LoadRobotModelFromString(ChainUrdf(spacer_geometry), "chain.urdf");
}

bool HasPair(const std::vector<Contact>& contacts, const core::RobotModel& model,
             const std::string& a, const std::string& b) {
  const int la = model.FindLink(a);
  const int lb = b == "ground" ? kEnvironment : model.FindLink(b);
  for (const Contact& c : contacts) {
    if ((c.link_a == la && c.link_b == lb) || (c.link_a == lb && c.link_b == la)) return true;
  }
  return false;
}

// The chain tests run without a floor: only self-contacts matter.
WorldOptions NoGround() {
  WorldOptions options;
  options.ground = false;
  return options;
}

RobotBuildOptions FixedChainOptions() {
  RobotBuildOptions options;
  options.fixed_base = true;
  options.self_collision = true;
  return options;
}

TEST(ContactsTest, GeometrylessMiddleLinkMakesNoFalseContactAtRest) {
  const auto loaded = LoadChain(/*spacer_geometry=*/false);
  const core::RobotModel& model = *loaded.model;
  World world(NoGround());
  SimRobot& robot = AddRobot(world, model, FixedChainOptions());
  // Fold the finger away from lower: nothing but neighbours overlap.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
  q[model.FindPosition("j3")] = 1.5;
  robot.SetState(Eigen::Isometry3d::Identity(), q);
  const auto contacts = robot.QueryContacts(0.0);
  EXPECT_TRUE(contacts.empty()) << contacts.size() << " contacts, first between "
                                << model.link(contacts.front().link_a).name << " and "
                                << contacts.front().link_b;
  EXPECT_FALSE(robot.BodiesMayCollide(robot.body_of_link(model.FindLink("lower")),
                                      robot.body_of_link(model.FindLink("upper"))));
}

TEST(ContactsTest, GenuineOverlapBetweenNonNeighboursIsReported) {
  const auto loaded = LoadChain(/*spacer_geometry=*/false);
  const core::RobotModel& model = *loaded.model;
  World world(NoGround());
  SimRobot& robot = AddRobot(world, model, FixedChainOptions());
  robot.SetState(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.num_positions()));
  const auto contacts = robot.QueryContacts(0.0);
  ASSERT_EQ(contacts.size(), 1u);
  const Contact& c = contacts[0];
  EXPECT_EQ(c.link_a, model.FindLink("lower"));
  EXPECT_EQ(c.link_b, model.FindLink("finger"));
  // The 40 mm finger cube sits at (0, 0, 0) inside the 100 mm lower cube: 70 mm deep along the
  // best axis (finger half 20 mm + lower half 50 mm).
  EXPECT_NEAR(c.distance_m, -0.07, 2e-3);
  EXPECT_GE(c.num_points, 1);

  // The same pair, excluded by name, is gone.
  RobotBuildOptions options = FixedChainOptions();
  options.excluded_collision_pairs = {{"finger", "lower"}};
  World world2(NoGround());
  SimRobot& excluded = AddRobot(world2, model, options);
  excluded.SetState(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.num_positions()));
  EXPECT_TRUE(excluded.QueryContacts(0.0).empty());

  // And with self-collision off nothing of the robot touches itself.
  options = FixedChainOptions();
  options.self_collision = false;
  World world3(NoGround());
  SimRobot& no_self = AddRobot(world3, model, options);
  no_self.SetState(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.num_positions()));
  EXPECT_TRUE(no_self.QueryContacts(0.0).empty());
}

TEST(ContactsTest, NeighbourRuleFollowsGeometryNotJoints) {
  // Once the spacer has geometry, lower is no longer upper's nearest ancestor with geometry:
  // their overlap at the joint is then reported (which is why dummy links must stay empty).
  const auto loaded = LoadChain(/*spacer_geometry=*/true);
  const core::RobotModel& model = *loaded.model;
  World world(NoGround());
  SimRobot& robot = AddRobot(world, model, FixedChainOptions());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
  q[model.FindPosition("j3")] = 1.5;
  robot.SetState(Eigen::Isometry3d::Identity(), q);
  const auto contacts = robot.QueryContacts(0.0);
  EXPECT_TRUE(HasPair(contacts, model, "lower", "upper"));
  EXPECT_EQ(contacts.size(), 1u);
}

TEST(ContactsTest, FilterIsTheSameWithFixedLinksKept) {
  const auto loaded = LoadChain(/*spacer_geometry=*/false);
  RobotBuildOptions options = FixedChainOptions();
  options.merge_fixed_links = false;
  World world(NoGround());
  SimRobot& robot = AddRobot(world, *loaded.model, options);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(loaded.model->num_positions());
  q[loaded.model->FindPosition("j3")] = 1.5;
  robot.SetState(Eigen::Isometry3d::Identity(), q);
  EXPECT_TRUE(robot.QueryContacts(0.0).empty());
}

// A free 0.2 m cube of 2 kg.
constexpr const char* kCubeUrdf = R"(<?xml version="1.0"?>
<robot name="cube">
  <link name="cube">
    <inertial><mass value="2"/><inertia ixx="0.01333" iyy="0.01333" izz="0.01333" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
</robot>
)";

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(ContactsTest, KinematicQueryMeasuresGroundPenetration) {
  const auto loaded = core::LoadRobotModelFromString(kCubeUrdf, "cube.urdf");
  World world;
  SimRobot& cube = AddRobot(world, *loaded.model);
  const Eigen::VectorXd q0(0);

  cube.SetState(At(0.3, -0.2, 0.1 - 0.005), q0);  // 5 mm into the floor
  auto contacts = cube.QueryContacts(0.0);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].link_a, 0);
  EXPECT_EQ(contacts[0].link_b, kEnvironment);
  EXPECT_NEAR(contacts[0].distance_m, -0.005, 1e-6);
  EXPECT_NEAR(contacts[0].p_world_a.z(), -0.005, 1e-6);
  EXPECT_NEAR(contacts[0].p_world_b.z(), 0.0, 1e-6);
  EXPECT_TRUE(contacts[0].normal_world.isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_GE(contacts[0].num_points, 3) << "several bottom corners in a single pass";

  // Teleporting far away leaves no stale contact; hovering 5 mm above counts only within a
  // threshold.
  cube.SetState(At(0.3, -0.2, 0.1 + 0.005), q0);
  EXPECT_TRUE(cube.QueryContacts(0.0).empty());
  contacts = cube.QueryContacts(0.01);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].distance_m, 0.005, 1e-6);
  cube.SetState(At(0.3, -0.2, 2.0), q0);
  EXPECT_TRUE(cube.QueryContacts(0.01).empty());
}

TEST(ContactsTest, GroundCollisionCanBeTurnedOff) {
  const auto loaded = core::LoadRobotModelFromString(kCubeUrdf, "cube.urdf");
  World world;
  RobotBuildOptions options;
  options.ground_collision = false;
  SimRobot& cube = AddRobot(world, *loaded.model, options);
  cube.SetState(At(0, 0, 0.05), Eigen::VectorXd(0));
  EXPECT_TRUE(cube.QueryContacts(0.0).empty());
}

TEST(ContactsTest, RestingCubeCarriesItsWeightOnFourCorners) {
  const auto loaded = core::LoadRobotModelFromString(kCubeUrdf, "cube.urdf");
  World world;
  SimRobot& cube = AddRobot(world, *loaded.model);
  cube.SetState(At(0, 0, 0.1 + 0.02), Eigen::VectorXd(0));
  for (int i = 0; i < 480; ++i) ASSERT_EQ(world.Step(), StepStatus::kOk);
  const auto contacts = cube.GroundContacts();
  ASSERT_EQ(contacts.size(), 4u);
  double total_n = 0.0;
  for (const Contact& c : contacts) {
    EXPECT_EQ(c.link_a, 0);
    EXPECT_EQ(c.link_b, kEnvironment);
    EXPECT_NEAR(std::abs(c.p_world_a.x()), 0.1, 2e-3);
    EXPECT_NEAR(std::abs(c.p_world_a.y()), 0.1, 2e-3);
    EXPECT_GT(c.normal_force_n, 0.0);
    total_n += c.normal_force_n;
  }
  EXPECT_NEAR(total_n, 2.0 * 9.81, 0.01 * 2.0 * 9.81);
  EXPECT_NEAR(cube.BasePose().translation().z(), 0.1, 1e-3);
}

}  // namespace
}  // namespace rehearse::sim
