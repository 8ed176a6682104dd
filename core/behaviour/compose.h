#pragma once

#include <string>
#include <vector>

#include "core/behaviour/clip.h"
#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// A built-in clip placed on a time line.
struct ClipPlacement {
  /// Clip name in the library.
  std::string clip;
  /// When the clip starts (s, ≥ 0).
  double start_s = 0.0;
  /// Where the placement was written, for messages ("scenario.yaml:12: key 'turns[0]...'");
  /// empty for placements built in code.
  std::string location;
};

/// Composes placed clips into one trajectory sampled at `fps`: frames at k / fps from 0 to at
/// least the last clip's end and `min_duration_s`. Where no clip plays the robot holds its
/// standing pose; where two clips overlap (the later starts before the earlier ends) the pose
/// cross-fades from the earlier to the later along a minimum-jerk weight over the overlap (both
/// clips start and end standing, so the result stays smooth). Every coordinate of the model is
/// a column; no base trajectory. Throws std::runtime_error (naming the placement) on an
/// unknown clip, a negative start, or a time where three clips would play at once.
JointTrajectory ComposeClips(const std::vector<ClipPlacement>& placements,
                             const ClipLibrary& library, const RobotModel& model, double fps,
                             double min_duration_s = 0.0);

/// Checks placements without sampling them: every clip known, every start a time ≥ 0, never
/// three clips at once. Throws std::runtime_error naming the placement.
void CheckClipPlacements(const std::vector<ClipPlacement>& placements, const ClipLibrary& library);

/// End time (s) of the last placed clip (0 for none). Throws like ComposeClips on an unknown
/// clip.
double ComposedDuration(const std::vector<ClipPlacement>& placements, const ClipLibrary& library);

}  // namespace rehearse::core
