#pragma once

#include <algorithm>
#include <string>

#include <Eigen/Geometry>

#include "core/robot/urdf_loader.h"
#include "sim/render/scene.h"

namespace rehearse::sim::testing {

/// humanoid58 from the assets, loaded once per test binary.
inline const core::RobotModel& Humanoid58() {
  static const core::LoadedRobot loaded = core::LoadRobotModel(
      std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf", {});
  return *loaded.model;
}

/// humanoid58 in a known pose (one arm forward, the other elbow bent, knees bent, head
/// turned), standing with its lowest point on the floor.
inline SceneRobot KnownPose() {
  const core::RobotModel& model = Humanoid58();
  SceneRobot robot;
  robot.model = &model;
  robot.q = model.default_positions();
  const auto set = [&](const char* joint, double value) {
    const int k = model.FindPosition(joint);
    if (k < 0) throw std::runtime_error(std::string("no joint ") + joint);
    robot.q[k] = std::clamp(value, model.lower_limits()[k], model.upper_limits()[k]);
  };
  set("left_shoulder_pitch_joint", -1.3);
  set("left_shoulder_roll_joint", 0.4);
  set("right_elbow_pitch_joint", 1.2);
  set("right_shoulder_roll_joint", -0.5);
  set("left_hip_pitch_joint", -0.4);
  set("left_knee_pitch_joint", 0.8);
  set("head_yaw_joint", 0.4);
  robot.X_world_root.translation().z() = 1.0;
  const double lowest = VisualBounds({robot}).min().z();
  robot.X_world_root.translation().z() -= lowest;
  return robot;
}

}  // namespace rehearse::sim::testing
