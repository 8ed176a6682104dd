#include "core/motion/leg_ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace rehearse::core {
namespace {

// Metres of residual per radian of sole orientation error: the rotation rows weigh about as
// much as the position rows over a foot's length.
constexpr double kRotationWeight_m = 0.2;
constexpr int kMaxIterations = 40;
constexpr double kTolerance = 1e-7;
// A stalled solve is tried again from the knee bent this far (rad).
constexpr double kBentKnee_rad = 0.4;

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

}  // namespace

LegIk::LegIk(const RobotModel& model, const std::string& foot_marker,
             const std::string& knee_joint) {
  const int marker = model.FindMarker(foot_marker);
  if (marker < 0) {
    throw std::runtime_error("gait: robot '" + model.name() + "' has no foot marker '" +
                             foot_marker + "'");
  }
  p_link_sole_ = model.markers()[static_cast<size_t>(marker)].p_link_marker;
  std::vector<int> joints;
  for (int link = model.markers()[static_cast<size_t>(marker)].link; link > 0;) {
    const int joint = link - 1;
    joints.push_back(joint);
    link = model.joint(joint).parent_link;
  }
  std::reverse(joints.begin(), joints.end());
  std::vector<double> lower;
  std::vector<double> upper;
  for (int j : joints) {
    const Joint& joint = model.joint(j);
    if (joint.type != JointType::kRevolute && joint.type != JointType::kFixed) {
      throw std::runtime_error("gait: joint '" + joint.name + "' on the leg of '" + foot_marker +
                               "' is neither revolute nor fixed");
    }
    ChainJoint step{joint.X_parent_joint, joint.axis,
                    joint.type == JointType::kRevolute ? joint.q_index : -1};
    chain_.push_back(step);
    if (step.q_index < 0) continue;
    if (joint.name == knee_joint) knee_ = static_cast<int>(q_indices_.size());
    q_indices_.push_back(step.q_index);
    lower.push_back(joint.lower);
    upper.push_back(joint.upper);
  }
  if (q_indices_.size() < 6) {
    throw std::runtime_error("gait: the leg of foot marker '" + foot_marker + "' has " +
                             std::to_string(q_indices_.size()) +
                             " revolute joints from the root; expected at least 6");
  }
  if (knee_ < 0) {
    throw std::runtime_error("gait: knee '" + knee_joint + "' is not a revolute joint on the leg " +
                             "of foot marker '" + foot_marker + "'");
  }
  lower_ = Eigen::Map<const Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
  upper_ = Eigen::Map<const Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
  // Flexion is the larger side of the knee's range; the other side stops at straight.
  knee_flexion_sign_ = upper_[knee_] >= -lower_[knee_] ? 1.0 : -1.0;
  if (knee_flexion_sign_ > 0) {
    lower_[knee_] = std::min(std::max(lower_[knee_], 0.0), upper_[knee_]);
  } else {
    upper_[knee_] = std::max(std::min(upper_[knee_], 0.0), lower_[knee_]);
  }
}

Eigen::Isometry3d LegIk::Evaluate(const Eigen::VectorXd& q_leg, Eigen::MatrixXd* jacobian) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Matrix3Xd axes(3, q_leg.size());
  Eigen::Matrix3Xd origins(3, q_leg.size());
  Eigen::Index k = 0;
  for (const ChainJoint& step : chain_) {
    X = X * step.X_parent_joint;
    if (step.q_index < 0) continue;
    axes.col(k) = X.linear() * step.axis;
    origins.col(k) = X.translation();
    X.rotate(Eigen::AngleAxisd(q_leg[k], step.axis));
    ++k;
  }
  X.translation() = X * p_link_sole_;
  if (jacobian != nullptr) {
    jacobian->resize(6, q_leg.size());
    for (Eigen::Index c = 0; c < q_leg.size(); ++c) {
      jacobian->block<3, 1>(0, c) = axes.col(c).cross(X.translation() - origins.col(c));
      jacobian->block<3, 1>(3, c) = kRotationWeight_m * axes.col(c);
    }
  }
  return X;
}

Eigen::Isometry3d LegIk::SolePose(const Eigen::VectorXd& q) const {
  Eigen::VectorXd q_leg(static_cast<Eigen::Index>(q_indices_.size()));
  for (size_t i = 0; i < q_indices_.size(); ++i) {
    q_leg[static_cast<Eigen::Index>(i)] = q[q_indices_[i]];
  }
  return Evaluate(q_leg, nullptr);
}

LegIkResult LegIk::Run(const Eigen::Isometry3d& X_root_sole, Eigen::VectorXd* q_leg) const {
  auto residual = [&](const Eigen::Isometry3d& X) {
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = X_root_sole.translation() - X.translation();
    e.tail<3>() = kRotationWeight_m * RotationVector(X_root_sole.linear() * X.linear().transpose());
    return e;
  };
  Eigen::MatrixXd J;
  Eigen::Isometry3d X = Evaluate(*q_leg, &J);
  Eigen::Matrix<double, 6, 1> e = residual(X);
  double cost = e.squaredNorm();
  double lambda = 1e-4;
  LegIkResult result;
  const Eigen::Index n = q_leg->size();
  for (; result.iterations < kMaxIterations && std::sqrt(cost) > kTolerance; ++result.iterations) {
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd Jte = J.transpose() * e;
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal().array() += lambda * (1.0 + JtJ.diagonal().array());
      const Eigen::VectorXd step = A.ldlt().solve(Jte);
      const Eigen::VectorXd candidate = (*q_leg + step).cwiseMax(lower_).cwiseMin(upper_);
      Eigen::MatrixXd J_candidate;
      const Eigen::Isometry3d X_candidate = Evaluate(candidate, &J_candidate);
      const Eigen::Matrix<double, 6, 1> e_candidate = residual(X_candidate);
      if (e_candidate.squaredNorm() < cost) {
        *q_leg = candidate;
        J = J_candidate;
        e = e_candidate;
        cost = e.squaredNorm();
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || n == 0) break;
  }
  result.position_error_m = e.head<3>().norm();
  result.orientation_error_rad = e.tail<3>().norm() / kRotationWeight_m;
  return result;
}

LegIkResult LegIk::Solve(const Eigen::Isometry3d& X_root_sole, Eigen::VectorXd* q) const {
  Eigen::VectorXd q_leg(static_cast<Eigen::Index>(q_indices_.size()));
  for (size_t i = 0; i < q_indices_.size(); ++i) {
    q_leg[static_cast<Eigen::Index>(i)] = (*q)[q_indices_[i]];
  }
  q_leg = q_leg.cwiseMax(lower_).cwiseMin(upper_);
  LegIkResult result = Run(X_root_sole, &q_leg);
  if (result.position_error_m > 1e-5) {
    // A straight knee has no Jacobian along the leg: start again from a bent knee.
    Eigen::VectorXd bent = q_leg;
    bent[knee_] = std::clamp(knee_flexion_sign_ * kBentKnee_rad, lower_[knee_], upper_[knee_]);
    const LegIkResult again = Run(X_root_sole, &bent);
    if (again.position_error_m + kRotationWeight_m * again.orientation_error_rad <
        result.position_error_m + kRotationWeight_m * result.orientation_error_rad) {
      q_leg = bent;
      result = again;
    }
  }
  for (size_t i = 0; i < q_indices_.size(); ++i) {
    (*q)[q_indices_[i]] = q_leg[static_cast<Eigen::Index>(i)];
  }
  return result;
}

}  // namespace rehearse::core
