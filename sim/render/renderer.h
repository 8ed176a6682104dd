#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/render/camera.h"
#include "sim/render/image.h"
#include "sim/render/overlay.h"
#include "sim/render/scene.h"

namespace rehearse::sim {

/// How a Renderer draws.
struct RenderOptions {
  /// Picture size in pixels (each at least 1 and at most 8192).
  int width = 640;
  int height = 480;
  /// Multisample anti-aliasing samples: 0 (off), 2, 4 or 8.
  int msaa_samples = 0;
  /// Shadows of the robots on the floor and on themselves, from the key light.
  bool shadows = true;
  /// Edge of the square shadow map (texels).
  int shadow_map_size = 512;
  /// Grid lines on the floor: 1 m major lines, 0.25 m minor lines.
  bool grid = true;
};

/// Background colour (above the horizon and where the floor fades out), RGB.
inline constexpr std::array<uint8_t, 3> kBackgroundRgb{199, 209, 219};

/// Draws scenes of robots off-screen with OSMesa (llvmpipe, OpenGL 4.5 core requested as 3.3
/// core) — no display, no window system. Robots' visual geometry (boxes, cylinders, spheres,
/// meshes via assimp) in their URDF colours, lit by a hemisphere sky light and a directional
/// key light with an optional shadow map, on a floor (z = 0) with a grid that fades into the
/// background. Output is deterministic: the same scene, camera and options give the same
/// bytes.
///
/// A Renderer owns its GL context and the GPU copies of the meshes it has drawn. Use one
/// Renderer from one thread at a time (it makes its context current on that thread at each
/// call); several renderers may live in one process.
class Renderer {
 public:
  /// Creates the context and GPU resources. Throws std::invalid_argument for bad options and
  /// std::runtime_error when OSMesa cannot create a core 3.3 context.
  explicit Renderer(const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the scene through the camera and draws the overlay on top into `image`
  /// (resized to the options' size). Throws like VisualBounds / TintedLinkIndices for a bad
  /// scene, std::runtime_error naming a mesh file that cannot be read.
  void Render(const std::vector<SceneRobot>& scene, const Camera& camera,
              const FrameOverlay& overlay, Image* image);

  /// Convenience form that returns a new image.
  Image Render(const std::vector<SceneRobot>& scene, const Camera& camera,
               const FrameOverlay& overlay = {});

  const RenderOptions& options() const;
  /// GL_VERSION and GL_RENDERER of the context, e.g. "4.5 (Core Profile) Mesa 22.3.6, llvmpipe".
  std::string gl_description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rehearse::sim
