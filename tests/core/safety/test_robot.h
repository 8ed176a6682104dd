#pragma once

#include <memory>

#include "core/robot/robot_model.h"

namespace rehearse::core::testing {

/// A two-joint chain (revolute "hinge" in [-1, 1] rad, 2 rad/s; prismatic "slide" in
/// [0, 0.1] m, 0.5 m/s) built directly, for tests of the kinematic checks.
inline std::shared_ptr<const RobotModel> MakeTwoJointRobot() {
  std::vector<Link> links(3);
  links[0].name = "base";
  links[1].name = "arm";
  links[2].name = "tip";
  for (Link& link : links) {
    link.has_inertial = true;
    link.inertial.mass_kg = 1.0;
    link.inertial.I_com_link = Eigen::Matrix3d::Identity() * 0.01;
  }
  links[1].parent_joint = 0;
  links[2].parent_joint = 1;
  links[0].child_joints = {0};
  links[1].child_joints = {1};
  std::vector<Joint> joints(2);
  joints[0].name = "hinge";
  joints[0].type = JointType::kRevolute;
  joints[0].parent_link = 0;
  joints[0].child_link = 1;
  joints[0].axis = Eigen::Vector3d::UnitY();
  joints[0].lower = -1.0;
  joints[0].upper = 1.0;
  joints[0].velocity_limit = 2.0;
  joints[0].effort_limit = 10.0;
  joints[0].q_index = 0;
  joints[1].name = "slide";
  joints[1].type = JointType::kPrismatic;
  joints[1].parent_link = 1;
  joints[1].child_link = 2;
  joints[1].axis = Eigen::Vector3d::UnitX();
  joints[1].lower = 0.0;
  joints[1].upper = 0.1;
  joints[1].velocity_limit = 0.5;
  joints[1].effort_limit = 50.0;
  joints[1].q_index = 1;
  return std::make_shared<const RobotModel>("two_joint", "two_joint.urdf", std::move(links),
                                            std::move(joints), std::vector<Marker>{});
}

/// A motion of `frames` frames at `fps` with q = f(t).
template <typename F>
BoundTrajectory MakeMotion(int frames, double fps, F f) {
  BoundTrajectory motion;
  motion.q.resize(frames, 2);
  for (int i = 0; i < frames; ++i) {
    const double t = i / fps;
    motion.times_s.push_back(t);
    const Eigen::Vector2d q = f(t);
    motion.q.row(i) = q.transpose();
  }
  motion.source = "test_motion.csv";
  return motion;
}

}  // namespace rehearse::core::testing
