#include "core/face/servo_map.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>

#include "core/face/blendshapes.h"

namespace rehearse::core {
namespace {

/// Residuals A·w − b of one servo's row (linear, so the Jacobian is A).
class RowCost final : public ceres::CostFunction {
 public:
  RowCost(Eigen::MatrixXd a, Eigen::VectorXd b) : a_(std::move(a)), b_(std::move(b)) {
    set_num_residuals(static_cast<int>(a_.rows()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(a_.cols()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::VectorXd> w(parameters[0], a_.cols());
    Eigen::Map<Eigen::VectorXd>(residuals, a_.rows()) = a_ * w - b_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[0], a_.rows(), a_.cols()) = a_;
    }
    return true;
  }

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd b_;
};

/// A pose the fit uses: the face and, per servo, the normalised target.
struct FitPose {
  Eigen::VectorXd x;
  Eigen::VectorXd u;
  /// Which servos this pose speaks about (false: the row of that servo skips it).
  std::vector<bool> applies;
};

}  // namespace

Eigen::VectorXd ServoMap::ToPositions(const Eigen::VectorXd& u) const {
  return neutral + scale.cwiseProduct(u);
}

Eigen::VectorXd ServoMap::ToNormalised(const Eigen::VectorXd& positions) const {
  return (positions - neutral).cwiseQuotient(scale);
}

Eigen::VectorXd ServoMap::Reconstruct(const Eigen::VectorXd& positions) const {
  const Eigen::VectorXd u = ToNormalised(positions);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumFaceInputs);
  for (int j = 0; j < num_servos(); ++j) {
    if (u(j) >= 0.0) {
      x += u(j) * poses.col(j);
    } else if (u_other_end(j) < 0.0) {
      x += (u(j) / u_other_end(j)) * other_poses.col(j);
    }
  }
  for (int i = 0; i < kNumFaceInputs; ++i) {
    if (pose_count(i) > 1.0) x(i) /= pose_count(i);
    if (i < kNumBlendshapes) x(i) = std::clamp(x(i), 0.0, 1.0);
  }
  return x;
}

ServoMap FitServoMap(const ServoSpec& spec, const MotionTemplates& templates,
                     const ServoMapFitOptions& options) {
  const int n = spec.size();
  if (static_cast<int>(templates.templates.size()) != n) {
    throw std::invalid_argument("templates: expected one template per servo (" + std::to_string(n) +
                                "), found " + std::to_string(templates.templates.size()));
  }
  ServoMap map;
  map.neutral.resize(n);
  map.lower.resize(n);
  map.upper.resize(n);
  map.scale.resize(n);
  map.u_lower.resize(n);
  map.u_upper.resize(n);
  map.u_other_end = Eigen::VectorXd::Zero(n);
  map.poses = Eigen::MatrixXd::Zero(kNumFaceInputs, n);
  map.other_poses = Eigen::MatrixXd::Zero(kNumFaceInputs, n);
  map.pose_count = Eigen::VectorXd::Zero(kNumFaceInputs);
  map.symmetric_pairs = templates.symmetric_pairs;
  for (int j = 0; j < n; ++j) {
    const Servo& servo = spec.servos[static_cast<size_t>(j)];
    const MotionTemplate& t = templates.templates[static_cast<size_t>(j)];
    map.joints.push_back(servo.joint);
    map.neutral(j) = servo.neutral;
    map.lower(j) = servo.lower;
    map.upper(j) = servo.upper;
    map.scale(j) = (t.at_upper ? servo.upper : servo.lower) - servo.neutral;
    const double a = (servo.lower - servo.neutral) / map.scale(j);
    const double b = (servo.upper - servo.neutral) / map.scale(j);
    map.u_lower(j) = std::min(a, b);
    map.u_upper(j) = std::max(a, b);
    map.poses.col(j) = t.pose.x;
    if (t.opposite) {
      map.other_poses.col(j) = t.opposite->x;
      map.u_other_end(j) = map.u_lower(j);
    }
  }
  for (int i = 0; i < kNumFaceInputs; ++i) {
    for (int j = 0; j < n; ++j) {
      map.pose_count(i) += (map.poses(i, j) != 0.0) + (map.other_poses(i, j) != 0.0);
    }
  }

  // The poses: each template's ends, then the calibration pairs.
  std::vector<FitPose> fit_poses;
  std::vector<int> pose_servo;  // servo whose template the pose is, -1 for calibration
  for (int j = 0; j < n; ++j) {
    for (int end = 0; end < 2; ++end) {
      if (end == 1 && map.u_other_end(j) == 0.0) continue;
      FitPose pose;
      pose.x = end == 0 ? map.poses.col(j) : map.other_poses.col(j);
      pose.u = Eigen::VectorXd::Zero(n);
      pose.u(j) = end == 0 ? 1.0 : map.u_other_end(j);
      pose.applies.assign(static_cast<size_t>(n), true);
      // A pose says nothing about a servo whose own poses show some of the same inputs.
      for (int k = 0; k < n; ++k) {
        if (k == j) continue;
        const bool shares = ((pose.x.array() != 0.0) && ((map.poses.col(k).array() != 0.0) ||
                                                         (map.other_poses.col(k).array() != 0.0)))
                                .any();
        pose.applies[static_cast<size_t>(k)] = !shares;
      }
      fit_poses.push_back(std::move(pose));
      pose_servo.push_back(j);
    }
  }
  for (const CalibrationPair& pair : templates.calibration) {
    FitPose pose;
    pose.x = pair.x;
    pose.u = map.ToNormalised(pair.servo_positions);
    pose.applies.assign(static_cast<size_t>(n), true);
    fit_poses.push_back(std::move(pose));
    pose_servo.push_back(-1);
  }

  // Polarity: own template ends first, then the calibration pairs' direction.
  map.polarity = Eigen::MatrixXd::Ones(n, kNumFaceInputs);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd calibration_sign = Eigen::VectorXd::Zero(kNumFaceInputs);
    for (size_t p = 0; p < fit_poses.size(); ++p) {
      if (pose_servo[p] < 0) calibration_sign += fit_poses[p].u(j) * fit_poses[p].x;
    }
    for (int i = 0; i < kNumFaceInputs; ++i) {
      if (map.poses(i, j) != 0.0) {
        map.polarity(j, i) = map.poses(i, j) > 0.0 ? 1.0 : -1.0;
      } else if (map.other_poses(i, j) != 0.0) {
        map.polarity(j, i) = map.other_poses(i, j) > 0.0 ? -1.0 : 1.0;
      } else if (calibration_sign(i) < 0.0) {
        map.polarity(j, i) = -1.0;
      }
    }
  }

  map.weights = Eigen::MatrixXd::Zero(n, kNumFaceInputs);
  double sum_squares = 0.0;
  for (int j = 0; j < n; ++j) {
    std::vector<int> rows;
    for (size_t p = 0; p < fit_poses.size(); ++p) {
      if (fit_poses[p].applies[static_cast<size_t>(j)]) rows.push_back(static_cast<int>(p));
    }
    const int num_rows = static_cast<int>(rows.size());
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(num_rows + kNumFaceInputs, kNumFaceInputs);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(num_rows + kNumFaceInputs);
    for (int r = 0; r < num_rows; ++r) {
      const FitPose& pose = fit_poses[static_cast<size_t>(rows[static_cast<size_t>(r)])];
      a.row(r) = pose.x.transpose().cwiseProduct(map.polarity.row(j));
      b(r) = pose.u(j);
    }
    a.bottomRows(kNumFaceInputs).diagonal().setConstant(std::sqrt(options.ridge));
    Eigen::VectorXd w = Eigen::VectorXd::Zero(kNumFaceInputs);
    ceres::Problem problem;
    problem.AddResidualBlock(new RowCost(a, b), nullptr, w.data());
    for (int i = 0; i < kNumFaceInputs; ++i) problem.SetParameterLowerBound(w.data(), i, 0.0);
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_QR;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = 1e-16;
    solver_options.gradient_tolerance = 1e-16;
    solver_options.parameter_tolerance = 1e-14;
    solver_options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    map.fit.iterations += static_cast<int>(summary.iterations.size());
    w = w.cwiseMax(0.0);
    map.weights.row(j) = w.transpose();
    const Eigen::VectorXd residual = a.topRows(num_rows) * w - b.head(num_rows);
    sum_squares += residual.squaredNorm();
    map.fit.residuals += num_rows;
    if (num_rows > 0) map.fit.max_abs = std::max(map.fit.max_abs, residual.cwiseAbs().maxCoeff());
  }
  map.fit.rms = map.fit.residuals > 0 ? std::sqrt(sum_squares / map.fit.residuals) : 0.0;
  map.signed_weights = map.weights.cwiseProduct(map.polarity);
  return map;
}

}  // namespace rehearse::core
