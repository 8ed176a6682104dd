#include "core/motion/gait.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rehearse::core {
namespace {

// Centred moving average over `half` frames either side (shrinking at the ends).
std::vector<double> Smooth(const std::vector<double>& values, int half) {
  std::vector<double> out(values.size());
  const int n = static_cast<int>(values.size());
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - half);
    const int b = std::min(n - 1, i + half);
    double sum = 0.0;
    for (int k = a; k <= b; ++k) sum += values[static_cast<size_t>(k)];
    out[static_cast<size_t>(i)] = sum / (b - a + 1);
  }
  return out;
}

}  // namespace

std::string_view GaitModeName(GaitMode mode) {
  switch (mode) {
    case GaitMode::kStanding:
      return "standing";
    case GaitMode::kWalking:
      return "walking";
    case GaitMode::kTurning:
      return "turning";
  }
  return "?";
}

std::vector<GaitSegment> ClassifyGait(const std::vector<Eigen::Vector2d>& root_xy,
                                      const std::vector<double>& yaw_rad, double fps,
                                      const GaitThresholds& thresholds) {
  if (root_xy.empty() || root_xy.size() != yaw_rad.size()) {
    throw std::invalid_argument(
        "ClassifyGait: expected as many yaw angles as root positions (> 0)");
  }
  if (!(fps > 0.0)) throw std::invalid_argument("ClassifyGait: fps must be > 0");
  const int n = static_cast<int>(root_xy.size());
  // Per-frame speed and yaw rate from backward differences (frame 0 copies frame 1).
  std::vector<double> speed(static_cast<size_t>(n), 0.0);
  std::vector<double> yaw_rate(static_cast<size_t>(n), 0.0);
  for (int i = 1; i < n; ++i) {
    const auto s = static_cast<size_t>(i);
    speed[s] = (root_xy[s] - root_xy[s - 1]).norm() * fps;
    yaw_rate[s] = std::remainder(yaw_rad[s] - yaw_rad[s - 1], 2.0 * M_PI) * fps;
  }
  if (n > 1) {
    speed[0] = speed[1];
    yaw_rate[0] = yaw_rate[1];
  }
  const int half = std::max(0, static_cast<int>(std::lround(0.5 * thresholds.smoothing_s * fps)));
  speed = Smooth(speed, half);
  yaw_rate = Smooth(yaw_rate, half);

  std::vector<GaitMode> modes(static_cast<size_t>(n));
  for (size_t i = 0; i < modes.size(); ++i) {
    modes[i] = std::abs(yaw_rate[i]) > thresholds.turn_rate_rad_s ? GaitMode::kTurning
               : speed[i] > thresholds.walk_speed_m_s             ? GaitMode::kWalking
                                                                  : GaitMode::kStanding;
  }
  // Runs of equal mode; short runs take the mode of the run before (the first, of the next).
  const int min_frames = std::max(1, static_cast<int>(std::lround(thresholds.min_segment_s * fps)));
  std::vector<GaitSegment> runs;
  for (int i = 0; i < n; ++i) {
    if (runs.empty() || runs.back().mode != modes[static_cast<size_t>(i)]) {
      runs.push_back({modes[static_cast<size_t>(i)], i, i, 0.0, 0.0, 0});
    } else {
      runs.back().last_frame = i;
    }
  }
  std::vector<GaitSegment> merged;
  for (size_t r = 0; r < runs.size(); ++r) {
    GaitSegment run = runs[r];
    const bool is_short = run.last_frame - run.first_frame + 1 < min_frames;
    if (is_short && !merged.empty()) {
      merged.back().last_frame = run.last_frame;
    } else if (is_short && r + 1 < runs.size()) {
      runs[r + 1].first_frame = run.first_frame;
    } else if (!merged.empty() && merged.back().mode == run.mode) {
      merged.back().last_frame = run.last_frame;
    } else {
      merged.push_back(run);
    }
  }
  for (GaitSegment& segment : merged) {
    double sum_speed = 0.0;
    double sum_rate = 0.0;
    for (int i = segment.first_frame; i <= segment.last_frame; ++i) {
      sum_speed += speed[static_cast<size_t>(i)];
      sum_rate += yaw_rate[static_cast<size_t>(i)];
    }
    const double count = segment.last_frame - segment.first_frame + 1;
    segment.mean_speed_m_s = sum_speed / count;
    segment.mean_yaw_rate_rad_s = sum_rate / count;
  }
  return merged;
}

}  // namespace rehearse::core
