#pragma once

#include <Eigen/Core>

#include "core/robot/robot_model.h"

namespace rehearse::sim {

/// The joint-space mass matrix M(q) (n × n, n = num_positions(); kg·m², kg·m or kg), computed
/// from the model's inertials with the root link held still (fixed base). With
/// `floating_base` the six base coordinates come first (base linear velocity of the root
/// origin, then angular velocity, both in the world frame; root at the world origin with
/// identity orientation), giving a (6 + n) × (6 + n) matrix.
Eigen::MatrixXd JointSpaceMassMatrix(const core::RobotModel& model, const Eigen::VectorXd& q,
                                     bool floating_base = false);

/// Inertia that each joint's PD loop drives when every other joint moves freely:
/// 1 / (M⁻¹)_kk per coordinate k of q (kg·m² or kg). Never more than M_kk; much less for a
/// joint whose subtree hangs on light intermediate links (a hip pitch behind hip roll and yaw
/// links). Coordinates without mass beyond them give 0.
Eigen::VectorXd EffectiveJointInertia(const core::RobotModel& model, const Eigen::VectorXd& q,
                                      bool floating_base = false);

/// PD gains in the units SimRobot::SetPdGains takes (N·m/rad, N·m·s/rad; N/m, N·s/m).
struct PdGains {
  Eigen::VectorXd kp;
  Eigen::VectorXd kd;
  /// The natural frequency the gains were built for after the stability cap (rad/s).
  double natural_frequency_rad_s = 0.0;
};

/// Gains for explicit joint PD that are stable at time step dt_s: each joint k gets, with its
/// effective inertia m_k (EffectiveJointInertia at q), kp = m_k ω², kd = 2 ζ m_k ω. ω is
/// natural_frequency_rad_s, lowered when needed so that every mode of the coupled, linearised
/// system M q̈ = −K q − D q̇ stays within `stability_fraction` of the stability limit of the
/// semi-implicit Euler step Bullet takes (for an isolated joint at ζ = 1 the limit is
/// ω·dt ≈ 0.83).
///
/// Why: SimRobot computes PD torques explicitly once per step. A 15 g finger phalanx at 240 Hz
/// tolerates kp of about 0.1 N·m/rad while a hip takes thousands, so one gain for every joint
/// is unstable on the fingers or limp on the legs. The gains hold for the configuration q and
/// the base condition given; a stance leg carries the body and sees far more inertia (stiffer
/// gains are stable there, not in the air).
///
/// Throws std::invalid_argument when dt_s, natural_frequency_rad_s, damping_ratio or
/// stability_fraction is not positive, or q has the wrong size.
PdGains StablePdGains(const core::RobotModel& model, const Eigen::VectorXd& q, double dt_s,
                      double natural_frequency_rad_s, double damping_ratio = 1.0,
                      double stability_fraction = 0.5, bool floating_base = false);

}  // namespace rehearse::sim
