#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/safety/check.h"
#include "core/safety/safety_config.h"

namespace rehearse::sim {

/// `physics_replay`: plays the motion on a floating-base robot under gravity, with ground
/// contact and PD joint tracking computed as torques (clamped at the URDF effort limits), at a
/// fixed step. It fails on a fall — the root link (pelvis) dropping more than
/// `max_pelvis_drop_m` below its commanded height, tilting more than `max_tilt_rad` from its
/// commanded orientation, or a non-foot link touching the floor — and on a joint lagging its
/// command by more than `max_tracking_error_rad`. The replay stops at a fall.
///
/// A motion without a base trajectory starts standing (feet on the floor, see
/// sim::MotionBasePoses) and stands free. A motion with one (walking, turning: on the real
/// robot a gait controller keeps balance) has its base pulled towards that trajectory by a
/// soft spring-damper wrench; the check reports the force and torque that assistance needed
/// (figures `max_assist_force_n`, `max_assist_torque_nm`) instead of calling every step a
/// fall. Effort saturation is reported per joint in the notes; it does not fail by itself.
///
/// Gains: kp = stiffness_per_effort · effort limit (N·m/rad), kd = damping_s · kp, with the
/// torque clamped at the effort limit. A robot standing free gets the contact-aware stable PD
/// (sim::PdMode::kStableContact: the end of the step predicted with the mass matrix and the
/// stance feet held); an assisted base gets implicit PD rows in Bullet's solver
/// (sim::PdMode::kImplicit, assisted_solver_iterations).
///
/// Stepping (robot standing free, `hold_stance`): the replay steps at `rate_hz` (120 Hz) and
/// the stance feet are held by the stable-PD prediction itself (RobotBuildOptions::
/// hold_supports): the constraint force of its solve is applied to the feet as the contact
/// wrench and Bullet solves no contact rows for them — as long as that wrench is one a floor can
/// give: pushing, inside the friction cone, torsion within friction, centre of pressure at
/// least 5 mm inside each sole's contact polygon. A step in which it is not (a foot tipping over
/// its edge, slipping or lifting, a fall starting) releases the feet to Bullet's contacts and is
/// taken in substeps of at most 1 / `release_rate_hz` (240 Hz), the rate at which Bullet's
/// contact solve stands the stiff ankles; at 120 Hz it does not. The contacts of every other
/// link are Bullet's throughout, so the non-foot contact test sees them. The figure
/// `held_stance_fraction` gives the share of steps held. Falls happen within about 0.02 s of
/// where a 240-Hz replay on Bullet's contacts alone has them (the bundled examples).
///
/// Cost (humanoid58, 10-s clip, 2-core AMD EPYC VM): the 2,520 steps of 240 Hz on Bullet's
/// contacts took 224 ms; 1,260 held steps at 120 Hz take about 50 ms (see README "Measured").
/// Deterministic: the same motion gives the same figures, bit for bit, whatever --jobs.
class PhysicsReplayCheck final : public core::Check {
 public:
  PhysicsReplayCheck(core::SafetyConfig::PhysicsReplay params, std::vector<std::string> foot_links);
  std::string_view name() const override { return "physics_replay"; }
  int cost() const override { return 10; }
  core::CheckOutcome Run(const core::MotionInput& input) const override;

 private:
  core::SafetyConfig::PhysicsReplay params_;
  std::vector<std::string> foot_links_;
};

/// Names of the hand joints locked by `lock_fingers`: those starting with "L_" or "R_".
std::vector<std::string> FingerJoints(const core::RobotModel& model);

}  // namespace rehearse::sim
