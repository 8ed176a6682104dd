#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "core/robot/robot_model.h"

namespace rehearse::core {

/// Computes the pose of every link in the world frame, X_world_link[i] for links()[i], for
/// configuration q (size num_positions()) and the pose of the root link in the world.
/// `X_world_link` is resized as needed; passing the same vector each call avoids allocation.
void ForwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_world_root,
                       const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_world_link);

/// Convenience form of ForwardKinematics that returns the poses.
std::vector<Eigen::Isometry3d> ForwardKinematics(const RobotModel& model,
                                                 const Eigen::Isometry3d& X_world_root,
                                                 const Eigen::VectorXd& q);

/// Centre of mass of the whole robot in the world frame (m), from link poses.
Eigen::Vector3d CenterOfMass(const RobotModel& model,
                             const std::vector<Eigen::Isometry3d>& X_world_link);

/// World position of marker `marker` (index into markers()).
Eigen::Vector3d MarkerPosition(const RobotModel& model,
                               const std::vector<Eigen::Isometry3d>& X_world_link, int marker);

/// World-frame axis-aligned bounds of a primitive shape placed at X_world_shape. Meshes are
/// not loaded in core: their bounds are the single point of the shape origin.
Eigen::AlignedBox3d ShapeBounds(const Geometry& shape, const Eigen::Isometry3d& X_world_shape);

/// World bounds of every collision shape and link origin of the robot at the given link poses.
Eigen::AlignedBox3d CollisionBounds(const RobotModel& model,
                                    const std::vector<Eigen::Isometry3d>& X_world_link);

}  // namespace rehearse::core
