#include "core/robot/kinematics.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace rehearse::core {
namespace {

// Motion of a joint frame for coordinate value `value`.
Eigen::Isometry3d JointMotion(const Joint& joint, double value) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X.translation() = value * joint.axis;
      break;
    case JointType::kFixed:
      break;
  }
  return X;
}

}  // namespace

void ForwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_world_root,
                       const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_world_link) {
  assert(X_world_link != nullptr);
  assert(q.size() == model.num_positions());
  X_world_link->resize(model.links().size());
  (*X_world_link)[0] = X_world_root;
  // Joints are ordered so that a joint's parent link pose is always known before it.
  for (const Joint& joint : model.joints()) {
    const double value = joint.q_index >= 0 ? q[joint.q_index] : 0.0;
    (*X_world_link)[static_cast<size_t>(joint.child_link)] =
        (*X_world_link)[static_cast<size_t>(joint.parent_link)] * joint.X_parent_joint *
        JointMotion(joint, value);
  }
}

std::vector<Eigen::Isometry3d> ForwardKinematics(const RobotModel& model,
                                                 const Eigen::Isometry3d& X_world_root,
                                                 const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> poses;
  ForwardKinematics(model, X_world_root, q, &poses);
  return poses;
}

Eigen::Vector3d CenterOfMass(const RobotModel& model,
                             const std::vector<Eigen::Isometry3d>& X_world_link) {
  assert(X_world_link.size() == model.links().size());
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (size_t i = 0; i < model.links().size(); ++i) {
    const Inertial& inertial = model.links()[i].inertial;
    weighted += inertial.mass_kg * (X_world_link[i] * inertial.p_link_com);
    mass += inertial.mass_kg;
  }
  return mass > 0.0 ? Eigen::Vector3d(weighted / mass) : X_world_link[0].translation();
}

Eigen::Vector3d MarkerPosition(const RobotModel& model,
                               const std::vector<Eigen::Isometry3d>& X_world_link, int marker) {
  const Marker& m = model.markers().at(static_cast<size_t>(marker));
  return X_world_link.at(static_cast<size_t>(m.link)) * m.p_link_marker;
}

Eigen::AlignedBox3d ShapeBounds(const Geometry& shape, const Eigen::Isometry3d& X_world_shape) {
  const Eigen::Matrix3d& R = X_world_shape.linear();
  const Eigen::Vector3d center = X_world_shape.translation();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (shape.type) {
    case ShapeType::kBox:
      half = R.cwiseAbs() * (0.5 * shape.box_size_m);
      break;
    case ShapeType::kSphere:
      half.setConstant(shape.radius_m);
      break;
    case ShapeType::kCylinder:
      // Extent of a disc of radius r with normal n along axis i is r·sqrt(1 − n_i²).
      for (int i = 0; i < 3; ++i) {
        const double n = R(i, 2);
        half[i] = 0.5 * shape.length_m * std::abs(n) +
                  shape.radius_m * std::sqrt(std::max(0.0, 1.0 - n * n));
      }
      break;
    case ShapeType::kMesh:
      break;
  }
  return Eigen::AlignedBox3d(center - half, center + half);
}

Eigen::AlignedBox3d CollisionBounds(const RobotModel& model,
                                    const std::vector<Eigen::Isometry3d>& X_world_link) {
  Eigen::AlignedBox3d bounds;
  for (size_t l = 0; l < model.links().size(); ++l) {
    bounds.extend(X_world_link[l].translation());
    for (const Geometry& shape : model.links()[l].collisions) {
      bounds.extend(ShapeBounds(shape, X_world_link[l] * shape.X_link_shape));
    }
  }
  return bounds;
}

}  // namespace rehearse::core
