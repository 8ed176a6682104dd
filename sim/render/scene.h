#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot/robot_model.h"

namespace rehearse::sim {

/// One robot in a rendered scene: a model at a configuration and base pose. A scene is a list
/// of these (e.g. a humanoid and a head whose base pose is the humanoid's neck link).
struct SceneRobot {
  /// The robot; not owned, must outlive the call that uses the scene.
  const core::RobotModel* model = nullptr;
  /// Configuration, size model->num_positions().
  Eigen::VectorXd q;
  /// Pose of the model's root link in the world.
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  /// Links drawn tinted red in this frame (e.g. those in a violating contact or at a joint
  /// limit); each must name a link of the model.
  std::vector<std::string> tinted_links;
  /// Links not drawn and left out of VisualBounds (e.g. the humanoid's own head where a
  /// separate head robot is mounted on its neck); each must name a link of the model.
  std::vector<std::string> hidden_links;
};

/// World bounds of the visual geometry of every robot of the scene (meshes through the render
/// mesh cache, so their real extent counts). Empty for an empty scene. Throws
/// std::runtime_error naming a mesh file that cannot be read, std::invalid_argument when a
/// robot's q has the wrong size or its model is null.
Eigen::AlignedBox3d VisualBounds(const std::vector<SceneRobot>& scene);

/// Link indices of `robot.tinted_links` in its model; throws std::invalid_argument naming an
/// unknown link and the robot.
std::vector<int> TintedLinkIndices(const SceneRobot& robot);

/// Link indices of `robot.hidden_links` in its model; throws std::invalid_argument naming an
/// unknown link and the robot.
std::vector<int> HiddenLinkIndices(const SceneRobot& robot);

}  // namespace rehearse::sim
