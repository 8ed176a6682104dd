#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// Bounds of LimitJointMotion, one value per trajectory column.
struct MotionBounds {
  /// Position limits (rad or m); infinite values for a continuous joint.
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  /// Speed limits (rad/s or m/s, > 0): the URDF velocity limits.
  Eigen::VectorXd velocity;
  /// Acceleration limits (rad/s² or m/s², > 0): the safety gate's joint_acceleration limits.
  Eigen::VectorXd acceleration;
};

/// What LimitJointMotion changed.
struct MotionLimitReport {
  /// Columns whose track was re-solved (some speed or acceleration above fraction · limit),
  /// by name, in column order.
  std::vector<std::string> joints;
  /// Frames in which at least one re-solved value moved by more than 1e-6 rad.
  int frames_changed = 0;
  /// Largest |acceleration| / limit before and after the pass, over every column and interior
  /// frame (the gate's second finite difference).
  double worst_acceleration_ratio_before = 0.0;
  double worst_acceleration_ratio_after = 0.0;
  /// Largest |speed| / limit before and after, over every column and step.
  double worst_speed_ratio_before = 0.0;
  double worst_speed_ratio_after = 0.0;
  /// Largest change of one value (rad or m) and the solver iterations over all columns.
  double max_change = 0.0;
  int iterations = 0;
  /// Columns where the solver stopped with a speed or acceleration still above its limit
  /// and the track was drawn toward a constant to meet it (0 when the solver converged).
  int columns_shrunk = 0;
};

/// Final tracking pass: every column whose speed or acceleration (the gate's finite
/// differences, at the trajectory's own times) exceeds `fraction` of its bound somewhere is
/// replaced by the closest track (least squares over all frames) that keeps every speed within
/// fraction · velocity, every acceleration within fraction · acceleration and every position
/// within [lower, upper]. Columns within their bounds are left bit-identical. The problem is a
/// convex QP per column, solved by ADMM over the banded normal matrix (factorised once);
/// `max_iterations` bounds the work per column. The result is clamped into the position
/// limits; the fraction leaves room for the solver's last residuals. Should a column still exceed
/// a full limit after `max_iterations`, it is drawn toward a constant within its position
/// limits by the excess, which scales every speed and acceleration exactly: the result is
/// always within the full limits (the report gives the ratios reached). Throws
/// std::invalid_argument when a bound has the wrong size or a non-positive speed or acceleration
/// limit, fraction is not in (0, 1], or a time step is not positive.
MotionLimitReport LimitJointMotion(JointTrajectory* trajectory, const MotionBounds& bounds,
                                   double fraction, int max_iterations = 2000);

/// Largest |acceleration| / limit of column `k` over the interior frames, with the gate's
/// second finite difference 2 (v₁₂ − v₀₁) / (t₂ − t₀).
double WorstAccelerationRatio(const JointTrajectory& trajectory, Eigen::Index k, double limit);

}  // namespace rehearse::core
