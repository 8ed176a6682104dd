#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// One face cue's servo track placed on the timeline, with the ramps that lead into it from
/// what the head was doing and back out of it.
struct PlacedFaceCue {
  /// When the cue's first frame plays (s, timeline clock).
  double start_s = 0.0;
  /// Frame times from 0 (strictly increasing) and the head's coordinates per frame.
  std::vector<double> times_s;
  Eigen::MatrixXd q;
  /// Minimum-jerk ramps: in, ending at start_s; out, starting at the last frame (s).
  double ramp_in_s = 0.0;
  double ramp_out_s = 0.0;

  double end_s() const { return start_s + times_s.back(); }
};

/// The head's track on the timeline clock: neutral where no cue plays, each cue entered by a
/// minimum-jerk ramp that ends at its start and left by one that begins at its last frame
/// (RampDuration: within half the head's velocity limits and a third of the default
/// acceleration limit), so the head never jumps at a cue's edges. Frames inside a cue are
/// interpolated linearly. A later cue plays over an earlier one, its ramps blending from and
/// back to whatever the earlier ones show.
class FaceTimelineTrack {
 public:
  /// A track for `head` (a fixed-base model: its coordinates are its joint positions), at rest
  /// in `neutral` (one value per coordinate; std::invalid_argument otherwise).
  FaceTimelineTrack(const RobotModel& head, Eigen::VectorXd neutral);

  /// Places a cue whose first frame plays at `start_s`: `times_s` (any start, strictly
  /// increasing, at least one frame) and `q` with one row per time and one column per head
  /// coordinate. Throws std::invalid_argument on mismatched sizes.
  void AddCue(double start_s, const std::vector<double>& times_s, const Eigen::MatrixXd& q);

  /// The head's coordinates at time t (s).
  Eigen::VectorXd At(double t_s) const;

  /// The track sampled at `hz` from 0 to `duration_s` (frames k / hz, the last at or before
  /// duration_s), columns named by the head's coordinates.
  JointTrajectory Sample(double duration_s, double hz) const;

  const std::vector<PlacedFaceCue>& cues() const { return cues_; }
  const Eigen::VectorXd& neutral() const { return neutral_; }

 private:
  const RobotModel* head_;
  Eigen::VectorXd neutral_;
  std::vector<PlacedFaceCue> cues_;
};

}  // namespace rehearse::core
