#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// What LimitJointSpeed changed.
struct SpeedLimitReport {
  /// Frames in which at least one coordinate was held back, and (frame, coordinate) pairs.
  int frames_limited = 0;
  int values_limited = 0;
  /// Largest speed before limiting as a multiple of its allowed speed (≤ 1 when nothing acted).
  double worst_ratio = 0.0;
  /// Names of the coordinates held back at least once, in column order.
  std::vector<std::string> joints;
};

/// Final joint-speed pass: limits every coordinate's step between frames to
/// fraction · velocity_limit · dt. The pass runs forward (a jump is followed at the allowed
/// speed) and backward (it is anticipated) and keeps the mean of the two, so a jump is spread
/// evenly around the frame where it happened. Columns of `trajectory` must be the coordinates
/// `velocity_limits` describes (rad/s or m/s, > 0). Every value written is a mean of values
/// between two inputs, so the pass never leaves the position limits the input kept. Throws
/// std::invalid_argument when the sizes differ or fraction is not positive.
SpeedLimitReport LimitJointSpeed(JointTrajectory* trajectory,
                                 const Eigen::VectorXd& velocity_limits, double fraction);

/// Zero-phase smoothing of every column with a triangular kernel of half width `half_frames`
/// (0: nothing), the ends padded with their first/last value. A weighted mean of values within
/// the limits stays within them, and a step between output frames is a weighted mean of input
/// steps, so the filter never raises the largest speed.
void SmoothTrajectory(JointTrajectory* trajectory, int half_frames);

}  // namespace rehearse::core
