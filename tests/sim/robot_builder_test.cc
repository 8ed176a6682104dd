#include "sim/robot_builder.h"

#include <random>
#include <string>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "sim/mesh_shapes.h"
#include "tests/sim/sim_test_util.h"

namespace rehearse::sim {
namespace {

using testing::AngleBetween;
using testing::RandomConfiguration;
using testing::RandomPose;

constexpr double kFkTolerance = 1e-9;

Eigen::Isometry3d ToEigen(const btTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btQuaternion q = X.getRotation();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = Eigen::Vector3d(X.getOrigin().x(), X.getOrigin().y(), X.getOrigin().z());
  return out;
}

const btMultiBodyLinkCollider* ColliderOfBody(const SimRobot& robot, int body) {
  const btMultiBody* multibody = robot.bullet_multibody();
  return body == 0 ? multibody->getBaseCollider() : multibody->getLinkCollider(body - 1);
}

// Sets `trials` seeded random configurations (within limits) and base poses, and checks that
// Bullet's link poses, its collider shapes, joint positions and base pose agree with
// core::ForwardKinematics.
void ExpectBulletMatchesCoreKinematics(const core::RobotModel& model,
                                       const RobotBuildOptions& options, int trials,
                                       unsigned seed) {
  WorldOptions world_options;
  world_options.ground = false;
  World world(world_options);
  SimRobot& robot = AddRobot(world, model, options);
  std::mt19937 rng(seed);
  std::vector<Eigen::Isometry3d> X_world_link;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Eigen::VectorXd q = RandomConfiguration(model, &rng);
    const Eigen::Isometry3d X_world_root = RandomPose(&rng);
    robot.SetState(X_world_root, q);
    // Locked joints stay at their lock value whatever q says.
    for (const auto& [name, value] : options.locked_joints) q[model.FindPosition(name)] = value;
    const auto expected = core::ForwardKinematics(model, X_world_root, q);
    robot.LinkPoses(&X_world_link);
    ASSERT_EQ(X_world_link.size(), expected.size());
    for (size_t l = 0; l < expected.size(); ++l) {
      const std::string& name = model.links()[l].name;
      EXPECT_LT((X_world_link[l].translation() - expected[l].translation()).norm(), kFkTolerance)
          << name;
      EXPECT_LT(AngleBetween(X_world_link[l].linear(), expected[l].linear()), kFkTolerance) << name;
    }
    EXPECT_LT((robot.JointPositions() - q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_TRUE(robot.BasePose().isApprox(X_world_root, 1e-12));

    // Every collider shape sits where the URDF puts it: X_world_link · X_link_shape.
    std::vector<int> next_child(static_cast<size_t>(robot.num_bodies()), 0);
    for (size_t l = 0; l < expected.size(); ++l) {
      const int body = robot.body_of_link(static_cast<int>(l));
      for (const core::Geometry& geometry : model.links()[l].collisions) {
        const btMultiBodyLinkCollider* collider = ColliderOfBody(robot, body);
        ASSERT_NE(collider, nullptr) << model.links()[l].name;
        const auto* compound = static_cast<const btCompoundShape*>(collider->getCollisionShape());
        const int child = next_child[static_cast<size_t>(body)]++;
        const Eigen::Isometry3d X_world_shape =
            ToEigen(collider->getWorldTransform() * compound->getChildTransform(child));
        const Eigen::Isometry3d want = expected[l] * geometry.X_link_shape;
        EXPECT_LT((X_world_shape.translation() - want.translation()).norm(), kFkTolerance)
            << model.links()[l].name;
        EXPECT_LT(AngleBetween(X_world_shape.linear(), want.linear()), kFkTolerance)
            << model.links()[l].name;
      }
    }
  }
}

// Mass, centre of mass and rotational inertia of the whole robot about its COM, in the world,
// from the Bullet bodies (principal inertia along the body axes) and from the URDF.
void ExpectBulletMassPropertiesMatch(const core::RobotModel& model,
                                     const RobotBuildOptions& options) {
  WorldOptions world_options;
  world_options.ground = false;
  World world(world_options);
  SimRobot& robot = AddRobot(world, model, options);
  std::mt19937 rng(11);
  Eigen::VectorXd q = RandomConfiguration(model, &rng);
  const Eigen::Isometry3d X_world_root = RandomPose(&rng);
  robot.SetState(X_world_root, q);
  for (const auto& [name, value] : options.locked_joints) q[model.FindPosition(name)] = value;
  const auto poses = core::ForwardKinematics(model, X_world_root, q);

  // URDF side.
  double mass = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_origin = Eigen::Matrix3d::Zero();
  auto add = [&](double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I_c) {
    mass += m;
    first += m * c;
    inertia_origin += I_c + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  };
  for (size_t l = 0; l < poses.size(); ++l) {
    const core::Inertial& in = model.links()[l].inertial;
    const Eigen::Matrix3d& R = poses[l].linear();
    add(in.mass_kg, poses[l] * in.p_link_com, R * in.I_com_link * R.transpose());
  }
  const double urdf_mass = mass;
  const Eigen::Vector3d urdf_com = first / mass;
  const Eigen::Matrix3d urdf_inertia = inertia_origin;

  // Bullet side: body frames are the colliders' frames only where a collider exists, so use the
  // multibody's own kinematics through its link-local-to-world mapping.
  mass = 0.0;
  first.setZero();
  inertia_origin.setZero();
  const btMultiBody* multibody = robot.bullet_multibody();
  for (int b = 0; b < robot.num_bodies(); ++b) {
    const double m = b == 0 ? multibody->getBaseMass() : multibody->getLinkMass(b - 1);
    const btVector3 principal =
        b == 0 ? multibody->getBaseInertia() : multibody->getLinkInertia(b - 1);
    const btVector3 origin = multibody->localPosToWorld(b - 1, btVector3(0, 0, 0));
    const btMatrix3x3 R_bt = multibody->localFrameToWorld(b - 1, btMatrix3x3::getIdentity());
    Eigen::Matrix3d R;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) R(i, j) = R_bt[i][j];
    }
    const Eigen::Vector3d I_diag(principal.x(), principal.y(), principal.z());
    add(m, Eigen::Vector3d(origin.x(), origin.y(), origin.z()),
        R * I_diag.asDiagonal() * R.transpose());
  }
  EXPECT_NEAR(mass, urdf_mass, 1e-12);
  EXPECT_LT((first / mass - urdf_com).norm(), 1e-12);
  EXPECT_LT((robot.CenterOfMassWorld() - urdf_com).norm(), 1e-12);
  EXPECT_LT((inertia_origin - urdf_inertia).norm(), 1e-10 * urdf_inertia.norm());
}

core::LoadedRobot LoadTestArm() { return core::LoadRobotModel(testing::TestData("test_arm.urdf")); }

TEST(RobotBuilderTest, TestArmMergesFixedLinksIntoParents) {
  const auto loaded = LoadTestArm();
  World world;
  RobotBuildOptions options;
  SimRobot& merged = AddRobot(world, *loaded.model, options);
  // base+sensor_frame, upper, carriage+tool, gripper, camera.
  EXPECT_EQ(merged.num_bodies(), 5);
  EXPECT_EQ(merged.body_of_link(loaded.model->FindLink("tool")),
            merged.body_of_link(loaded.model->FindLink("carriage")));
  options.merge_fixed_links = false;
  SimRobot& kept = AddRobot(world, *loaded.model, options);
  EXPECT_EQ(kept.num_bodies(), 7);
  EXPECT_EQ(kept.num_collision_shapes(), 6);
  EXPECT_EQ(kept.num_mesh_shapes(), 1);
}

TEST(RobotBuilderTest, TestArmKinematicsMatchCoreWithFixedLinksMerged) {
  const auto loaded = LoadTestArm();
  ExpectBulletMatchesCoreKinematics(*loaded.model, RobotBuildOptions{}, 30, 1);
}

TEST(RobotBuilderTest, TestArmKinematicsMatchCoreWithFixedLinksKept) {
  const auto loaded = LoadTestArm();
  RobotBuildOptions options;
  options.merge_fixed_links = false;
  ExpectBulletMatchesCoreKinematics(*loaded.model, options, 30, 2);
}

TEST(RobotBuilderTest, TestArmKinematicsMatchCoreWithLockedJoints) {
  const auto loaded = LoadTestArm();
  for (bool merge : {true, false}) {
    SCOPED_TRACE(merge ? "merged" : "kept");
    RobotBuildOptions options;
    options.merge_fixed_links = merge;
    options.locked_joints = {{"slide", 0.07}, {"wrist", -1.2}};
    ExpectBulletMatchesCoreKinematics(*loaded.model, options, 20, 3);
  }
}

TEST(RobotBuilderTest, TestArmMassPropertiesSurviveMergingAndDiagonalisation) {
  const auto loaded = LoadTestArm();
  for (bool merge : {true, false}) {
    SCOPED_TRACE(merge ? "merged" : "kept");
    RobotBuildOptions options;
    options.merge_fixed_links = merge;
    ExpectBulletMassPropertiesMatch(*loaded.model, options);
    options.locked_joints = {{"slide", 0.07}, {"wrist", -1.2}};
    ExpectBulletMassPropertiesMatch(*loaded.model, options);
  }
}

TEST(RobotBuilderTest, LockedJointsReportTheirLockValueAndHaveNoBulletDof) {
  const auto loaded = LoadTestArm();
  const core::RobotModel& model = *loaded.model;
  World world;
  RobotBuildOptions options;
  options.locked_joints = {{"slide", 0.07}};
  SimRobot& robot = AddRobot(world, model, options);
  EXPECT_EQ(robot.bullet_multibody()->getNumDofs(), model.num_positions() - 1);
  EXPECT_DOUBLE_EQ(robot.JointPositions()[model.FindPosition("slide")], 0.07);
  EXPECT_DOUBLE_EQ(robot.JointVelocities()[model.FindPosition("slide")], 0.0);
}

TEST(RobotBuilderTest, RefusesUnknownOrFixedLockedJointsAndUnknownPairs) {
  const auto loaded = LoadTestArm();
  World world;
  RobotBuildOptions options;
  options.locked_joints = {{"elbow", 0.0}};
  EXPECT_THROW(
      {
        try {
          AddRobot(world, *loaded.model, options);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("'elbow'"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  options.locked_joints = {{"tool_mount", 0.0}};
  EXPECT_THROW(AddRobot(world, *loaded.model, options), std::invalid_argument);
  options.locked_joints.clear();
  options.excluded_collision_pairs = {{"base", "no_such_link"}};
  EXPECT_THROW(AddRobot(world, *loaded.model, options), std::invalid_argument);
  EXPECT_EQ(world.num_robots(), 0);
}

TEST(RobotBuilderTest, H1KinematicsMatchCore) {
  if (testing::H1UrdfPath().empty()) {
    GTEST_SKIP() << "Unitree H1 not found under REHEARSE_SHARED_DATA_DIR ("
                 << REHEARSE_SHARED_DATA_DIR << "); third-party data absent";
  }
  const auto loaded = testing::LoadH1();
  for (bool merge : {true, false}) {
    SCOPED_TRACE(merge ? "merged" : "kept");
    RobotBuildOptions options;
    options.merge_fixed_links = merge;
    ExpectBulletMatchesCoreKinematics(*loaded.model, options, 25, 4);
    ExpectBulletMassPropertiesMatch(*loaded.model, options);
  }
}

TEST(RobotBuilderTest, H1BuildsItsStlMeshesAsConvexHulls) {
  if (testing::H1UrdfPath().empty()) {
    GTEST_SKIP() << "Unitree H1 not found under REHEARSE_SHARED_DATA_DIR ("
                 << REHEARSE_SHARED_DATA_DIR << "); third-party data absent";
  }
  const auto loaded = testing::LoadH1();
  const core::RobotModel& model = *loaded.model;
  int visual_meshes = 0;
  int visual_shapes = 0;
  for (const core::Link& link : model.links()) {
    for (const core::Geometry& g : link.visuals) {
      ++visual_shapes;
      if (g.type == core::ShapeType::kMesh) ++visual_meshes;
    }
  }
  ASSERT_EQ(visual_meshes, 21);  // the 21 STL files the URDF references

  World world;
  RobotBuildOptions options;
  options.collision_geometry = CollisionGeometrySource::kVisual;
  const int misses_before = MeshCacheMisses();
  SimRobot& robot = AddRobot(world, model, options);
  EXPECT_EQ(robot.num_mesh_shapes(), 21);
  EXPECT_EQ(robot.num_collision_shapes(), visual_shapes);
  EXPECT_LE(MeshCacheMisses() - misses_before, 21);
  int hulls = 0;
  for (int b = 0; b < robot.num_bodies(); ++b) {
    const btMultiBodyLinkCollider* collider = ColliderOfBody(robot, b);
    if (collider == nullptr) continue;
    const auto* compound = static_cast<const btCompoundShape*>(collider->getCollisionShape());
    for (int c = 0; c < compound->getNumChildShapes(); ++c) {
      const btCollisionShape* shape = compound->getChildShape(c);
      if (shape->getShapeType() != CONVEX_HULL_SHAPE_PROXYTYPE) continue;
      ++hulls;
      EXPECT_LE(static_cast<const btConvexHullShape*>(shape)->getNumPoints(),
                options.max_hull_vertices);
    }
  }
  EXPECT_EQ(hulls, 21);

  // A second robot from the same files reads nothing from disk.
  const int misses_after_first = MeshCacheMisses();
  AddRobot(world, model, options);
  EXPECT_EQ(MeshCacheMisses(), misses_after_first);
}

TEST(RobotBuilderTest, Humanoid58KinematicsMatchCore) {
  const std::string path = testing::Humanoid58Path();
  if (path.empty()) GTEST_SKIP() << "assets/robots/humanoid58/humanoid58.urdf not authored yet";
  const auto loaded = core::LoadRobotModel(path);
  for (bool merge : {true, false}) {
    SCOPED_TRACE(merge ? "merged" : "kept");
    RobotBuildOptions options;
    options.merge_fixed_links = merge;
    ExpectBulletMatchesCoreKinematics(*loaded.model, options, 25, 5);
    ExpectBulletMassPropertiesMatch(*loaded.model, options);
  }
}

}  // namespace
}  // namespace rehearse::sim
