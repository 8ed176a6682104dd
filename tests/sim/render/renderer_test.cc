#include "sim/render/renderer.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "tests/sim/render/humanoid_scene.h"

namespace rehearse::sim {
namespace {

using testing::Humanoid58;
using testing::KnownPose;

constexpr int kWidth = 640;
constexpr int kHeight = 480;

RenderOptions NoShadows() {
  RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  // Without shadows the robot changes exactly the pixels of its silhouette.
  options.shadows = false;
  return options;
}

bool SamePixel(const Image& a, const Image& b, int x, int y) {
  return a.Pixel(x, y) == b.Pixel(x, y);
}

// True when the link's origin lies inside one of its own visual primitives by at least
// `margin_m`, so its projection must fall inside the rendered silhouette.
bool OriginInsideVisual(const core::Link& link, double margin_m) {
  for (const core::Geometry& shape : link.visuals) {
    const Eigen::Vector3d p = shape.X_link_shape.inverse() * Eigen::Vector3d::Zero();
    switch (shape.type) {
      case core::ShapeType::kBox:
        if ((p.cwiseAbs() - (shape.box_size_m / 2 - Eigen::Vector3d::Constant(margin_m)))
                .maxCoeff() <= 0) {
          return true;
        }
        break;
      case core::ShapeType::kCylinder:
        if (p.head<2>().norm() <= shape.radius_m - margin_m &&
            std::abs(p.z()) <= shape.length_m / 2 - margin_m) {
          return true;
        }
        break;
      case core::ShapeType::kSphere:
        if (p.norm() <= shape.radius_m - margin_m) return true;
        break;
      case core::ShapeType::kMesh:
        break;
    }
  }
  return false;
}

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { renderer_ = new Renderer(NoShadows()); }
  static void TearDownTestSuite() {
    delete renderer_;
    renderer_ = nullptr;
  }
  static Renderer* renderer_;
};
Renderer* RendererTest::renderer_ = nullptr;

TEST_F(RendererTest, ContextIsOpenGlCore) {
  EXPECT_NE(renderer_->gl_description().find("Core Profile"), std::string::npos)
      << renderer_->gl_description();
}

TEST_F(RendererTest, SilhouetteCoversWhereFkProjectsTheLinks) {
  const SceneRobot robot = KnownPose();
  for (CameraPreset preset : {CameraPreset::kFront, CameraPreset::kThreeQuarter}) {
    SCOPED_TRACE(std::string(CameraPresetName(preset)));
    const Camera camera =
        PresetCamera(preset, VisualBounds({robot}), static_cast<double>(kWidth) / kHeight);
    const Image empty = renderer_->Render({}, camera);
    const Image image = renderer_->Render({robot}, camera);

    const std::vector<Eigen::Isometry3d> X_world_link =
        core::ForwardKinematics(*robot.model, robot.X_world_root, robot.q);
    int checked = 0;
    for (size_t l = 0; l < X_world_link.size(); ++l) {
      const core::Link& link = robot.model->links()[l];
      if (!OriginInsideVisual(link, 0.008)) continue;
      const std::optional<Eigen::Vector2d> pixel =
          camera.Project(X_world_link[l].translation(), kWidth, kHeight);
      ASSERT_TRUE(pixel.has_value()) << link.name;
      const int x = static_cast<int>(std::floor(pixel->x()));
      const int y = static_cast<int>(std::floor(pixel->y()));
      ASSERT_TRUE(x >= 0 && x < kWidth && y >= 0 && y < kHeight) << link.name;
      EXPECT_FALSE(SamePixel(image, empty, x, y))
          << link.name << " projects to (" << x << ", " << y << ") but the pixel is background";
      ++checked;
    }
    EXPECT_GE(checked, 25) << "too few links have their origin inside their own geometry";

    // Far from the robot's projected bounds the picture is exactly the empty scene.
    Eigen::AlignedBox2d footprint;
    const Eigen::AlignedBox3d bounds = VisualBounds({robot});
    for (int c = 0; c < 8; ++c) {
      footprint.extend(*camera.Project(
          bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)), kWidth, kHeight));
    }
    footprint.extend(footprint.min() - Eigen::Vector2d(12, 12));
    footprint.extend(footprint.max() + Eigen::Vector2d(12, 12));
    int outside = 0;
    int robot_pixels = 0;
    for (int y = 0; y < kHeight; y += 4) {
      for (int x = 0; x < kWidth; x += 4) {
        const bool differs = !SamePixel(image, empty, x, y);
        robot_pixels += differs ? 1 : 0;
        if (footprint.contains(Eigen::Vector2d(x + 0.5, y + 0.5))) continue;
        ++outside;
        EXPECT_FALSE(differs) << "pixel (" << x << ", " << y << ") away from the robot changed";
      }
    }
    EXPECT_GT(outside, 1000);
    // The robot covers a plausible share of a whole-body view: not a dot, not the screen.
    const double share = robot_pixels / (kWidth / 4.0 * kHeight / 4.0);
    EXPECT_GT(share, 0.03);
    EXPECT_LT(share, 0.5);
  }
}

TEST_F(RendererTest, EmptySceneIsBackgroundAndGridOnly) {
  const Camera camera =
      PresetCamera(CameraPreset::kFront, {}, static_cast<double>(kWidth) / kHeight);
  const Image image = renderer_->Render({}, camera);
  const std::array<uint8_t, 4> background{kBackgroundRgb[0], kBackgroundRgb[1], kBackgroundRgb[2],
                                          255};
  // Above the horizon: only background.
  for (int x = 0; x < kWidth; x += 7) {
    EXPECT_EQ(image.Pixel(x, 0), background);
    EXPECT_EQ(image.Pixel(x, kHeight / 4), background);
  }
  // Everywhere: no colour other than the greys of floor, lines and the pale background.
  int max_chroma = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const auto p = image.Pixel(x, y);
      max_chroma =
          std::max(max_chroma, std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}));
    }
  }
  EXPECT_LE(max_chroma, 25);
  // Near the bottom, the floor shows grid lines: the row is not uniform.
  int darkest = 255;
  int brightest = 0;
  for (int x = 0; x < kWidth; ++x) {
    darkest = std::min<int>(darkest, image.Pixel(x, kHeight - 5)[0]);
    brightest = std::max<int>(brightest, image.Pixel(x, kHeight - 5)[0]);
  }
  EXPECT_GT(brightest - darkest, 30);
}

TEST_F(RendererTest, SameSceneGivesIdenticalFramesTwiceAndAcrossRenderers) {
  const SceneRobot robot = KnownPose();
  const Camera camera = PresetCamera(CameraPreset::kThreeQuarter, VisualBounds({robot}), 4.0 / 3.0);
  FrameOverlay overlay;
  overlay.time_s = 1.5;
  overlay.subtitle = "Hello, I am rehearsing.";
  const uint64_t first = renderer_->Render({robot}, camera, overlay).Hash();
  const uint64_t second = renderer_->Render({robot}, camera, overlay).Hash();
  EXPECT_EQ(first, second);
  Renderer other(NoShadows());
  EXPECT_EQ(other.Render({robot}, camera, overlay).Hash(), first);
  // And the picture does depend on the scene.
  SceneRobot moved = robot;
  moved.q[robot.model->FindPosition("head_yaw_joint")] = 0.0;
  EXPECT_NE(renderer_->Render({moved}, camera, overlay).Hash(), first);
}

TEST_F(RendererTest, TintedLinkIsDrawnRed) {
  SceneRobot robot = KnownPose();
  const core::RobotModel& model = *robot.model;
  const int joint = model.FindJoint("left_elbow_pitch_joint");
  ASSERT_GE(joint, 0);
  const std::string link = model.link(model.joint(joint).child_link).name;
  const Camera camera = PresetCamera(CameraPreset::kFront, VisualBounds({robot}), 4.0 / 3.0);
  const Image plain = renderer_->Render({robot}, camera);
  robot.tinted_links = {link};
  const Image tinted = renderer_->Render({robot}, camera);
  int changed = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (SamePixel(plain, tinted, x, y)) continue;
      ++changed;
      const auto p = tinted.Pixel(x, y);
      EXPECT_GT(p[0], p[1] + 40) << "(" << x << ", " << y << ")";
      EXPECT_GT(p[0], p[2] + 40) << "(" << x << ", " << y << ")";
    }
  }
  EXPECT_GT(changed, 100) << link << " covers too few pixels to have been tinted";

  robot.tinted_links = {"no_such_link"};
  EXPECT_THROW(renderer_->Render({robot}, camera), std::invalid_argument);
}

TEST_F(RendererTest, HiddenLinkIsNotDrawn) {
  SceneRobot robot = KnownPose();
  const Camera camera = PresetCamera(CameraPreset::kFront, VisualBounds({robot}), 4.0 / 3.0);
  const Image plain = renderer_->Render({robot}, camera);
  const Eigen::AlignedBox3d whole = VisualBounds({robot});
  robot.hidden_links = {"head_pitch_link"};
  const Image hidden = renderer_->Render({robot}, camera);
  int changed = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) changed += SamePixel(plain, hidden, x, y) ? 0 : 1;
  }
  EXPECT_GT(changed, 100) << "the head covers more pixels than that";
  EXPECT_LT(VisualBounds({robot}).max().z(), whole.max().z() - 0.05)
      << "the head's sphere is the top of the robot";
  robot.hidden_links = {"no_such_link"};
  EXPECT_THROW(renderer_->Render({robot}, camera), std::invalid_argument);
  EXPECT_THROW(VisualBounds({robot}), std::invalid_argument);
}

TEST_F(RendererTest, SeveralRobotsInOneScene) {
  SceneRobot left = KnownPose();
  SceneRobot right = left;
  left.X_world_root.translation().y() += 0.6;
  right.X_world_root.translation().y() -= 0.6;
  const Camera camera = PresetCamera(CameraPreset::kFront, VisualBounds({left, right}), 4.0 / 3.0);
  const Image empty = renderer_->Render({}, camera);
  const Image both = renderer_->Render({left, right}, camera);
  const Image only_left = renderer_->Render({left}, camera);
  // Where the right robot's pelvis projects, only the two-robot picture shows a robot.
  const Eigen::Vector2d pelvis = *camera.Project(right.X_world_root.translation(), kWidth, kHeight);
  const int x = static_cast<int>(pelvis.x());
  const int y = static_cast<int>(pelvis.y());
  EXPECT_FALSE(SamePixel(both, empty, x, y));
  EXPECT_TRUE(SamePixel(only_left, empty, x, y));
}

TEST_F(RendererTest, RefusesBadScenesAndOptions) {
  SceneRobot robot = KnownPose();
  robot.q.resize(3);
  const Camera camera;
  EXPECT_THROW(renderer_->Render({robot}, camera), std::invalid_argument);
  RenderOptions odd;
  odd.width = 0;
  EXPECT_THROW(Renderer{odd}, std::invalid_argument);
  RenderOptions msaa;
  msaa.msaa_samples = 3;
  EXPECT_THROW(Renderer{msaa}, std::invalid_argument);
}

TEST(RendererOptionsTest, ShadowsAndMultisamplingChangeThePictureButStayDeterministic) {
  const SceneRobot robot = KnownPose();
  const Camera camera = PresetCamera(CameraPreset::kThreeQuarter, VisualBounds({robot}), 4.0 / 3.0);
  RenderOptions options = NoShadows();
  const Image plain = Renderer(options).Render({robot}, camera);
  options.shadows = true;
  Renderer shadowed(options);
  const Image with_shadows = shadowed.Render({robot}, camera);
  EXPECT_NE(with_shadows.Hash(), plain.Hash());
  EXPECT_EQ(shadowed.Render({robot}, camera).Hash(), with_shadows.Hash());
  // The shadow darkens the floor somewhere the robot does not cover.
  const Image empty = shadowed.Render({}, camera);
  int darker = 0;
  for (size_t i = 0; i < plain.rgba.size(); i += 4) {
    const bool robot_pixel =
        plain.rgba[i] != empty.rgba[i] || plain.rgba[i + 1] != empty.rgba[i + 1];
    if (!robot_pixel && with_shadows.rgba[i] + 20 < empty.rgba[i]) ++darker;
  }
  EXPECT_GT(darker, 200);

  options.msaa_samples = 4;
  Renderer smooth(options);
  const Image antialiased = smooth.Render({robot}, camera);
  EXPECT_NE(antialiased.Hash(), with_shadows.Hash());
  EXPECT_EQ(smooth.Render({robot}, camera).Hash(), antialiased.Hash());
}

TEST(RendererMeshTest, DrawsMeshFilesAtTheirScaleAndColour) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "renderer_mesh_test";
  std::filesystem::create_directories(dir);
  const std::string urdf = std::string(REHEARSE_TESTDATA_DIR) + "/mesh_robot.urdf";
  const core::LoadedRobot loaded = core::LoadRobotModel(urdf, {});
  SceneRobot robot;
  robot.model = loaded.model.get();
  robot.q = robot.model->default_positions();
  // The three meshes (STL, OBJ, DAE) are unit cubes scaled to 0.2 m, 0.3 m apart along y.
  const Eigen::AlignedBox3d bounds = VisualBounds({robot});
  EXPECT_NEAR(bounds.min().y(), -0.4, 1e-6);
  EXPECT_NEAR(bounds.max().y(), 0.4, 1e-6);
  EXPECT_NEAR(bounds.min().z(), 0.0, 1e-6);
  EXPECT_NEAR(bounds.max().z(), 0.2, 1e-6);

  Renderer renderer(NoShadows());
  const Camera camera = PresetCamera(CameraPreset::kFront, bounds, 4.0 / 3.0);
  const Image image = renderer.Render({robot}, camera);
  // Each cube's centre shows its URDF colour's dominant channel.
  const std::vector<std::pair<double, int>> cubes = {{-0.3, 0}, {0.0, 1}, {0.3, 2}};
  for (const auto& [y, channel] : cubes) {
    const Eigen::Vector2d p = *camera.Project(Eigen::Vector3d(0.1, y, 0.1), kWidth, kHeight);
    const auto pixel = image.Pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
    for (int c = 0; c < 3; ++c) {
      if (c == channel) continue;
      EXPECT_GT(pixel[static_cast<size_t>(channel)], pixel[static_cast<size_t>(c)] + 50)
          << "cube at y=" << y << " channel " << channel;
    }
  }
}

}  // namespace
}  // namespace rehearse::sim
