#include "core/motion/path_retime.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/motion/frame_series.h"

namespace rehearse::core {

PathRetiming RetimeBasePath(const std::vector<GaitSegment>& segments, double fps,
                            const PathRetimeLimits& limits, std::vector<BasePose>* bases) {
  const int n = static_cast<int>(bases->size());
  if (n < 1 || !(fps > 0.0) || segments.empty() || segments.front().first_frame != 0 ||
      segments.back().last_frame != n - 1) {
    throw std::invalid_argument(
        "RetimeBasePath: expected one base pose per frame, covered by the segments, and fps > 0");
  }
  if (!(limits.max_speed_m_s > 0.0) || !(limits.max_yaw_rate_rad_s > 0.0) ||
      !(limits.max_side_speed_m_s > 0.0) || !(limits.catch_up_rate >= 1.0) ||
      !(limits.hold_s >= 0.0) || !(limits.smoothing_s >= 0.0)) {
    throw std::invalid_argument(
        "RetimeBasePath: expected positive limits, catch_up_rate >= 1 and hold_s, smoothing_s "
        ">= 0");
  }
  const std::vector<BasePose> source = *bases;
  auto segment_of = [&](int f) {
    for (size_t s = 0; s < segments.size(); ++s) {
      if (f <= segments[s].last_frame) return static_cast<int>(s);
    }
    return static_cast<int>(segments.size()) - 1;
  };
  auto moving = [&](int s) { return segments[static_cast<size_t>(s)].mode != GaitMode::kStanding; };

  // The demand of the path per input frame: speed and yaw rate against the shared budget.
  std::vector<double> x(static_cast<size_t>(n));
  std::vector<double> y(static_cast<size_t>(n));
  std::vector<double> yaw(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const auto i = static_cast<size_t>(f);
    x[i] = source[i].position_m.x();
    y[i] = source[i].position_m.y();
    const double a = YawOf(source[i].orientation.toRotationMatrix());
    yaw[i] = f == 0 ? a : yaw[i - 1] + std::remainder(a - yaw[i - 1], 2.0 * M_PI);
  }
  // Averaged over a step first: the pelvis sways and the hips swing within every step, and
  // only what is left over a step is walking and turning.
  const int step_half = std::max(1, static_cast<int>(std::lround(0.5 * limits.smoothing_s * fps)));
  x = PaddedAverage(x, step_half);
  y = PaddedAverage(y, step_half);
  const std::vector<double> heading = PaddedAverage(yaw, step_half);
  std::vector<double> demand(static_cast<size_t>(n), 0.0);
  PathRetiming result;
  for (int f = 0; f < n && n > 1; ++f) {
    const auto i = static_cast<size_t>(f);
    const auto lo = static_cast<size_t>(std::max(0, f - 1));
    const auto hi = static_cast<size_t>(std::min(n - 1, f + 1));
    const double span = static_cast<double>(hi - lo) / fps;
    const double c = std::cos(heading[i]);
    const double s = std::sin(heading[i]);
    const double dx = (x[hi] - x[lo]) / span;
    const double dy = (y[hi] - y[lo]) / span;
    const double forward = c * dx + s * dy;
    const double sideways = -s * dx + c * dy;
    const double turn = (heading[hi] - heading[lo]) / span;
    if (!moving(segment_of(f))) continue;
    demand[i] = std::abs(forward) / limits.max_speed_m_s +
                std::abs(sideways) / limits.max_side_speed_m_s +
                std::abs(turn) / limits.max_yaw_rate_rad_s;
    result.worst_demand = std::max(result.worst_demand, demand[i]);
  }
  // The averages lag a change of pace by up to half a window: each frame takes the largest
  // demand within it.
  {
    const std::vector<double> averaged = demand;
    for (int f = 0; f < n; ++f) {
      if (!moving(segment_of(f))) continue;  // standing holds the base still
      for (int k = std::max(0, f - step_half); k <= std::min(n - 1, f + step_half); ++k) {
        demand[static_cast<size_t>(f)] =
            std::max(demand[static_cast<size_t>(f)], averaged[static_cast<size_t>(k)]);
      }
    }
  }

  // Progress through the input's frames, frame by frame: as fast as the budget allows, never
  // ahead of the human; a wait at the start when the motion starts on the move.
  const int hold = static_cast<int>(std::lround(limits.hold_s * fps));
  const int half = static_cast<int>(std::lround(0.5 * limits.smoothing_s * fps));
  const int start_hold = moving(0) ? std::min(hold, n) : 0;
  // Input frames per robot frame at input frame x.
  auto rate_at = [&](double frame) {
    const double d = Interpolate(demand, frame);
    return d * limits.catch_up_rate > 1.0 ? 1.0 / d : limits.catch_up_rate;
  };
  std::vector<double> u(static_cast<size_t>(n), 0.0);
  for (int f = 1; f < n; ++f) {
    const auto i = static_cast<size_t>(f);
    if (f < start_hold + (start_hold > 0 ? half : 0)) continue;
    u[i] = std::min(
        {u[i - 1] + rate_at(u[i - 1]), static_cast<double>(f), static_cast<double>(n - 1)});
  }
  // A robot still on the move hold_s before the end stops there (after slowing down over the
  // smoothing window).
  const int freeze = n - 1 - hold - half;
  bool frozen = false;
  if (freeze > 0) {
    for (int f = freeze + 1; f < n && !frozen; ++f) {
      frozen = moving(segment_of(static_cast<int>(std::lround(u[static_cast<size_t>(f)]))));
    }
    if (frozen) {
      for (int f = freeze + 1; f < n; ++f)
        u[static_cast<size_t>(f)] = u[static_cast<size_t>(freeze)];
    }
  }
  for (int f = 0; f < n; ++f) {
    result.retimed |= u[static_cast<size_t>(f)] < f - 1e-9;
  }
  if (!result.retimed) {
    for (int f = 0; f < n; ++f) result.source_frame.push_back(f);
    result.segments = segments;
    for (size_t s = 0; s < segments.size(); ++s)
      result.source_segment.push_back(static_cast<int>(s));
    return result;
  }
  u = MovingAverage(u, half);
  // The average mixes the rates of a window: where a fast stretch of the path begins, those
  // of the slow one before it. Held to the budget once more (this only slows down).
  for (int f = 1; f < n; ++f) {
    const auto i = static_cast<size_t>(f);
    u[i] = std::min(u[i], u[i - 1] + rate_at(u[i - 1]));
  }
  // That may have lowered the frames before the end hold: the hold stays still.
  if (frozen) {
    for (int f = n - hold; f < n; ++f)
      u[static_cast<size_t>(f)] = u[static_cast<size_t>(n - 1 - hold)];
  }
  result.source_frame = u;

  // The robot's segments: runs of frames in the same input segment, or in a hold.
  constexpr int kStartHold = -1;
  constexpr int kEndHold = -2;
  auto label = [&](int f) {
    if (f < start_hold) return kStartHold;
    if (frozen && f >= n - hold) return kEndHold;
    return segment_of(static_cast<int>(std::lround(u[static_cast<size_t>(f)])));
  };
  for (int f = 0; f < n;) {
    const int l = label(f);
    int last = f;
    while (last + 1 < n && label(last + 1) == l) ++last;
    GaitSegment segment;
    if (l >= 0) segment = segments[static_cast<size_t>(l)];
    segment.first_frame = f;
    segment.last_frame = last;
    segment.steps = 0;
    const bool standing = segment.mode == GaitMode::kStanding;
    if (standing && !result.segments.empty() &&
        result.segments.back().mode == GaitMode::kStanding) {
      result.segments.back().last_frame = last;  // a hold next to a standing segment joins it
    } else {
      result.segments.push_back(segment);
      result.source_segment.push_back(l >= 0 ? l : -1);
    }
    f = last + 1;
  }

  // The robot's bases: the input's, at its progress along them.
  for (int f = 0; f < n; ++f) {
    const double s = u[static_cast<size_t>(f)];
    const auto i = static_cast<size_t>(std::floor(s));
    const size_t j = std::min(i + 1, source.size() - 1);
    const double w = s - static_cast<double>(i);
    BasePose& base = (*bases)[static_cast<size_t>(f)];
    base.position_m = (1.0 - w) * source[i].position_m + w * source[j].position_m;
    base.orientation = source[i].orientation.slerp(w, source[j].orientation);
    const double lag_m =
        (base.position_m - source[static_cast<size_t>(f)].position_m).head<2>().norm();
    result.max_lag_s = std::max(result.max_lag_s, (f - s) / fps);
    result.max_lag_m = std::max(result.max_lag_m, lag_m);
    if (f == n - 1) {
      result.end_lag_s = (f - s) / fps;
      result.end_short_m = lag_m;
    }
  }
  return result;
}

}  // namespace rehearse::core
