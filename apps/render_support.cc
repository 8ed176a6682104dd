#include "apps/render_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace rehearse::apps {

ProgressBar::ProgressBar(std::string label, std::string unit, bool enabled)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      enabled_(enabled),
      tty_(StderrIsTerminal()) {}

void ProgressBar::Update(long long done, long long total) {
  if (!enabled_) return;
  if (tty_) {
    constexpr int kWidth = 30;
    const auto filled = static_cast<size_t>(total > 0 ? done * kWidth / total : kWidth);
    std::fprintf(stderr, "\r%-9s [%s%s] %lld/%lld %s", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done,
                 total, unit_.c_str());
    std::fflush(stderr);
    drawn_ = true;
    return;
  }
  const int quarter = total > 0 ? static_cast<int>(done * 4 / total) : 4;
  if (quarter == last_quarter_) return;
  last_quarter_ = quarter;
  std::fprintf(stderr, "%s: %d%% (%lld/%lld %s)\n", label_.c_str(), quarter * 25, done, total,
               unit_.c_str());
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  if (!enabled_ || !tty_ || !drawn_) return;
  std::fprintf(stderr, "\r%*s\r", 80, "");
  std::fflush(stderr);
  drawn_ = false;
}

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) != 0; }

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

sim::Camera FramedCamera(sim::CameraPreset preset,
                         const std::function<std::vector<sim::SceneRobot>(double)>& scene_at,
                         int num_frames, double fps, double end_s, double aspect) {
  Eigen::AlignedBox3d bounds;
  for (int k = 0; k < num_frames; k += std::max(1, num_frames / 40)) {
    bounds.extend(sim::VisualBounds(scene_at(k / fps)));
  }
  bounds.extend(sim::VisualBounds(scene_at(end_s)));
  return sim::PresetCamera(preset, bounds, aspect);
}

}  // namespace rehearse::apps
