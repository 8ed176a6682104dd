// Rendering and encoding speed at 640x480 for humanoid58: render alone, encode alone, both
// (one after the other, and pipelined as `rehearse run` does).
#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "core/robot/urdf_loader.h"
#include "sim/render/renderer.h"
#include "sim/video/render_video.h"
#include "sim/video/video_writer.h"

namespace rehearse::sim {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

const core::RobotModel& Humanoid58() {
  static const core::LoadedRobot loaded = core::LoadRobotModel(
      std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf", {});
  return *loaded.model;
}

// The robot waving its arms, frame k of a 30-fps clip.
SceneRobot Pose(int k) {
  const core::RobotModel& model = Humanoid58();
  SceneRobot robot;
  robot.model = &model;
  robot.q = model.default_positions();
  const double phase = k / 30.0 * 2.0;
  robot.q[model.FindPosition("left_shoulder_pitch_joint")] = -1.0 + 0.6 * std::sin(phase);
  robot.q[model.FindPosition("right_shoulder_roll_joint")] = -0.6 - 0.4 * std::sin(phase);
  robot.q[model.FindPosition("head_yaw_joint")] = 0.4 * std::sin(0.5 * phase);
  robot.X_world_root.translation().z() = 0.93;
  return robot;
}

Camera BenchCamera() {
  return PresetCamera(CameraPreset::kThreeQuarter, VisualBounds({Pose(0)}),
                      static_cast<double>(kWidth) / kHeight);
}

// CPU time of the whole process, every thread (llvmpipe's and x264's) included (s). On a
// shared machine the wall-clock rate depends on the neighbours; this does not.
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Reports CPU milliseconds per frame over all threads, and the frame rate that is at worst
// (no parallelism at all) one core's worth: 1000 / that.
void ReportCpu(benchmark::State& state, double cpu_start_s, int64_t frames) {
  const double per_frame_ms =
      1000 * (ProcessCpuSeconds() - cpu_start_s) / static_cast<double>(frames);
  state.counters["cpu_ms/frame"] = per_frame_ms;
  state.counters["fps_1core"] = 1000 / per_frame_ms;
}

std::string OutputPath() {
  return (std::filesystem::temp_directory_path() / "render_bench.mp4").string();
}

void BM_Render(benchmark::State& state) {
  RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.shadows = state.range(0) != 0;
  options.msaa_samples = static_cast<int>(state.range(1));
  Renderer renderer(options);
  const Camera camera = BenchCamera();
  FrameOverlay overlay;
  overlay.subtitle = "Hello, I am rehearsing.";
  Image image;
  int k = 0;
  renderer.Render({Pose(k)}, camera, overlay, &image);  // compiles the shader variants
  const double cpu_start_s = ProcessCpuSeconds();
  for (auto _ : state) {
    overlay.time_s = k / 30.0;
    renderer.Render({Pose(k++)}, camera, overlay, &image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
  ReportCpu(state, cpu_start_s, k);
}
BENCHMARK(BM_Render)
    ->ArgNames({"shadows", "msaa"})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({1, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Encode(benchmark::State& state) {
  RenderOptions options;
  Renderer renderer(options);
  const Camera camera = BenchCamera();
  std::vector<Image> frames;
  for (int k = 0; k < 30; ++k) frames.push_back(renderer.Render({Pose(k)}, camera));
  int64_t encoded = 0;
  const double cpu_start_s = ProcessCpuSeconds();
  for (auto _ : state) {
    VideoOptions video;
    VideoWriter writer(OutputPath(), video);
    for (const Image& frame : frames) writer.WriteFrame(frame);
    writer.Finish();
    encoded += static_cast<int64_t>(frames.size());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(encoded), benchmark::Counter::kIsRate);
  ReportCpu(state, cpu_start_s, encoded);
  std::filesystem::remove(OutputPath());
}
BENCHMARK(BM_Encode)->Unit(benchmark::kMillisecond)->UseRealTime();

// Render and encode as `rehearse run` does (RenderVideo), 30 frames per iteration; arg 1 =
// encoding on a second thread while the next frame renders, 0 = one after the other.
void BM_RenderAndEncode(benchmark::State& state) {
  RenderOptions options;
  Renderer renderer(options);
  const Camera camera = BenchCamera();
  Image image;
  renderer.Render({Pose(0)}, camera, FrameOverlay{}, &image);
  RenderVideoOptions schedule;
  schedule.pipelined = state.range(0) != 0;
  const FrameSource source = [](int k, double time_s) {
    FrameContent content;
    content.scene = {Pose(k)};
    content.overlay.time_s = time_s;
    content.overlay.subtitle = "Hello, I am rehearsing.";
    return content;
  };
  int64_t frames = 0;
  const double cpu_start_s = ProcessCpuSeconds();
  for (auto _ : state) {
    VideoOptions video;
    VideoWriter writer(OutputPath(), video);
    frames += RenderVideo(source, 30, camera, &renderer, &writer, {}, schedule).frames;
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  ReportCpu(state, cpu_start_s, frames);
  std::filesystem::remove(OutputPath());
}
BENCHMARK(BM_RenderAndEncode)
    ->ArgName("pipelined")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace rehearse::sim

BENCHMARK_MAIN();
