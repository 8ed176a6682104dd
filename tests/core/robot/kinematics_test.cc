#include "core/robot/kinematics.h"

#include <random>

#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"

namespace rehearse::core {
namespace {

const std::string kTwoLink = std::string(REHEARSE_TESTDATA_DIR) + "/two_link.urdf";

TEST(KinematicsTest, ShoulderRotationMovesTheArmTip) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const RobotModel& model = *loaded.model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
  q[model.FindPosition("shoulder")] = M_PI / 2;
  const auto poses = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  // The hand sits 0.3 m up the arm from the shoulder at z = 0.1; +90° about y tips it to +x.
  const Eigen::Vector3d hand = poses[static_cast<size_t>(model.FindLink("hand"))].translation();
  EXPECT_TRUE(hand.isApprox(Eigen::Vector3d(0.3, 0, 0.1), 1e-12)) << hand.transpose();
}

TEST(KinematicsTest, PrismaticAndFixedJointsCompose) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const RobotModel& model = *loaded.model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
  q[model.FindPosition("slider")] = 0.02;
  const auto poses = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  // tool_frame is rotated 90° about z, so the slider's +x is world +y.
  const Eigen::Vector3d finger = poses[static_cast<size_t>(model.FindLink("finger"))].translation();
  EXPECT_TRUE(finger.isApprox(Eigen::Vector3d(0, 0.02, 0.4), 1e-6)) << finger.transpose();
}

TEST(KinematicsTest, BasePoseMovesEverythingRigidly) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const RobotModel& model = *loaded.model;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(model.num_positions());
  for (int i = 0; i < q.size(); ++i) q[i] = 0.5 * u(rng);
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  X_world_root.translate(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  X_world_root.rotate(
      Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
  const auto at_origin = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  const auto moved = ForwardKinematics(model, X_world_root, q);
  for (size_t i = 0; i < at_origin.size(); ++i) {
    EXPECT_TRUE(moved[i].isApprox(X_world_root * at_origin[i], 1e-12))
        << model.link(static_cast<int>(i)).name;
  }
  const Eigen::Vector3d com0 = CenterOfMass(model, at_origin);
  EXPECT_TRUE(CenterOfMass(model, moved).isApprox(X_world_root * com0, 1e-12));
}

TEST(KinematicsTest, CenterOfMassIsMassWeighted) {
  const LoadedRobot loaded = LoadRobotModel(kTwoLink);
  const RobotModel& model = *loaded.model;
  const auto poses = ForwardKinematics(model, Eigen::Isometry3d::Identity(),
                                       Eigen::VectorXd::Zero(model.num_positions()));
  // base 2 kg at 0; upper 1 kg at z 0.25; finger, finger2 0.1 kg at 0.4; hand 0.3 kg at 0.4.
  const double z = (1.0 * 0.25 + 0.5 * 0.4) / 3.5;
  EXPECT_TRUE(CenterOfMass(model, poses).isApprox(Eigen::Vector3d(0, 0, z), 1e-12));
}

TEST(KinematicsTest, ShapeBoundsOfRotatedCylinder) {
  Geometry cylinder;
  cylinder.type = ShapeType::kCylinder;
  cylinder.radius_m = 0.1;
  cylinder.length_m = 1.0;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::AlignedBox3d box = ShapeBounds(cylinder, X);
  EXPECT_NEAR(box.max().x(), 0.5, 1e-12);
  EXPECT_NEAR(box.max().y(), 0.1, 1e-12);
  EXPECT_NEAR(box.max().z(), 0.1, 1e-12);
}

}  // namespace
}  // namespace rehearse::core
