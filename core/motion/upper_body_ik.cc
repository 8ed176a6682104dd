#include "core/motion/upper_body_ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <ceres/ceres.h>

#include "core/robot/kinematics.h"

namespace rehearse::core {
namespace {

// Rotation vector (axis · angle, |angle| ≤ π) of a unit quaternion.
Eigen::Vector3d RotationVector(Eigen::Quaterniond quat) {
  if (quat.w() < 0.0) quat.coeffs() = -quat.coeffs();
  const double sin_half = quat.vec().norm();
  if (sin_half < 1e-12) return 2.0 * quat.vec();
  const double angle = 2.0 * std::atan2(sin_half, quat.w());
  return (angle / sin_half) * quat.vec();
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Inverse left Jacobian of SO(3) at rotation vector phi: log(exp(δ)·exp(phi)) ≈ phi + J⁻¹ δ.
// Written with cot(θ/2) so that it stays finite up to θ = π.
Eigen::Matrix3d InverseLeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  const double coef =
      theta < 1e-3
          ? 1.0 / 12.0 + theta * theta / 720.0
          : 1.0 / (theta * theta) - std::cos(0.5 * theta) / (2.0 * theta * std::sin(0.5 * theta));
  return Eigen::Matrix3d::Identity() - 0.5 * S + coef * S * S;
}

// Forward kinematics at the solver's current point, shared by every residual block. Updated
// once per evaluation point by KinematicsCallback, read by the cost functions.
struct Kinematics {
  const RobotModel* model = nullptr;
  // Solved coordinate indices in q and their joints.
  std::vector<int> solved;
  std::vector<int> solved_joint;
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  // The full configuration; the solved coordinates are overwritten from `x`.
  Eigen::VectorXd q;
  // The parameter block Ceres optimises (one value per solved coordinate).
  std::vector<double> x;
  std::vector<Eigen::Isometry3d> X_world_link;
  // Per solved coordinate: joint axis and joint origin in the world frame.
  std::vector<Eigen::Vector3d> axis_world;
  std::vector<Eigen::Vector3d> p_world_joint;

  void Update() {
    for (size_t k = 0; k < solved.size(); ++k) q[solved[k]] = x[k];
    ForwardKinematics(*model, X_world_root, q, &X_world_link);
    for (size_t k = 0; k < solved.size(); ++k) {
      const Joint& joint = model->joint(solved_joint[k]);
      // The joint frame coincides with the child link frame up to the joint's own motion,
      // which leaves the axis (and, for a revolute joint, the origin) unchanged.
      const Eigen::Isometry3d& X_world_child = X_world_link[static_cast<size_t>(joint.child_link)];
      axis_world[k] = X_world_child.linear() * joint.axis;
      p_world_joint[k] = X_world_child.translation();
    }
  }

  // Derivative of a world point p rigidly attached below coordinate k.
  Eigen::Vector3d PointDerivative(size_t k, const Eigen::Vector3d& p_world) const {
    const JointType type = model->joint(solved_joint[k]).type;
    if (type == JointType::kPrismatic) return axis_world[k];
    return axis_world[k].cross(p_world - p_world_joint[k]);
  }

  // Derivative of a link's rotation vector (world frame) under coordinate k.
  Eigen::Vector3d AngularDerivative(size_t k) const {
    const JointType type = model->joint(solved_joint[k]).type;
    if (type == JointType::kPrismatic) return Eigen::Vector3d::Zero();
    return axis_world[k];
  }
};

class KinematicsCallback final : public ceres::EvaluationCallback {
 public:
  explicit KinematicsCallback(Kinematics* kinematics) : kinematics_(kinematics) {}

  void PrepareForEvaluation(bool /*evaluate_jacobians*/, bool new_evaluation_point) override {
    if (new_evaluation_point || !ready_) kinematics_->Update();
    ready_ = true;
  }

 private:
  Kinematics* kinematics_;
  bool ready_ = false;
};

// weight · (p_marker − p_target); Jacobian columns are zero for coordinates that do not move
// the marker's link.
class MarkerCost final : public ceres::CostFunction {
 public:
  MarkerCost(const Kinematics* kinematics, const std::vector<int>* ancestors, int link,
             const Eigen::Vector3d& p_link_marker, const Eigen::Vector3d& p_world_target,
             double weight)
      : kinematics_(kinematics),
        ancestors_(ancestors),
        link_(static_cast<size_t>(link)),
        p_link_marker_(p_link_marker),
        p_world_target_(p_world_target),
        weight_(weight) {
    set_num_residuals(3);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(kinematics->solved.size()));
  }

  // The parameters are those Kinematics was updated with by the evaluation callback.
  bool Evaluate(double const* const* /*parameters*/, double* residuals,
                double** jacobians) const override {
    const Eigen::Vector3d p_world = kinematics_->X_world_link[link_] * p_link_marker_;
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = weight_ * (p_world - p_world_target_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      const auto n = static_cast<Eigen::Index>(kinematics_->solved.size());
      Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], 3, n);
      J.setZero();
      for (const int k : *ancestors_) {
        J.col(k) = weight_ * kinematics_->PointDerivative(static_cast<size_t>(k), p_world);
      }
    }
    return true;
  }

 private:
  const Kinematics* kinematics_;
  const std::vector<int>* ancestors_;
  size_t link_;
  Eigen::Vector3d p_link_marker_;
  Eigen::Vector3d p_world_target_;
  double weight_;
};

// weight · log(R_world_link · R_world_targetᵀ) as a rotation vector in the world frame.
class OrientationCost final : public ceres::CostFunction {
 public:
  OrientationCost(const Kinematics* kinematics, const std::vector<int>* ancestors, int link,
                  const Eigen::Quaterniond& R_world_target, double weight)
      : kinematics_(kinematics),
        ancestors_(ancestors),
        link_(static_cast<size_t>(link)),
        R_target_world_(R_world_target.normalized().conjugate()),
        weight_(weight) {
    set_num_residuals(3);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(kinematics->solved.size()));
  }

  // The parameters are those Kinematics was updated with by the evaluation callback.
  bool Evaluate(double const* const* /*parameters*/, double* residuals,
                double** jacobians) const override {
    const Eigen::Quaterniond R_world_link(kinematics_->X_world_link[link_].linear());
    const Eigen::Vector3d error = RotationVector(R_world_link * R_target_world_);
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = weight_ * error;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      const auto n = static_cast<Eigen::Index>(kinematics_->solved.size());
      Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], 3, n);
      J.setZero();
      const Eigen::Matrix3d J_inv = weight_ * InverseLeftJacobian(error);
      for (const int k : *ancestors_) {
        J.col(k) = J_inv * kinematics_->AngularDerivative(static_cast<size_t>(k));
      }
    }
    return true;
  }

 private:
  const Kinematics* kinematics_;
  const std::vector<int>* ancestors_;
  size_t link_;
  Eigen::Quaterniond R_target_world_;
  double weight_;
};

// weight · (x − x_previous) over the solved coordinates.
class SmoothnessCost final : public ceres::CostFunction {
 public:
  SmoothnessCost(Eigen::VectorXd x_previous, double weight)
      : x_previous_(std::move(x_previous)), weight_(weight) {
    set_num_residuals(static_cast<int>(x_previous_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(x_previous_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Index n = x_previous_.size();
    Eigen::Map<Eigen::VectorXd>(residuals, n) =
        weight_ * (Eigen::Map<const Eigen::VectorXd>(parameters[0], n) - x_previous_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[0], n, n) = weight_ * Eigen::MatrixXd::Identity(n, n);
    }
    return true;
  }

 private:
  Eigen::VectorXd x_previous_;
  double weight_;
};

}  // namespace

std::vector<std::string> UpperBodyJoints() {
  return {"waist_yaw_joint",           "waist_pitch_joint",
          "waist_roll_joint",          "head_yaw_joint",
          "head_roll_joint",           "head_pitch_joint",
          "left_shoulder_pitch_joint", "left_shoulder_roll_joint",
          "left_shoulder_yaw_joint",   "left_elbow_pitch_joint",
          "left_wrist_yaw_joint",      "left_wrist_roll_joint",
          "left_wrist_pitch_joint",    "right_shoulder_pitch_joint",
          "right_shoulder_roll_joint", "right_shoulder_yaw_joint",
          "right_elbow_pitch_joint",   "right_wrist_yaw_joint",
          "right_wrist_roll_joint",    "right_wrist_pitch_joint"};
}

struct UpperBodyIk::Impl {
  Kinematics kinematics;
  // Per link: the solved coordinates (indices into `solved`) whose joint moves the link.
  std::vector<std::vector<int>> ancestors;
  // Limits of the solved coordinates.
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  // Solved coordinates whose range is a single value (held there; Ceres needs lower < upper).
  std::vector<int> pinned;
  ceres::HuberLoss huber;
  ceres::Solver::Options solver_options;

  explicit Impl(double huber_m) : huber(huber_m) {}
};

UpperBodyIk::UpperBodyIk(const RobotModel& model, IkOptions options)
    : model_(model), options_(std::move(options)) {
  if (options_.joints.empty()) options_.joints = UpperBodyJoints();
  if (!(options_.huber_m > 0.0) || !std::isfinite(options_.huber_m)) {
    throw std::invalid_argument("UpperBodyIk: huber_m must be a positive number of metres, found " +
                                std::to_string(options_.huber_m));
  }
  if (!(options_.smoothness_weight >= 0.0) || !std::isfinite(options_.smoothness_weight)) {
    throw std::invalid_argument("UpperBodyIk: smoothness_weight must be ≥ 0, found " +
                                std::to_string(options_.smoothness_weight));
  }
  if (options_.max_iterations < 1) {
    throw std::invalid_argument("UpperBodyIk: max_iterations must be ≥ 1, found " +
                                std::to_string(options_.max_iterations));
  }
  if (!(options_.function_tolerance >= 0.0)) {
    throw std::invalid_argument("UpperBodyIk: function_tolerance must be ≥ 0, found " +
                                std::to_string(options_.function_tolerance));
  }

  impl_ = std::make_unique<Impl>(options_.huber_m);
  Kinematics& kin = impl_->kinematics;
  kin.model = &model_;
  for (const std::string& name : options_.joints) {
    const int joint_index = model_.FindJoint(name);
    if (joint_index < 0) {
      throw std::invalid_argument("UpperBodyIk: unknown joint '" + name + "' (not in robot '" +
                                  model_.name() + "')");
    }
    const Joint& joint = model_.joint(joint_index);
    if (joint.q_index < 0) {
      throw std::invalid_argument("UpperBodyIk: joint '" + name +
                                  "' is fixed; it cannot be solved");
    }
    if (joint.mimic.has_value()) {
      throw std::invalid_argument("UpperBodyIk: joint '" + name +
                                  "' is a mimic joint; solve for its source joint instead");
    }
    if (std::find(solved_.begin(), solved_.end(), joint.q_index) != solved_.end()) {
      throw std::invalid_argument("UpperBodyIk: joint '" + name + "' is listed twice");
    }
    solved_.push_back(joint.q_index);
    kin.solved_joint.push_back(joint_index);
  }
  kin.solved = solved_;

  const size_t n = solved_.size();
  const Eigen::VectorXd lower = model_.lower_limits();
  const Eigen::VectorXd upper = model_.upper_limits();
  impl_->lower.resize(static_cast<Eigen::Index>(n));
  impl_->upper.resize(static_cast<Eigen::Index>(n));
  for (size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    impl_->lower[kk] = lower[solved_[k]];
    impl_->upper[kk] = upper[solved_[k]];
    if (impl_->lower[kk] == impl_->upper[kk]) impl_->pinned.push_back(static_cast<int>(k));
  }

  impl_->ancestors.resize(model_.links().size());
  for (size_t link = 0; link < model_.links().size(); ++link) {
    for (size_t k = 0; k < n; ++k) {
      const int child = model_.joint(kin.solved_joint[k]).child_link;
      if (model_.IsAncestor(child, static_cast<int>(link))) {
        impl_->ancestors[link].push_back(static_cast<int>(k));
      }
    }
  }

  kin.q = model_.default_positions();
  kin.x.assign(n, 0.0);
  kin.axis_world.assign(n, Eigen::Vector3d::Zero());
  kin.p_world_joint.assign(n, Eigen::Vector3d::Zero());
  kin.X_world_link.resize(model_.links().size());

  ceres::Solver::Options& so = impl_->solver_options;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.num_threads = 1;
  so.minimizer_progress_to_stdout = false;
  so.logging_type = ceres::SILENT;
}

UpperBodyIk::~UpperBodyIk() = default;

IkResult UpperBodyIk::Solve(const Eigen::Isometry3d& X_world_root,
                            const std::vector<MarkerTarget>& markers,
                            const std::vector<OrientationTarget>& orientations,
                            const Eigen::VectorXd& q_seed, const Eigen::VectorXd& q_previous,
                            const Eigen::VectorXd* max_step) const {
  const int nq = model_.num_positions();
  if (q_seed.size() != nq || q_previous.size() != nq) {
    throw std::invalid_argument("UpperBodyIk::Solve: q_seed and q_previous must have " +
                                std::to_string(nq) + " coordinates, found " +
                                std::to_string(q_seed.size()) + " and " +
                                std::to_string(q_previous.size()));
  }
  if (!q_seed.allFinite() || !q_previous.allFinite()) {
    throw std::invalid_argument("UpperBodyIk::Solve: q_seed or q_previous is not finite");
  }
  if (!X_world_root.matrix().allFinite()) {
    throw std::invalid_argument("UpperBodyIk::Solve: X_world_root is not finite");
  }
  const int num_markers = static_cast<int>(model_.markers().size());
  for (size_t i = 0; i < markers.size(); ++i) {
    const MarkerTarget& target = markers[i];
    if (target.marker < 0 || target.marker >= num_markers) {
      throw std::invalid_argument("UpperBodyIk::Solve: marker target " + std::to_string(i) +
                                  ": marker index " + std::to_string(target.marker) +
                                  " out of range [0, " + std::to_string(num_markers) + ")");
    }
    if (!target.p_world.allFinite() || !std::isfinite(target.weight) || target.weight < 0.0) {
      throw std::invalid_argument("UpperBodyIk::Solve: marker target " + std::to_string(i) + " ('" +
                                  model_.markers()[static_cast<size_t>(target.marker)].name +
                                  "'): position must be finite and weight finite and ≥ 0");
    }
  }
  const int num_links = static_cast<int>(model_.links().size());
  for (size_t i = 0; i < orientations.size(); ++i) {
    const OrientationTarget& target = orientations[i];
    if (target.link < 0 || target.link >= num_links) {
      throw std::invalid_argument("UpperBodyIk::Solve: orientation target " + std::to_string(i) +
                                  ": link index " + std::to_string(target.link) +
                                  " out of range [0, " + std::to_string(num_links) + ")");
    }
    const double norm = target.R_world.norm();
    if (!std::isfinite(norm) || norm < 1e-9 || !std::isfinite(target.weight) ||
        target.weight < 0.0) {
      throw std::invalid_argument("UpperBodyIk::Solve: orientation target " + std::to_string(i) +
                                  " ('" + model_.link(target.link).name +
                                  "'): quaternion must be finite and non-zero and weight finite "
                                  "and ≥ 0");
    }
  }

  if (max_step != nullptr &&
      (max_step->size() != nq || !(max_step->array() > 0.0).all() || !max_step->allFinite())) {
    throw std::invalid_argument("UpperBodyIk::Solve: max_step must have " + std::to_string(nq) +
                                " finite values > 0");
  }

  Impl& impl = *impl_;
  Kinematics& kin = impl.kinematics;
  const size_t n = solved_.size();
  kin.X_world_root = X_world_root;
  kin.q = q_seed;
  Eigen::VectorXd x_previous(static_cast<Eigen::Index>(n));
  Eigen::VectorXd lower = impl.lower;
  Eigen::VectorXd upper = impl.upper;
  for (size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    x_previous[kk] = q_previous[solved_[k]];
    if (max_step != nullptr && lower[kk] < upper[kk]) {
      // Within the limits and the step; a previous value outside the limits only narrows
      // toward the nearest limit, never to an empty range.
      const double step = (*max_step)[solved_[k]];
      const double centre = std::clamp(x_previous[kk], lower[kk], upper[kk]);
      lower[kk] = std::max(lower[kk], centre - step);
      upper[kk] = std::min(upper[kk], centre + step);
    }
    kin.x[k] = std::clamp(q_seed[solved_[k]], lower[kk], upper[kk]);
  }

  IkResult result;
  if (n > 0) {
    KinematicsCallback callback(&kin);
    ceres::Problem::Options problem_options;
    problem_options.evaluation_callback = &callback;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    double* x = kin.x.data();
    problem.AddParameterBlock(x, static_cast<int>(n));
    for (const MarkerTarget& target : markers) {
      const Marker& marker = model_.markers()[static_cast<size_t>(target.marker)];
      problem.AddResidualBlock(
          new MarkerCost(&kin, &impl.ancestors[static_cast<size_t>(marker.link)], marker.link,
                         marker.p_link_marker, target.p_world, target.weight),
          &impl.huber, x);
    }
    for (const OrientationTarget& target : orientations) {
      problem.AddResidualBlock(
          new OrientationCost(&kin, &impl.ancestors[static_cast<size_t>(target.link)], target.link,
                              target.R_world, target.weight),
          nullptr, x);
    }
    if (options_.smoothness_weight > 0.0) {
      problem.AddResidualBlock(new SmoothnessCost(x_previous, options_.smoothness_weight), nullptr,
                               x);
    }
    // Continuous joints (infinite limits) stay unbounded. A single-valued range cannot be a
    // Ceres bound (it needs lower < upper): such a coordinate is held at its value instead.
    for (size_t k = 0; k < n; ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      const auto index = static_cast<int>(k);
      if (impl.lower[kk] == impl.upper[kk]) continue;
      if (std::isfinite(lower[kk])) problem.SetParameterLowerBound(x, index, lower[kk]);
      if (std::isfinite(upper[kk])) problem.SetParameterUpperBound(x, index, upper[kk]);
    }
    if (!impl.pinned.empty()) {
      problem.SetManifold(x, new ceres::SubsetManifold(static_cast<int>(n), impl.pinned));
    }
    if (problem.NumResidualBlocks() > 0) {
      ceres::Solver::Summary summary;
      ceres::Solve(impl.solver_options, &problem, &summary);
      result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    }
  }

  kin.Update();
  result.q = kin.q;
  double sum_sq = 0.0;
  for (const MarkerTarget& target : markers) {
    const double error =
        (MarkerPosition(model_, kin.X_world_link, target.marker) - target.p_world).norm();
    sum_sq += error * error;
    result.max_error_m = std::max(result.max_error_m, error);
  }
  if (!markers.empty())
    result.rms_error_m = std::sqrt(sum_sq / static_cast<double>(markers.size()));
  return result;
}

}  // namespace rehearse::core
