#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// One joint value of a keyframe, with where it was written (for messages).
struct ClipJointValue {
  std::string joint;
  /// Position (rad, or m for a prismatic joint).
  double value = 0.0;
  /// "FILE:LINE: key 'keyframes[2].joints.NAME'" prefix of messages about this value.
  std::string location;
};

/// A keyframe: a time and the joints that take a new value there. A joint a keyframe leaves
/// out keeps the value it had at the keyframe before (the standing value before the first).
struct ClipKeyframe {
  double time_s = 0.0;
  std::vector<ClipJointValue> joints;
  std::string location;
};

/// A built-in gesture clip as authored (assets/motions/clips/NAME.yaml, format in the README
/// there): it starts and ends in the robot's standing pose (default_positions()) and passes
/// through its keyframes, each joint moving between consecutive keyframes along a quintic
/// minimum-jerk curve (zero velocity and acceleration at every keyframe).
struct Clip {
  /// The file's stem ("wave"); the name scenarios use.
  std::string name;
  std::string description;
  /// Name of the robot model the clip is written for (RobotModel::name()).
  std::string robot;
  double duration_s = 0.0;
  /// Authored keyframes, times strictly inside (0, duration_s) and increasing.
  std::vector<ClipKeyframe> keyframes;
  /// The file it was read from.
  std::string source;
};

/// Reads and checks a clip file: keys `description` (text), `robot` (name), `duration_s`
/// (> 0), `keyframes` (a non-empty list of {time_s, joints: {NAME: value}}); unknown keys,
/// wrong types, times outside (0, duration_s) or not increasing, duplicate joints are refused.
/// Throws std::runtime_error "FILE:LINE: key 'PATH': expected ..., found ...".
Clip LoadClip(const std::string& path);

/// Checks a clip against a robot: the robot name matches, every joint is a movable joint of
/// the model and every value lies within its position limits. Throws std::runtime_error
/// naming the file, line and key.
void CheckClip(const Clip& clip, const RobotModel& model);

/// A clip bound to a robot: its keyframes as full configurations (one value per coordinate of
/// q, standing values for joints the clip does not move), evaluated at any time.
class ClipCurve {
 public:
  /// Checks the clip against the model (CheckClip; throws like it).
  ClipCurve(const Clip& clip, const RobotModel& model);

  /// The configuration at `t_s` from the clip's start; the standing pose before 0 and after
  /// duration_s().
  Eigen::VectorXd Pose(double t_s) const;
  double duration_s() const { return times_s_.back(); }

 private:
  std::vector<double> times_s_;
  std::vector<Eigen::VectorXd> poses_;
};

/// Samples a clip at `fps` (> 0): frames at k / fps for k = 0 … ceil(duration_s · fps), every
/// coordinate of the model as a column (standing value for joints the clip does not move), no
/// base trajectory (the robot stands in place). `source` is the clip's file. Throws like
/// CheckClip, and std::invalid_argument on fps ≤ 0.
JointTrajectory SampleClip(const Clip& clip, const RobotModel& model, double fps);

/// The folder of built-in clips: assets/motions/clips.
std::string DefaultClipDir();

/// Every clip of a folder (its `*.yaml` files), loaded and checked at construction, looked up
/// by name.
class ClipLibrary {
 public:
  /// Loads every `*.yaml` in `dir`, sorted by name. Throws std::runtime_error on the first bad
  /// file, or when `dir` is not a folder.
  explicit ClipLibrary(const std::string& dir = DefaultClipDir());

  /// Clips sorted by name.
  const std::vector<Clip>& clips() const { return clips_; }
  /// The clip with this name, or nullptr.
  const Clip* Find(std::string_view name) const;
  /// The clip with this name; throws std::runtime_error "unknown clip 'x' (built-in clips:
  /// ...)" otherwise.
  const Clip& Get(std::string_view name) const;
  /// Names, comma-separated, for messages.
  std::string NameList() const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<Clip> clips_;
};

}  // namespace rehearse::core
