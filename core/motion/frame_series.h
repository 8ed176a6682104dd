#pragma once

// Small helpers over per-frame series, shared by the gait cycle and the path re-timing.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace rehearse::core {

/// Heading (rad) of a rotation: the yaw of its x axis over the floor.
inline double YawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// Centred moving average over ±half samples, the window shrinking at the ends (so the end
/// values are kept). T: double or a fixed-size Eigen vector.
template <typename T>
std::vector<T> MovingAverage(const std::vector<T>& values, int half) {
  std::vector<T> out(values.size());
  const int n = static_cast<int>(values.size());
  for (int i = 0; i < n; ++i) {
    const int w = std::min({half, i, n - 1 - i});
    T sum = values[static_cast<size_t>(i - w)];
    for (int k = i - w + 1; k <= i + w; ++k) sum = sum + values[static_cast<size_t>(k)];
    out[static_cast<size_t>(i)] = sum * (1.0 / (2 * w + 1));
  }
  return out;
}

/// Centred moving average over ±half samples, the ends extended by their values: unlike a
/// shrinking window this never turns a swing near the ends into a fast drift.
template <typename T>
std::vector<T> PaddedAverage(const std::vector<T>& values, int half) {
  std::vector<T> out(values.size());
  const int n = static_cast<int>(values.size());
  for (int i = 0; i < n; ++i) {
    T sum = values[static_cast<size_t>(std::clamp(i - half, 0, n - 1))];
    for (int k = i - half + 1; k <= i + half; ++k) {
      sum = sum + values[static_cast<size_t>(std::clamp(k, 0, n - 1))];
    }
    out[static_cast<size_t>(i)] = sum * (1.0 / (2 * half + 1));
  }
  return out;
}

/// Linear interpolation of per-frame values at fractional frame x (clamped to the series;
/// at least one value).
template <typename T>
T Interpolate(const std::vector<T>& values, double x) {
  x = std::clamp(x, 0.0, static_cast<double>(values.size() - 1));
  const auto i = static_cast<size_t>(std::floor(x));
  const size_t j = std::min(i + 1, values.size() - 1);
  const double s = x - static_cast<double>(i);
  return values[i] * (1.0 - s) + values[j] * s;
}

}  // namespace rehearse::core
