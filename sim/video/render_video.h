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

/// Time spent in each stage of RenderVideo (s, wall clock). When the stages are pipelined they
/// overlap, so render_s + encode_s can exceed total_s.
struct RenderVideoStats {
  int frames = 0;
  /// Building and rendering frames (the calling thread).
  double render_s = 0.0;
  /// Encoding frames and finishing the file (the encoder thread when pipelined).
  double encode_s = 0.0;
  /// The whole call.
  double total_s = 0.0;
};

/// How RenderVideo schedules its two stages.
struct RenderVideoOptions {
  /// Encode on a second thread while the next frames render (frames wait in a queue of
  /// `queue_frames`). The video is the same either way: frames reach the writer in order.
  bool pipelined = true;
  /// Rendered frames that may wait for the encoder, at least 1.
  int queue_frames = 2;
};

/// Renders `num_frames` frames from `source` through `camera` and writes each to `writer`,
/// then finishes the video. Frame k is at k / fps, with fps the writer's frame rate. The
/// renderer's size must be the writer's. The source and the renderer run on the calling
/// thread (the renderer's GL context lives there); with `options.pipelined` the writer runs on
/// a second thread. Progress counts encoded frames. Throws what the source, renderer or writer
/// throw (the first failure; the other stage is stopped and joined first).
RenderVideoStats RenderVideo(const FrameSource& source, int num_frames, const Camera& camera,
                             Renderer* renderer, VideoWriter* writer,
                             const FrameProgress& progress = {},
                             const RenderVideoOptions& options = {});

}  // namespace rehearse::sim
