#include "sim/render/camera.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rehearse::sim {

Eigen::Matrix4d Camera::ViewMatrix() const {
  const Eigen::Vector3d forward = (p_world_target - p_world_eye).normalized();
  Eigen::Vector3d right = forward.cross(up_world);
  // Looking straight along `up_world`: pick any perpendicular for the image's right.
  if (right.norm() < 1e-9) right = forward.unitOrthogonal();
  right.normalize();
  const Eigen::Vector3d up = right.cross(forward);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view(0, 3) = -right.dot(p_world_eye);
  view(1, 3) = -up.dot(p_world_eye);
  view(2, 3) = forward.dot(p_world_eye);
  return view;
}

Eigen::Matrix4d Camera::ProjectionMatrix(double aspect) const {
  assert(aspect > 0 && fov_y_rad > 0 && near_m > 0 && far_m > near_m);
  const double f = 1.0 / std::tan(fov_y_rad / 2);
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = f / aspect;
  projection(1, 1) = f;
  projection(2, 2) = (far_m + near_m) / (near_m - far_m);
  projection(2, 3) = 2 * far_m * near_m / (near_m - far_m);
  projection(3, 2) = -1;
  return projection;
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& p_world, int width,
                                               int height) const {
  const Eigen::Vector4d clip =
      ProjectionMatrix(static_cast<double>(width) / height) * ViewMatrix() * p_world.homogeneous();
  if (clip.w() <= 0) return std::nullopt;
  const double ndc_x = clip.x() / clip.w();
  const double ndc_y = clip.y() / clip.w();
  return Eigen::Vector2d((ndc_x * 0.5 + 0.5) * width, (0.5 - ndc_y * 0.5) * height);
}

std::string_view CameraPresetName(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kFront:
      return "front";
    case CameraPreset::kThreeQuarter:
      return "three_quarter";
    case CameraPreset::kFaceCloseup:
      return "face_closeup";
  }
  return "front";
}

CameraPreset ParseCameraPreset(std::string_view name) {
  for (CameraPreset preset :
       {CameraPreset::kFront, CameraPreset::kThreeQuarter, CameraPreset::kFaceCloseup}) {
    if (name == CameraPresetName(preset)) return preset;
  }
  throw std::invalid_argument("unknown camera preset '" + std::string(name) +
                              "' (expected front, three_quarter or face_closeup)");
}

Camera PresetCamera(CameraPreset preset, const Eigen::AlignedBox3d& subject, double aspect) {
  assert(aspect > 0);
  Eigen::AlignedBox3d box = subject;
  if (box.isEmpty()) {
    box = Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, -0.3, 0.0), Eigen::Vector3d(0.2, 0.3, 1.7));
  }
  Camera camera;
  camera.fov_y_rad = 40.0 * std::numbers::pi / 180.0;
  const double tan_half_y = std::tan(camera.fov_y_rad / 2);
  const double tan_half_x = tan_half_y * aspect;

  double azimuth_rad = 0.0;
  double elevation_rad = 5.0 * std::numbers::pi / 180.0;
  Eigen::Vector3d target = box.center();
  double half_height = box.sizes().z() / 2;
  double half_width = std::max(box.sizes().x(), box.sizes().y()) / 2;
  double depth = std::max(box.sizes().x(), box.sizes().y()) / 2;
  switch (preset) {
    case CameraPreset::kFront:
      half_width = box.sizes().y() / 2;
      depth = box.sizes().x() / 2;
      break;
    case CameraPreset::kThreeQuarter:
      azimuth_rad = 40.0 * std::numbers::pi / 180.0;
      elevation_rad = 12.0 * std::numbers::pi / 180.0;
      break;
    case CameraPreset::kFaceCloseup: {
      const double head_m = std::min(0.4, box.sizes().z());
      target.z() = box.max().z() - head_m / 2;
      half_height = head_m / 2;
      half_width = head_m / 2;
      depth = std::min(box.sizes().x() / 2, 0.2);
      elevation_rad = 0.0;
      break;
    }
  }
  // Far enough that the framed height and width both fit, with a 12 % margin, measured from
  // the front face of the subject.
  const double distance =
      depth + 1.12 * std::max(half_height / tan_half_y, half_width / tan_half_x);
  const Eigen::Vector3d direction(std::cos(elevation_rad) * std::cos(azimuth_rad),
                                  std::cos(elevation_rad) * std::sin(azimuth_rad),
                                  std::sin(elevation_rad));
  camera.p_world_target = target;
  camera.p_world_eye = target + distance * direction;
  camera.near_m = std::max(0.01, 0.05 * distance);
  camera.far_m = std::max(60.0, 20 * distance);
  return camera;
}

}  // namespace rehearse::sim
