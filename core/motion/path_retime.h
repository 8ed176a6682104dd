#pragma once

#include <vector>

#include "core/motion/gait.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// How fast the robot's base may travel the human's pelvis path (RetimeBasePath).
struct PathRetimeLimits {
  /// Fastest walk forward or back (m/s), sideways (m/s) and fastest turn (rad/s), along and
  /// across the heading. They share one budget: |forward| / max_speed + |sideways| /
  /// max_side_speed + |yaw rate| / max_yaw_rate ≤ 1.
  double max_speed_m_s = 0.6;
  double max_side_speed_m_s = 0.2;
  double max_yaw_rate_rad_s = 0.8;
  /// Fastest the robot goes through the human's timeline while behind it, as a multiple of the
  /// human's pace (≥ 1): where the human is slow or stands, the robot catches up.
  double catch_up_rate = 2.0;
  /// Double support the robot needs before its first step and after its last (s): a motion
  /// that starts walking makes the robot wait this long first, and a robot still walking
  /// this long before the motion ends stops there.
  double hold_s = 0.4;
  /// About a step (s): the path's speed and turn rate are taken from its averages over this
  /// window (the pelvis sways and the hips swing within a step), and the robot's progress
  /// along the path is averaged over it, so it speeds up and slows down over a step.
  double smoothing_s = 0.6;
};

/// What RetimeBasePath did. Frame times are i / fps throughout.
struct PathRetiming {
  /// Per robot frame: the input frame (fractional) whose base pose it holds; i when not behind.
  std::vector<double> source_frame;
  /// The robot's own segments over its frames: the input's, shifted by the lag (one that the
  /// robot never reaches is left out), plus standing holds at the start and the end.
  std::vector<GaitSegment> segments;
  /// Per robot segment: the input segment it walks, or -1 for a hold.
  std::vector<int> source_segment;
  /// False when the robot kept the human's pace throughout (the bases are untouched).
  bool retimed = false;
  /// Longest the robot was behind the human (s) and farthest behind over the floor (m).
  double max_lag_s = 0.0;
  double max_lag_m = 0.0;
  /// At the last frame: how far along the human's timeline the robot still was (s) and how far
  /// from the human's final pelvis position it stopped (m).
  double end_lag_s = 0.0;
  double end_short_m = 0.0;
  /// Fastest the human path went, in the shared budget (1 = at the limits) (≥ 0).
  double worst_demand = 0.0;
};

/// Re-times the robot's base along the human's pelvis path where the path is faster than the
/// robot walks (the gait modification keeps the path, not its timing): the robot follows the
/// same positions and headings, later, never ahead of the human, at most `limits` fast, and
/// catches up where the human slows down or stands. `bases` (one per frame, the path of the
/// input as Retarget builds it) is replaced by the robot's; `segments` are the input's gait
/// segments over the same frames. The upper body is not retimed (gestures keep their time).
/// Deterministic. Throws std::invalid_argument on sizes that disagree, fps ≤ 0 or limits that
/// are not positive.
PathRetiming RetimeBasePath(const std::vector<GaitSegment>& segments, double fps,
                            const PathRetimeLimits& limits, std::vector<BasePose>* bases);

}  // namespace rehearse::core
