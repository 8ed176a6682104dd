#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/robot/robot_model.h"

namespace rehearse::core {

/// The minimum-jerk blend 10τ³ − 15τ⁴ + 6τ⁵ of τ clamped to [0, 1]: 0 → 1 with zero velocity
/// and acceleration at both ends.
double MinimumJerk(double tau);

/// Linear interpolation of q (one row per time) at time t, clamped to the ends. `times_s` is
/// strictly increasing and as long as q has rows.
Eigen::VectorXd InterpolatePose(const std::vector<double>& times_s, const Eigen::MatrixXd& q,
                                double t);

/// Time for a minimum-jerk move of `model`'s coordinates from `from` to `to` that stays under
/// half of every velocity limit and a third of the gate's default acceleration limit
/// (150 rad/s²); at least 0.5 s. 0 when they already agree (within 1e-3).
double RampDuration(const RobotModel& model, const Eigen::VectorXd& from,
                    const Eigen::VectorXd& to);

}  // namespace rehearse::core
