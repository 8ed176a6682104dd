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
/// Gains: kp = stiffness_per_effort · effort limit (N·m/rad), kd = damping_s · kp, solved
/// implicitly (sim::PdMode::kImplicit) with the torque clamped at the effort limit.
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
