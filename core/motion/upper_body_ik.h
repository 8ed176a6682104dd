#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot/robot_model.h"

namespace rehearse::core {

/// A point on the robot (one of RobotModel::markers()) that should sit at a world position.
struct MarkerTarget {
  /// Index into RobotModel::markers().
  int marker = -1;
  /// Target position in the world frame (m).
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  /// Residual weight (≥ 0); the residual is weight · (p_marker − p_world).
  double weight = 1.0;
};

/// A link whose orientation should match a world orientation (head, hands), when the input
/// motion gives one.
struct OrientationTarget {
  /// Index into RobotModel::links().
  int link = -1;
  /// Target orientation of the link frame in the world frame (normalised before use).
  Eigen::Quaterniond R_world = Eigen::Quaterniond::Identity();
  /// Residual weight (≥ 0) per radian of the rotation-vector error log(R_link · R_worldᵀ).
  double weight = 0.3;
};

/// Settings of the per-frame IK.
struct IkOptions {
  /// The coordinates solved for, by joint name; every other coordinate keeps its value in
  /// `q_seed`. Default: the 20 upper-body joints of humanoid58 (UpperBodyJoints()).
  std::vector<std::string> joints;
  /// Scale of the robust (Huber) loss on each (weighted) marker residual (m); > 0.
  double huber_m = 0.05;
  /// Weight of the pull toward q_previous, per radian (smoothness between frames); ≥ 0. It
  /// also settles coordinates the markers barely see (forearm twist without a hand orientation,
  /// head yaw without a head orientation); at 0 those are free and convergence from a distant
  /// seed degrades. On a first frame solved with q_previous = the default pose it costs a few
  /// millimetres of marker error (humanoid58, weight 0.05: 5–9 mm rms), gone after a few frames.
  double smoothness_weight = 0.05;
  /// Largest number of solver iterations (≥ 1) and the relative cost change that stops it.
  int max_iterations = 50;
  double function_tolerance = 1e-8;
};

/// The 20 upper-body joints of a GR1-named humanoid: waist 3, head 3, arms 2 × 7.
std::vector<std::string> UpperBodyJoints();

/// Result of one frame.
struct IkResult {
  /// The full configuration: solved coordinates replaced, the rest as in q_seed.
  Eigen::VectorXd q;
  /// Root-mean-square and largest marker position error after solving (m), unweighted, over
  /// the marker targets given (0 when none).
  double rms_error_m = 0.0;
  double max_error_m = 0.0;
  /// Solver iterations taken (successful and unsuccessful steps).
  int iterations = 0;
};

/// Inverse kinematics for one frame, solved with Ceres: marker position residuals under a
/// Huber loss, orientation residuals for the given links, a pull toward `q_previous`, and the
/// joints' position limits as bounds (the result never leaves them). The root link is held at
/// X_world_root. Warm-started from `q_seed` (typically the previous frame's result).
///
/// A solver is built once per robot and option set and reused for every frame; it is not
/// thread-safe (one per thread). Throws std::invalid_argument when a joint name in
/// options.joints is not a moving joint of the model, or a target names a missing marker/link.
/// Derivatives are analytic (joint axis × lever arm); forward kinematics runs once per solver
/// evaluation. Deterministic: the same inputs give bit-identical results.
class UpperBodyIk {
 public:
  /// Keeps a reference to `model`, which must outlive the solver. Empty options.joints means
  /// UpperBodyJoints(). Throws std::invalid_argument naming the joint when a name is not a
  /// non-fixed joint of the model or appears twice, and when an option is out of range.
  UpperBodyIk(const RobotModel& model, IkOptions options);
  ~UpperBodyIk();
  UpperBodyIk(const UpperBodyIk&) = delete;
  UpperBodyIk& operator=(const UpperBodyIk&) = delete;

  /// Solves one frame. `q_seed` (size num_positions()) is the starting point, clamped into the
  /// limits of the solved coordinates, and supplies every coordinate not solved for;
  /// `q_previous` (same size) is what the smoothness term pulls toward. Throws
  /// std::invalid_argument for a wrong vector size, a marker or link index out of range, or a
  /// non-finite target, weight or seed value. Prints nothing.
  ///
  /// `max_step` (optional, size num_positions(), every value > 0) narrows the bounds of each
  /// solved coordinate k to [q_previous[k] − max_step[k], q_previous[k] + max_step[k]] within
  /// its limits: with max_step = velocity limit · dt the result never moves a joint faster than
  /// its limit from q_previous (which must then be within the limits).
  IkResult Solve(const Eigen::Isometry3d& X_world_root, const std::vector<MarkerTarget>& markers,
                 const std::vector<OrientationTarget>& orientations, const Eigen::VectorXd& q_seed,
                 const Eigen::VectorXd& q_previous,
                 const Eigen::VectorXd* max_step = nullptr) const;

  /// Coordinates of q solved for, in order.
  const std::vector<int>& solved_coordinates() const { return solved_; }

 private:
  struct Impl;

  const RobotModel& model_;
  IkOptions options_;
  std::vector<int> solved_;
  /// Precomputed structure and reused buffers (Ceres stays out of this header).
  std::unique_ptr<Impl> impl_;
};

}  // namespace rehearse::core
