#pragma once

#include <functional>
#include <vector>

#include "sim/render/renderer.h"
#include "sim/video/video_writer.h"

namespace rehearse::sim {

/// What one video frame shows.
struct FrameContent {
  std::vector<SceneRobot> scene;
  FrameOverlay overlay;
};

/// Builds frame `frame` (at `time_s` = frame / fps).
using FrameSource = std::function<FrameContent(int frame, double time_s)>;

/// Called after each frame with the number done and the total.
using FrameProgress = std::function<void(int done, int total)>;

/// Time spent in each stage of RenderVideo (s, wall clock).
struct RenderVideoStats {
  int frames = 0;
  double render_s = 0.0;
  double encode_s = 0.0;
  double total_s = 0.0;
};

/// Renders `num_frames` frames from `source` through `camera` and writes each to `writer`,
/// then finishes the video. Frame k is at k / fps, with fps the writer's frame rate. The
/// renderer's size must be the writer's. Throws what the source, renderer or writer throw.
RenderVideoStats RenderVideo(const FrameSource& source, int num_frames, const Camera& camera,
                             Renderer* renderer, VideoWriter* writer,
                             const FrameProgress& progress = {});

}  // namespace rehearse::sim
