#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/motion/gait.h"
#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace YAML {
class Node;
}

namespace rehearse::core {

/// One leg for the gait: the marker at the sole centre (its link is the foot) and the knee.
struct GaitLeg {
  std::string foot_marker;
  std::string knee_joint;
};

/// Parameters of the kinematic gait cycle (`gait:` in retarget.yaml; README "Gait"). The
/// defaults suit a 1.6-m, 55-kg humanoid of the GR1 class (humanoid58).
struct GaitParameters {
  /// Longest distance along the path between successive footholds of the two feet (m); a foot
  /// moves twice this in one swing.
  double step_length_m = 0.25;
  /// Distance between the sole centres across the path while walking (m).
  double step_width_m = 0.18;
  /// Closest the sole centres come across the stance foot when a foot lands (m): footholds
  /// of a side-step or a tight turn are moved out to it, never crossing over.
  double min_step_width_m = 0.15;
  /// Nominal (and longest) duration of one step: single support of one foot, then double
  /// support (s).
  double step_duration_s = 0.6;
  /// Shortest step the gait takes when the path asks for more steps (s); a faster path gets
  /// longer steps than step_length_m (reported).
  double min_step_duration_s = 0.35;
  /// Share of a step with both feet down (0 … 0.6).
  double double_support_fraction = 0.2;
  /// Highest lift of the sole over the floor in swing (m).
  double swing_height_m = 0.05;
  /// Largest yaw change between successive footholds (rad); turning takes more steps.
  double max_turn_per_step_rad = 0.35;
  /// The pelvis is lowered this much below the standing height while stepping, so the knees
  /// are bent (m).
  double crouch_m = 0.06;
  /// Double support at the start and at the end of a walk: weight shift and crouch (s).
  double transition_s = 0.4;
  /// Fastest the base walks (m/s) and turns (rad/s), sharing one budget (forward speed /
  /// max_speed + sideways speed / max_side_speed + |yaw rate| / max_yaw_rate ≤ 1): a faster path is
  /// re-timed, the robot walking it behind the human (core/motion/path_retime.h). At most
  /// step_length_m / min_step_duration_s and max_turn_per_step_rad / min_step_duration_s.
  double max_speed_m_s = 0.6;
  double max_yaw_rate_rad_s = 0.8;
  /// Fastest the base moves sideways (m/s), in the same budget.
  double max_side_speed_m_s = 0.2;
  /// Fastest the robot goes through the human's timeline while catching up (× the human's
  /// pace, ≥ 1).
  double catch_up_rate = 2.0;
  /// Lateral sway: the pelvis moves over the support foot so that the zero-moment point of the
  /// cart-table model stays on it (false: the pelvis follows the path exactly).
  bool sway = true;
  /// With sway: standing frames balance too (the base keeps the zero-moment point of the upper
  /// body's motion between the feet, which stay put).
  bool balance_standing = true;
  /// Left leg first.
  std::vector<GaitLeg> legs = {{"left_foot", "left_knee_pitch_joint"},
                               {"right_foot", "right_knee_pitch_joint"}};
};

/// Reads the `gait:` block of a retarget.yaml (every key optional; `legs: {left: {foot_marker,
/// knee}, right: {...}}`). Throws std::runtime_error "FILE:LINE: key 'gait.KEY': ..." on an
/// unknown key, a value out of range or a marker or knee the robot lacks.
GaitParameters LoadGaitParameters(const std::string& file, const YAML::Node& node,
                                  const RobotModel& model);

/// One swing of one foot.
struct Footstep {
  /// 0 = the first leg of GaitParameters::legs (left), 1 = the second.
  int foot = 0;
  /// Index into the segments the step lands in.
  int segment = 0;
  /// Lift-off and touch-down (s).
  double lift_s = 0.0;
  double land_s = 0.0;
  /// Sole centre over the floor (m) and yaw (rad) before and after, in the world frame.
  Eigen::Vector2d from_xy = Eigen::Vector2d::Zero();
  Eigen::Vector2d to_xy = Eigen::Vector2d::Zero();
  double from_yaw_rad = 0.0;
  double to_yaw_rad = 0.0;
};

/// What ApplyGaitCycle did.
struct GaitCycleResult {
  std::vector<Footstep> steps;
  /// Per segment: the steps that landed in it (standing: 0).
  std::vector<int> steps_per_segment;
  /// Worst sole error of the leg IK over all frames (m, rad): > 0 only where a foothold was
  /// out of reach or a joint limit held the leg.
  double max_sole_error_m = 0.0;
  double max_sole_error_rad = 0.0;
  /// Footholds moved out from or turned back toward the stance foot (min_step_width_m,
  /// max_turn_per_step_rad).
  int footholds_moved = 0;
  /// Farthest standing balance moved the base over the floor from where it stood (m).
  double max_standing_shift_m = 0.0;
  /// Longest step taken along the path (m).
  double longest_step_m = 0.0;
  /// Remarks (walks too short to step, steps longer than step_length_m).
  std::vector<std::string> notes;
};

/// Replaces the lower body of a retargeted motion with the robot's gait for each segment
/// (the paper's gait modification). `bases` holds the base (root) pose per frame — the pelvis
/// path, still through standing segments — and `q` (frames × num_positions) the configuration
/// per frame with the upper body already solved; frame i is at time i / fps.
///
/// Standing segments keep the stance: the legs at the default pose and the base as given. Each
/// run of walking and turning segments becomes one walk: a double-support transition (weight
/// shift, crouch by params.crouch_m), alternating steps with footholds placed along the
/// (step-averaged) path at each foot's mid-stance, offset by ±step_width/2 across the heading
/// and turned to it (turning in place or on the move), and a final transition that brings the
/// feet side by side at the stance where the next standing segment holds the base. Feet are
/// flat on the floor in stance and flat in swing, which follows a minimum-jerk path forward and
/// a smooth 64·s³(1−s)³ bump up. With params.sway, the base's floor position solves a sparse
/// least-squares problem: follow the path closely along the heading and loosely across it,
/// put the cart-table zero-moment point p = c − (z_c / g) c̈ of the centre of mass c (including
/// the upper body's own offset) on the support foot (across the heading) and keep the jerk
/// small; it starts and ends at rest where the walk's neighbours hold the base. The base height
/// follows the crouch; its orientation is kept. The legs come from LegIk, warm-started frame to
/// frame. Deterministic. Throws std::runtime_error when the legs cannot be resolved (LegIk)
/// and std::invalid_argument when the sizes disagree.
GaitCycleResult ApplyGaitCycle(const RobotModel& model, const GaitParameters& params,
                               const std::vector<GaitSegment>& segments, double fps,
                               std::vector<BasePose>* bases, Eigen::MatrixXd* q);

}  // namespace rehearse::core
