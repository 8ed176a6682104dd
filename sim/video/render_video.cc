#include "sim/video/render_video.h"

#include <chrono>
#include <stdexcept>

namespace rehearse::sim {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RenderVideoStats RenderVideo(const FrameSource& source, int num_frames, const Camera& camera,
                             Renderer* renderer, VideoWriter* writer,
                             const FrameProgress& progress) {
  if (renderer->options().width != writer->options().width ||
      renderer->options().height != writer->options().height) {
    throw std::invalid_argument("RenderVideo: the renderer and the video differ in size");
  }
  const auto start = std::chrono::steady_clock::now();
  RenderVideoStats stats;
  Image image;
  const double fps = writer->options().fps;
  for (int k = 0; k < num_frames; ++k) {
    const auto render_start = std::chrono::steady_clock::now();
    const FrameContent content = source(k, k / fps);
    renderer->Render(content.scene, camera, content.overlay, &image);
    const auto encode_start = std::chrono::steady_clock::now();
    stats.render_s += SecondsSince(render_start);
    writer->WriteFrame(image);
    stats.encode_s += SecondsSince(encode_start);
    ++stats.frames;
    if (progress) progress(k + 1, num_frames);
  }
  const auto finish_start = std::chrono::steady_clock::now();
  writer->Finish();
  stats.encode_s += SecondsSince(finish_start);
  stats.total_s = SecondsSince(start);
  return stats;
}

}  // namespace rehearse::sim
