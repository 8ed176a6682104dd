#include "sim/render/camera.h"

#include <gtest/gtest.h>

namespace rehearse::sim {
namespace {

TEST(CameraTest, TargetProjectsToTheImageCentreAndUpIsUp) {
  Camera camera;
  camera.p_world_eye = Eigen::Vector3d(3, 1, 1.5);
  camera.p_world_target = Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector2d centre = *camera.Project(camera.p_world_target, 640, 480);
  EXPECT_NEAR(centre.x(), 320, 1e-9);
  EXPECT_NEAR(centre.y(), 240, 1e-9);
  const Eigen::Vector2d above = *camera.Project(Eigen::Vector3d(0, 0, 1.5), 640, 480);
  EXPECT_LT(above.y(), 240) << "higher in the world is higher in the image";
  // Looking at the origin from +x (facing -x), world +y (the robot's left) appears on the
  // image's right, as a person facing us has their left hand on our right.
  camera.p_world_eye = Eigen::Vector3d(3, 0, 1);
  const Eigen::Vector2d robot_left = *camera.Project(Eigen::Vector3d(0, 0.5, 1), 640, 480);
  EXPECT_GT(robot_left.x(), 320);
  // A point behind the camera does not project.
  EXPECT_FALSE(camera.Project(Eigen::Vector3d(5, 0, 1), 640, 480).has_value());
}

TEST(CameraTest, FieldOfViewMatchesTheProjection) {
  Camera camera;
  camera.p_world_eye = Eigen::Vector3d(2, 0, 0);
  camera.p_world_target = Eigen::Vector3d::Zero();
  camera.fov_y_rad = 2 * std::atan(0.5);  // half height 1 m at 2 m
  const Eigen::Vector2d top = *camera.Project(Eigen::Vector3d(0, 0, 1), 400, 300);
  EXPECT_NEAR(top.y(), 0.0, 1e-9);
}

TEST(CameraTest, PresetsFrameTheSubject) {
  const Eigen::AlignedBox3d body(Eigen::Vector3d(-0.1, -0.25, 0), Eigen::Vector3d(0.1, 0.25, 1.7));
  for (CameraPreset preset :
       {CameraPreset::kFront, CameraPreset::kThreeQuarter, CameraPreset::kFaceCloseup}) {
    SCOPED_TRACE(std::string(CameraPresetName(preset)));
    EXPECT_EQ(ParseCameraPreset(CameraPresetName(preset)), preset);
    const Camera camera = PresetCamera(preset, body, 4.0 / 3.0);
    Eigen::AlignedBox3d framed = body;
    if (preset == CameraPreset::kFaceCloseup) framed.min().z() = 1.3;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector2d p =
          *camera.Project(framed.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)), 640, 480);
      EXPECT_GE(p.x(), 0);
      EXPECT_LE(p.x(), 640);
      EXPECT_GE(p.y(), 0);
      EXPECT_LE(p.y(), 480);
    }
    // And fills a good part of the picture vertically.
    const double top = camera.Project(Eigen::Vector3d(0, 0, framed.max().z()), 640, 480)->y();
    const double bottom = camera.Project(Eigen::Vector3d(0, 0, framed.min().z()), 640, 480)->y();
    EXPECT_GT(bottom - top, 0.6 * 480);
  }
  EXPECT_GT(PresetCamera(CameraPreset::kFront, body, 4.0 / 3.0).p_world_eye.x(), 1.0)
      << "front is on the robot's +x side";
}

TEST(CameraTest, UnknownPresetIsRefusedWithTheValidNames) {
  try {
    ParseCameraPreset("side");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("three_quarter"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'side'"), std::string::npos);
  }
}

}  // namespace
}  // namespace rehearse::sim
