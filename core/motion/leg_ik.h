#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot/robot_model.h"

namespace rehearse::core {

/// Result of one leg solve.
struct LegIkResult {
  /// Sole position error (m) and orientation error (rad) left after the solve.
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  /// Solver iterations taken.
  int iterations = 0;
};

/// Inverse kinematics of one leg of a floating-base robot: the revolute joints on the path from
/// the root link to the link of a foot marker (the sole centre; `left_foot` / `right_foot` on
/// humanoid58), solved so that the sole frame — origin at the marker, orientation of the foot
/// link — takes a pose given in the root frame. A damped Gauss–Newton (Levenberg–Marquardt)
/// solve on the chain's own forward kinematics with the geometric Jacobian, joint limits as
/// bounds (each step projected onto them), warm-started from the coordinates passed in. The
/// knee (named) never bends backwards past straight: its bound on the smaller side of its range
/// is 0, and a solve that stalls at a straight knee (the singular pose of standing) is tried
/// again from a bent knee. Holds no state between solves, so it is safe to share.
class LegIk {
 public:
  /// Throws std::runtime_error naming the marker or joint when the robot has no marker
  /// `foot_marker`, `knee_joint` is not a revolute joint on its chain, the chain holds a joint
  /// that is neither revolute nor fixed, or it has fewer than 6 revolute joints.
  LegIk(const RobotModel& model, const std::string& foot_marker, const std::string& knee_joint);

  /// Indices into q of the leg's coordinates, root side first.
  const std::vector<int>& q_indices() const { return q_indices_; }

  /// Pose of the sole frame in the root frame for configuration `q` (all coordinates of the
  /// robot; only the leg's are read).
  Eigen::Isometry3d SolePose(const Eigen::VectorXd& q) const;

  /// Moves the leg's coordinates of `*q` (warm start: their values on entry) so that the sole
  /// frame reaches `X_root_sole` (root frame); the other coordinates are untouched.
  LegIkResult Solve(const Eigen::Isometry3d& X_root_sole, Eigen::VectorXd* q) const;

 private:
  // One step of the chain: a fixed transform, then (for a revolute joint) a rotation.
  struct ChainJoint {
    Eigen::Isometry3d X_parent_joint;
    Eigen::Vector3d axis;
    int q_index = -1;
  };
  // Sole pose and, when `jacobian` is given, its 6 × n geometric Jacobian in the root frame
  // (rows: position, rotation), for the leg coordinates `q_leg`.
  Eigen::Isometry3d Evaluate(const Eigen::VectorXd& q_leg, Eigen::MatrixXd* jacobian) const;
  LegIkResult Run(const Eigen::Isometry3d& X_root_sole, Eigen::VectorXd* q_leg) const;

  std::vector<ChainJoint> chain_;
  std::vector<int> q_indices_;
  Eigen::Vector3d p_link_sole_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  // Position of the knee among the leg coordinates, and the sign of its flexion.
  int knee_ = -1;
  double knee_flexion_sign_ = 1.0;
};

}  // namespace rehearse::core
