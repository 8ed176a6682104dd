#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace rehearse::core {

/// The joints of a human skeleton: names and the index of each joint's parent (-1 for the
/// root). Parents come before their children.
struct HumanSkeleton {
  std::vector<std::string> names;
  std::vector<int> parents;

  int num_joints() const { return static_cast<int>(names.size()); }
  /// Index of the joint with this name, or -1.
  int Find(const std::string& name) const;
};

/// Human motion in the robot's world frame (z up, x forward, y left; metres), as every reader
/// delivers it: joint positions per frame, and joint orientations where the source has them
/// (BVH does, HumanML3D positions do not).
struct HumanMotion {
  HumanSkeleton skeleton;
  /// Frame rate (frames per second).
  double fps = 20.0;
  /// positions_m[frame].col(joint): world position of the joint (m).
  std::vector<Eigen::Matrix3Xd> positions_m;
  /// orientations[frame][joint]: world orientation of the joint frame, when known.
  std::optional<std::vector<std::vector<Eigen::Quaterniond>>> orientations;
  /// Where the motion came from, for messages.
  std::string source;

  int num_frames() const { return static_cast<int>(positions_m.size()); }
  double duration_s() const { return num_frames() > 1 ? (num_frames() - 1) / fps : 0.0; }
};

/// Rotation from a y-up frame facing +z (HumanML3D, and BVH by convention) to the robot frame
/// (z up, x forward): robot (x, y, z) = source (z, x, y). A proper rotation, applied once in
/// each reader.
Eigen::Matrix3d YUpToRobotFrame();

}  // namespace rehearse::core
