#pragma once

#include <map>
#include <string>
#include <vector>

namespace rehearse::core {

/// Parameters of every safety check. The defaults here are the documented defaults; the file
/// `assets/config/safety.yaml` spells them out and a user can copy and override any subset
/// (LoadSafetyConfig). Units are in the names.
struct SafetyConfig {
  struct JointPosition {
    /// A position closer than this to a limit, or beyond it, is a violation (rad or m).
    double margin_rad = 0.0;
  } joint_position;

  struct JointVelocity {
    /// Fraction of each URDF velocity limit allowed (1.0 = the limit itself).
    double limit_scale = 1.0;
    /// Per-joint overrides of the limit (rad/s or m/s), by joint name.
    std::map<std::string, double> overrides;
  } joint_velocity;

  struct JointAcceleration {
    /// Limit for every revolute joint (rad/s²) and every prismatic joint (m/s²); URDF has none.
    double default_limit_rad_s2 = 150.0;
    double default_limit_m_s2 = 20.0;
    std::map<std::string, double> overrides;
  } joint_acceleration;

  struct SelfCollision {
    /// Penetration depth beyond which two links count as colliding (m).
    double penetration_tolerance_m = 0.005;
    /// Link pairs that may touch ("link_a|link_b", either order).
    std::vector<std::string> allowed_pairs;
  } self_collision;

  struct Ground {
    /// Links that may touch the floor. Empty: links whose name contains "ankle_roll", "foot"
    /// or "ankle_link" (and, failing those, the lowest link at the first frame).
    std::vector<std::string> foot_links;
    /// Depth below the floor tolerated for any link (m).
    double penetration_tolerance_m = 0.01;
    /// A non-foot link closer than this to the floor counts as touching it (m).
    double contact_distance_m = 0.005;
  } ground;

  struct Balance {
    /// A foot point closer than this to the floor supports the robot (m).
    double contact_distance_m = 0.005;
    /// The centre of mass must lie at least this far inside the support polygon (m).
    double margin_m = 0.0;
    /// A motion with its own base trajectory (walking, turning) is judged dynamically: the
    /// point tested is the cart-table zero-moment point p = c − c_z · c̈ / (g + c̈_z) of the
    /// centre of mass c instead of its floor projection, with c̈ the second difference over
    /// ±zmp_window_s / 2 (at least one frame; the motion at rest before its first and after its
    /// last frame). 0 tests the floor projection for every motion (quasi-static only) (s).
    double zmp_window_s = 0.1;
  } balance;

  struct PhysicsReplay {
    /// Physics rate (Hz; the fixed time step is its inverse).
    double rate_hz = 120.0;
    /// A robot standing free holds its feet with the stable-PD prediction while the contact
    /// wrench allows it; a step in which it cannot (a foot tipping, slipping or lifting) is split
    /// into substeps of at most 1 / release_rate_hz s for Bullet's contact solve (Hz).
    double release_rate_hz = 240.0;
    /// Hold the stance feet with the stable-PD prediction while physically possible (false:
    /// Bullet's contacts carry the feet in every step, which needs rate_hz ≥ 240).
    bool hold_stance = true;
    /// Constraint-solver iterations for a robot standing free (the solver sees only contacts)
    /// and for one whose base is assisted along its trajectory (PD rows in the solver too).
    int solver_iterations = 5;
    int assisted_solver_iterations = 20;
    /// PD gains: kp_i = stiffness_per_effort · effort_limit_i (1/rad: the effort limit is
    /// reached at 1/stiffness_per_effort rad of error), kd_i = damping_s · kp_i.
    double stiffness_per_effort = 20.0;
    double damping_s = 0.05;
    /// Hold the first frame this long before the motion starts, to settle contacts (s).
    double settle_s = 0.5;
    /// A fall: pelvis dropping more than this below its commanded height (m) ...
    double max_pelvis_drop_m = 0.25;
    /// ... or the torso tilting more than this from upright (rad) ...
    double max_tilt_rad = 0.7;
    /// ... or a non-foot link on the floor.
    bool fail_on_non_foot_contact = true;
    /// Tracking error beyond this on any joint fails (rad or m).
    double max_tracking_error_rad = 0.35;
    /// Treat hand joints (names starting L_ or R_) as rigid: fingers do not affect balance and
    /// cost a third of the simulation.
    bool lock_fingers = true;
    /// Soft base constraint for motions that carry a base trajectory (N/m, N·s/m, N·m/rad).
    /// The wrench is explicit: damping above about (root link mass or inertia) / time step
    /// diverges, hence the small angular damping.
    double assist_linear_stiffness = 20000.0;
    double assist_linear_damping = 1000.0;
    double assist_angular_stiffness = 2000.0;
    double assist_angular_damping = 40.0;
  } physics_replay;
};

/// Reads a safety config YAML over the defaults: every key optional, unknown keys refused.
/// Throws std::runtime_error "FILE:LINE: key 'x.y': expected ..., found ...".
SafetyConfig LoadSafetyConfig(const std::string& path);

/// The defaults as YAML, the same text as assets/config/safety.yaml is generated from.
std::string SafetyConfigToYaml(const SafetyConfig& config);

}  // namespace rehearse::core
