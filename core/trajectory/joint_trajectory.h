#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/robot/robot_model.h"

namespace rehearse::core {

/// Pose of the floating base (the model's root link) in the world frame.
struct BasePose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Eigen::Isometry3d ToIsometry() const;
};

/// A motion as it comes from a file: frame times, the joints it names and a T×N matrix of
/// positions (rad or m), plus an optional base trajectory. It knows nothing of a robot until
/// it is bound to one with BindTrajectory.
struct JointTrajectory {
  /// Frame times (s), strictly increasing.
  std::vector<double> times_s;
  /// Joint names, one per column of `positions`.
  std::vector<std::string> joint_names;
  /// positions(frame, column).
  Eigen::MatrixXd positions;
  /// Base pose per frame, when the file gives one (columns base_x … base_qz).
  std::optional<std::vector<BasePose>> base_poses;
  /// Where the motion came from (file path), for messages.
  std::string source;
  /// Where each joint column is declared in `source`, for messages that point at a column:
  /// "motion.csv:1:3" (line:column of the header cell) or "motion.json: joints[2]". Filled by
  /// the readers; empty for a trajectory built in code (messages then say `joint_names[j]`).
  std::vector<std::string> joint_locations;

  int num_frames() const { return static_cast<int>(times_s.size()); }
  int num_joints() const { return static_cast<int>(joint_names.size()); }
  /// Duration from first to last frame (s); 0 for a single frame.
  double duration_s() const;
};

/// Reads a CSV motion: header `time,<joint>,<joint>,...[,base_x,base_y,base_z,base_qw,base_qx,
/// base_qy,base_qz]` (base columns all or none, anywhere in the header), one row per frame.
/// Time in s, positions in rad or m, base position in m. Spaces around cells, CRLF line endings,
/// a UTF-8 byte-order mark, blank lines and lines starting with `#` are accepted. A base
/// quaternion is normalised unless it is already unit length (to 1e-12), so written files
/// read back bit for bit.
/// Throws std::runtime_error "FILE:LINE:COLUMN: message" (COLUMN is the 1-based cell) on: an
/// unreadable file ("FILE: cannot open: reason"), no header or no frames, first column not
/// `time`, empty or duplicate column names, ragged rows, non-numeric cells, NaN/Inf,
/// non-increasing time, partial base columns, a zero-norm base quaternion.
JointTrajectory ReadTrajectoryCsv(const std::string& path);

/// Reads a JSON motion: {"times": [..], "joints": [names..], "positions": [[..], ..],
/// "base": [[x,y,z,qw,qx,qy,qz], ..] (optional)}. Same checks as the CSV reader, plus: any other
/// key is refused (a misspelt "base" would otherwise be dropped silently), and joint names must
/// be writable as CSV (not empty, not `time` or `base_*`, no comma, line break or surrounding
/// space). Messages name the file and the key (e.g. `positions[3][7]`); a syntax error names
/// its byte offset.
JointTrajectory ReadTrajectoryJson(const std::string& path);

/// Picks the reader by extension (.csv or .json); throws on any other extension.
JointTrajectory ReadTrajectory(const std::string& path);

/// Writes CSV / JSON in the formats above, numbers with full round-trip precision (shortest
/// form that reads back to the same double). The file is written to `PATH.tmp.<pid>` beside
/// it, flushed and renamed, so a reader never sees half a file. Throws std::runtime_error
/// naming the path when the file cannot be written (the temporary is removed) or when the
/// trajectory could not be read back: inconsistent sizes, a name the readers refuse,
/// non-finite values, non-increasing times, a zero-norm base quaternion.
void WriteTrajectoryCsv(const JointTrajectory& trajectory, const std::string& path);
void WriteTrajectoryJson(const JointTrajectory& trajectory, const std::string& path);

/// How BindTrajectory treats names that do not match the model.
struct BindOptions {
  /// Drop columns naming joints the model does not have (reported) instead of refusing.
  bool ignore_unknown_joints = false;
  /// Refuse a motion that leaves any non-fixed, non-mimic joint out, instead of holding the
  /// missing ones at their default position.
  bool require_all_joints = false;
};

/// A motion bound to a robot: one column per coordinate of the model's q.
struct BoundTrajectory {
  std::vector<double> times_s;
  /// q per frame: q(frame, k) for coordinate k of the model.
  Eigen::MatrixXd q;
  std::optional<std::vector<BasePose>> base_poses;
  /// Coordinates the file did not give (held at their default position).
  std::vector<std::string> missing_joints;
  /// Columns dropped because the model has no such joint (ignore_unknown_joints).
  std::vector<std::string> ignored_joints;
  std::string source;

  int num_frames() const { return static_cast<int>(times_s.size()); }
};

/// Maps a trajectory's columns onto the model's coordinates. Fixed joints named in the file
/// are refused like unknown ones (and dropped like them with ignore_unknown_joints); mimic
/// coordinates missing from the file follow their source (RobotModel::EnforceMimic) and are not
/// reported missing; mimic coordinates the file gives keep the file's values. Other missing
/// coordinates are held at RobotModel::default_positions().
/// Throws std::runtime_error "SOURCE:1:COLUMN: unknown joint 'x' (robot 'humanoid58' has no such
/// joint; ...)" (JSON: "SOURCE: joints[i]: ...") / "SOURCE: missing joints: a, b
/// (--require-all-joints ...)"; std::invalid_argument when the trajectory's sizes disagree.
BoundTrajectory BindTrajectory(const JointTrajectory& trajectory, const RobotModel& model,
                               const BindOptions& options = {});

}  // namespace rehearse::core
