#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/face/motion_templates.h"
#include "core/face/servo_spec.h"

namespace rehearse::core {

/// How well the fitted weights reproduce the poses they were fitted to.
struct ServoMapFit {
  /// Poses (rows of the fit, over all servos) and the root mean square and largest residual,
  /// in normalised servo units (1 = from neutral to the template's end).
  int residuals = 0;
  double rms = 0.0;
  double max_abs = 0.0;
  /// Ceres iterations summed over the 25 rows.
  int iterations = 0;
};

/// The linear map from a face input vector x (kNumFaceInputs) to servo positions, in the
/// normalised servo coordinate u_j = (s_j − neutral_j) / (end_j − neutral_j), where end_j is the
/// range end its template shows: u = 0 at neutral, 1 at the template's end, negative toward the
/// other end. The target of servo j for a face x is (signed_weights · x)_j.
struct ServoMap {
  /// Servo joints in id order, and their neutral, lower and upper positions (joint units).
  std::vector<std::string> joints;
  Eigen::VectorXd neutral;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  /// end_j − neutral_j (joint units per normalised unit; negative when the template end is
  /// the lower one).
  Eigen::VectorXd scale;
  /// Normalised bounds: u_lower ≤ u ≤ u_upper.
  Eigen::VectorXd u_lower;
  Eigen::VectorXd u_upper;
  /// The fitted weight matrix W (N × kNumFaceInputs), every entry ≥ 0.
  Eigen::MatrixXd weights;
  /// The direction each input pushes each servo (±1): +1 toward the template's end, −1 toward
  /// the other end, as the templates and calibration pairs say (+1 where they say nothing).
  Eigen::MatrixXd polarity;
  /// weights ⊙ polarity, the matrix the solver applies.
  Eigen::MatrixXd signed_weights;
  /// Template poses (kNumFaceInputs × N): column j is what servo j shows at its template end
  /// (u = 1) and, in other_poses, at its other end (u = u_other_end_j; zero without one).
  Eigen::MatrixXd poses;
  Eigen::MatrixXd other_poses;
  Eigen::VectorXd u_other_end;
  /// For each input, how many template poses show it (a shared blendshape is reconstructed as
  /// the mean of what its poses show).
  Eigen::VectorXd pose_count;
  /// Mirrored servo pairs (ids).
  std::vector<std::pair<int, int>> symmetric_pairs;
  ServoMapFit fit;

  int num_servos() const { return static_cast<int>(joints.size()); }
  /// Servo positions (joint units) for normalised coordinates, and back.
  Eigen::VectorXd ToPositions(const Eigen::VectorXd& u) const;
  Eigen::VectorXd ToNormalised(const Eigen::VectorXd& positions) const;
  /// The face the servos show, from the templates: servo j at u_j shows u_j · poses(:, j)
  /// (or the other end's pose, scaled, for u_j < 0); a blendshape several poses show is their
  /// mean; blendshapes are clamped into [0, 1]. `positions` in joint units.
  Eigen::VectorXd Reconstruct(const Eigen::VectorXd& positions) const;
};

/// Options of the weight fit.
struct ServoMapFitOptions {
  /// Ridge weight on every w_ij: picks the smallest weights where the poses leave a choice
  /// (blendshapes no pose shows get weight 0).
  double ridge = 1e-8;
  int max_iterations = 100;
};

/// Fits W (N × kNumFaceInputs) with Ceres, one row per servo:
///   min_w Σ_p (u_pj − Σ_i σ_ij w_ij x_pi)² + ridge Σ_i w_ij²,  w_ij ≥ 0,
/// over the poses p that speak about servo j: its own template poses (u = 1 and u_other_end),
/// the other servos' poses that share no input with servo j's poses (u = 0: the template moves
/// only its own servo), and every calibration pair. σ_ij is the polarity (see ServoMap). Throws
/// std::invalid_argument when the templates do not cover the spec's servos.
ServoMap FitServoMap(const ServoSpec& spec, const MotionTemplates& templates,
                     const ServoMapFitOptions& options = {});

}  // namespace rehearse::core
