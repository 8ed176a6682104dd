#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

namespace rehearse::sim {

/// A pinhole camera in the world frame (z up). The image's x runs right and y down.
struct Camera {
  /// Camera position and the point it looks at (world, m).
  Eigen::Vector3d p_world_eye{3.0, 0.0, 1.0};
  Eigen::Vector3d p_world_target{0.0, 0.0, 0.8};
  /// World direction that appears up in the image (need not be orthogonal to the view).
  Eigen::Vector3d up_world = Eigen::Vector3d::UnitZ();
  /// Vertical field of view (rad), in (0, π).
  double fov_y_rad = 0.7;
  /// Near and far clipping distances (m), 0 < near < far.
  double near_m = 0.05;
  double far_m = 60.0;

  /// World → camera (OpenGL eye space: x right, y up, looking down −z).
  Eigen::Matrix4d ViewMatrix() const;
  /// Eye → clip space (OpenGL conventions, depth in [−1, 1]) for width / height `aspect`.
  Eigen::Matrix4d ProjectionMatrix(double aspect) const;
  /// Pixel coordinates (x right, y down, pixel centres at +0.5) of a world point in an image
  /// of the given size, or nothing when the point is behind the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_world, int width,
                                         int height) const;
};

/// Named viewpoints, framed on what is being shown.
enum class CameraPreset {
  /// Straight in front of the robot (on its +x side), whole body in view.
  kFront,
  /// From the front-left, 40° round and a little above, whole body in view.
  kThreeQuarter,
  /// In front of the head: the top 0.4 m of the subject fills the picture.
  kFaceCloseup,
};

/// "front", "three_quarter" or "face_closeup".
std::string_view CameraPresetName(CameraPreset preset);

/// The preset named `name`; throws std::invalid_argument listing the valid names otherwise.
CameraPreset ParseCameraPreset(std::string_view name);

/// A camera for `preset` framing `subject` (world bounds of what is shown, e.g. the robot's
/// visual bounds) in an image of width / height `aspect`, with a 40° vertical field of view.
/// An empty subject frames a 1.7-m figure standing at the origin.
Camera PresetCamera(CameraPreset preset, const Eigen::AlignedBox3d& subject, double aspect);

}  // namespace rehearse::sim
