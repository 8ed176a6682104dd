#pragma once

#include <string>
#include <vector>

#include "core/motion/acceleration_limit.h"
#include "core/motion/gait.h"
#include "core/motion/human_motion.h"
#include "core/motion/path_retime.h"
#include "core/motion/shape_adaptation.h"
#include "core/motion/speed_limit.h"
#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// Reads a human motion by extension: `.npy` (HumanML3D positions, `npy_fps`, `sample`) or
/// `.bvh` (`bvh_scale` metres per unit; 0 detects). Throws the reader's std::runtime_error.
HumanMotion ReadHumanMotion(const std::string& path, double npy_fps = 20.0, int sample = 0,
                            double bvh_scale = 0.0);

/// Options of Retarget.
struct RetargetOptions {
  GaitThresholds gait;
  /// Output frame rate; 0 keeps the input's.
  double fps = 0.0;
  /// Height of the robot's root (pelvis) when standing (m): the base height of the output.
  double standing_root_height_m = 0.93;
  /// When > 0, after the first frame the IK moves no joint faster than this fraction of its
  /// URDF velocity limit from the frame before. Off by default: on the CMU and HumanML3D test
  /// clips a bounded IK that has to leave a poor basin stays in it for seconds (mean error 1 →
  /// 3 cm, 4 → 8.5 cm), while the unbounded IK with the speed pass below keeps the accuracy and
  /// the speed limits both.
  double ik_speed_fraction = 0.0;
  /// Zero-phase smoothing of the joint tracks after the speed pass (SmoothTrajectory), over a
  /// window of this length (s); it removes frame-to-frame jitter (mocap noise, the genetic
  /// search's last millimetres) that would show as acceleration; 0 turns it off.
  double smoothing_s = 0.1;
  /// The final joint-speed pass (LimitJointSpeed) keeps every coordinate within this fraction
  /// of its URDF velocity limit; 0 turns the pass off.
  double speed_limit_fraction = 0.95;
  /// The base heading (the hips' yaw) is smoothed over this window (s; 0: off) and kept
  /// within this yaw rate (rad/s) and yaw acceleration (rad/s²) (either 0: no limit), so that
  /// the hip line's swing in a step or a throw does not spin the whole robot; the waist takes
  /// up the rest of the hips' turn.
  double base_heading_smoothing_s = 0.3;
  double base_yaw_rate_limit_rad_s = 3.0;
  double base_yaw_acceleration_limit_rad_s2 = 15.0;
  /// Acceleration limits per coordinate of q (rad/s² or m/s²), normally the safety gate's
  /// joint_acceleration limits (see JointAccelerationLimits). When given (size
  /// num_positions()), a last pass (LimitJointMotion) replaces every joint track that exceeds
  /// motion_limit_fraction of its URDF speed or of this acceleration by the closest track
  /// within both and the position limits. Empty: no acceleration pass.
  Eigen::VectorXd acceleration_limits;
  /// The fraction of the speed and acceleration limits the last pass keeps to, in (0, 1].
  double motion_limit_fraction = 0.9;
};

/// What the genetic local search did over a motion.
struct GaSummary {
  bool enabled = false;
  uint64_t seed = 0;
  /// Stage names, and per stage the mean over frames of f before its first run and after its
  /// last run (the paper's Eq. 4, see GaFitness).
  std::vector<std::string> stages;
  std::vector<double> mean_f_before;
  std::vector<double> mean_f_after;
  /// Frames where the IK result missed a threshold (so the search ran), and the rounds run.
  int frames_searched = 0;
  double mean_rounds = 0.0;
  /// Fitness evaluations (one forward kinematics each) over the whole motion.
  long long evaluations = 0;
};

/// How far one orientation key's link is from its target over a motion with rotations.
struct OrientationError {
  /// The robot link and the key point whose skeleton joint gives the target.
  std::string link;
  std::string key_point;
  /// The key's IK weight (0: measured only, not followed).
  double weight = 0.0;
  /// Angle of R_link · R_targetᵀ of the output (after IK, genetic search, the speed pass and
  /// smoothing), mean and largest over the input frames (degrees).
  double mean_deg = 0.0;
  double max_deg = 0.0;
};

/// The retargeted motion and what it took.
struct RetargetResult {
  /// All joints of the robot (fingers and legs at their default), with a base trajectory.
  JointTrajectory trajectory;
  std::vector<GaitSegment> segments;
  /// Mean key-point error per input frame of the output (after IK, genetic search and the
  /// speed pass) (m), and mean and largest over the whole motion.
  std::vector<double> frame_error_m;
  double mean_error_m = 0.0;
  double max_error_m = 0.0;
  /// The same figures for the IK result alone, before the genetic search (m).
  double ik_mean_error_m = 0.0;
  double ik_max_error_m = 0.0;
  GaSummary ga;
  /// One entry per orientation key (RetargetConfig::orientation_keys, in order) when the input
  /// has rotations; empty otherwise (HumanML3D positions).
  std::vector<OrientationError> orientation_errors;
  /// What the final joint-speed pass changed (nothing when every step was within limits).
  SpeedLimitReport speed_limit;
  /// What the final speed-and-acceleration pass changed (options.acceleration_limits).
  bool motion_limit_run = false;
  MotionLimitReport motion_limit;
  /// How the base path was re-timed to the gait's pace (walking motions only).
  PathRetiming retiming;
  /// Remarks for the report (e.g. which gait the legs got).
  std::vector<std::string> notes;
};

/// Human motion → robot joint trajectory: gait classification of the root path, shape
/// adaptation of the key points to the robot's segment lengths, per-frame upper-body IK
/// (core/motion/upper_body_ik.h) warm-started from the previous frame, the genetic local
/// search (config.ga, seeded with config.seed; core/motion/genetic_search.h) and a final
/// joint-speed pass (options.speed_limit_fraction). The output stays within the joint
/// position limits. The base follows the human pelvis over the floor and its heading (from
/// the hips), at the standing root height, held still through standing segments and moving on
/// from where it stood (no jump at a segment change). Lower body: standing segments hold the
/// robot's standing stance; each run of walking and turning segments gets the kinematic gait
/// cycle of config.gait (core/motion/gait_cycle.h: footsteps along the pelvis path, leg IK,
/// crouch and lateral sway of the base), with the steps counted per segment
/// (GaitSegment::steps). A robot whose legs the gait cannot resolve keeps the stance (noted).
/// Where the input has joint rotations (BVH), each orientation key of config with weight > 0
/// is an IK and GA target for its link (head, palms: R_joint(t) · RestPoseLinkOrientation), and
/// a palm's target also points the keep-out check past the wrist; every key's error is
/// reported (RetargetResult::orientation_errors). Positions-only input (HumanML3D) is not
/// affected by the orientation keys.
/// Throws std::runtime_error when the map lacks a joint.
RetargetResult Retarget(const HumanMotion& motion, const RobotModel& model,
                        const RetargetConfig& config, const JointMap& map,
                        const RetargetOptions& options = {});

}  // namespace rehearse::core
