#include "sim/contact_stable_pd.h"

#include <cassert>
#include <cmath>

#include <Eigen/Geometry>

namespace rehearse::sim {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Motion subspace of a body's joint as a spatial velocity [ω; v at p_ref].
Vector6d MotionSubspace(const TreeBody& body, const Eigen::Vector3d& p_ref) {
  Vector6d S;
  if (body.prismatic) {
    S << Eigen::Vector3d::Zero(), body.axis_world;
  } else {
    S << body.axis_world, (body.p_world_joint - p_ref).cross(body.axis_world);
  }
  return S;
}

}  // namespace

void ContactStablePd::ComputeDynamics(const std::vector<TreeBody>& bodies, int num_coordinates,
                                      const Eigen::Vector3d& p_world_ref,
                                      const Eigen::Vector3d& gravity_world) {
  const auto num_bodies = bodies.size();
  n_ = num_coordinates;
  p_ref_ = p_world_ref;
  const int size = 6 + n_;
  M_.setZero(size, size);
  h_.setZero(size);
  composite_mass_.assign(num_bodies, 0.0);
  composite_moment_.assign(num_bodies, Eigen::Vector3d::Zero());
  composite_inertia_.assign(num_bodies, Eigen::Matrix3d::Zero());
  for (size_t b = 0; b < num_bodies; ++b) {
    const TreeBody& body = bodies[b];
    const Eigen::Vector3d r = body.p_world_com - p_world_ref;
    composite_mass_[b] = body.mass_kg;
    composite_moment_[b] = body.mass_kg * r;
    composite_inertia_[b] =
        body.I_world_com +
        body.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  // Composite rigid bodies, children into parents (parents precede children).
  for (size_t b = num_bodies; b-- > 1;) {
    const auto parent = static_cast<size_t>(bodies[b].parent);
    composite_mass_[parent] += composite_mass_[b];
    composite_moment_[parent] += composite_moment_[b];
    composite_inertia_[parent] += composite_inertia_[b];
  }
  // All spatial quantities share one frame and point, so M_ij = S_jᵀ (I_i^c S_i) for every
  // ancestor j of i, and the base columns are I_i^c S_i itself.
  subspaces_.resize(num_bodies);
  for (size_t b = 1; b < num_bodies; ++b) {
    if (bodies[b].coordinate >= 0) subspaces_[b] = MotionSubspace(bodies[b], p_world_ref);
  }
  for (size_t b = 1; b < num_bodies; ++b) {
    const TreeBody& body = bodies[b];
    if (body.coordinate < 0) continue;
    const Vector6d& S = subspaces_[b];
    const double m = composite_mass_[b];
    const Eigen::Vector3d& c = composite_moment_[b];
    Vector6d F;
    F.head<3>() = composite_inertia_[b] * S.head<3>() + c.cross(S.tail<3>());
    F.tail<3>() = m * S.tail<3>() - c.cross(S.head<3>());
    const int i = 6 + body.coordinate;
    M_(i, i) = S.dot(F);
    for (int a = body.parent; a > 0; a = bodies[static_cast<size_t>(a)].parent) {
      const TreeBody& ancestor = bodies[static_cast<size_t>(a)];
      if (ancestor.coordinate < 0) continue;
      const int j = 6 + ancestor.coordinate;
      M_(j, i) = subspaces_[static_cast<size_t>(a)].dot(F);
      M_(i, j) = M_(j, i);
    }
    M_.block<6, 1>(0, i) = F;
    M_.block<1, 6>(i, 0) = F.transpose();
    // Gravity on the subtree: force m g, moment c × g about p_ref.
    Vector6d W;
    W << c.cross(gravity_world), m * gravity_world;
    h_[i] = -S.dot(W);
  }
  const double m = composite_mass_[0];
  const Eigen::Vector3d& c = composite_moment_[0];
  Eigen::Matrix3d C;
  C << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  M_.block<3, 3>(0, 0) = composite_inertia_[0];
  M_.block<3, 3>(0, 3) = C;
  M_.block<3, 3>(3, 0) = C.transpose();
  M_.block<3, 3>(3, 3) = m * Eigen::Matrix3d::Identity();
  h_.head<3>() = -c.cross(gravity_world);
  h_.segment<3>(3) = -m * gravity_world;
}

void ContactStablePd::BodyJacobian(const std::vector<TreeBody>& bodies, int body,
                                   [[maybe_unused]] int num_coordinates,
                                   const Eigen::Vector3d& p_world_ref,
                                   Eigen::Ref<Eigen::MatrixXd> J) {
  assert(J.rows() == 6 && J.cols() == 6 + num_coordinates);
  J.setZero();
  J.leftCols<6>().setIdentity();
  for (int b = body; b > 0; b = bodies[static_cast<size_t>(b)].parent) {
    const TreeBody& link = bodies[static_cast<size_t>(b)];
    if (link.coordinate >= 0) J.col(6 + link.coordinate) = MotionSubspace(link, p_world_ref);
  }
}

const Eigen::VectorXd& ContactStablePd::Torques(
    const std::vector<TreeBody>& bodies, const std::vector<int>& supports,
    const Eigen::VectorXd& kp, const Eigen::VectorXd& kd, const Eigen::VectorXd& q_error,
    const Eigen::VectorXd& v, const Eigen::VectorXd& v_ref, const Eigen::VectorXd& tau_ff,
    const Eigen::Matrix<double, 6, 1>& base_velocity, double dt_s) {
  assert(kp.size() == n_ && kd.size() == n_ && q_error.size() == n_ && v.size() == n_ &&
         v_ref.size() == n_ && tau_ff.size() == n_);
  const int size = 6 + n_;
  // τ = τ₀ + τ_ff − D q̈ with D = dt kd + dt² kp: D moves to the left-hand side.
  A_ = M_;
  b_ = -h_;
  tau_.resize(n_);
  for (int k = 0; k < n_; ++k) {
    const double tau0 = kp[k] * (q_error[k] - dt_s * v[k]) + kd[k] * (v_ref[k] - v[k]);
    tau_[k] = tau0 + tau_ff[k];
    A_(6 + k, 6 + k) += dt_s * kd[k] + dt_s * dt_s * kp[k];
    b_[6 + k] += tau_[k];
  }
  llt_.compute(A_);
  qdd_ = llt_.solve(b_);
  f_.resize(0);
  if (!supports.empty()) {
    // Schur complement on the support constraints J q̈ = r with r = −J q̇ / dt:
    // (J A⁻¹ Jᵀ) λ = r − J A⁻¹ b, lightly regularised because two straight legs make J
    // rank-deficient.
    const auto rows = static_cast<Eigen::Index>(6 * supports.size());
    J_.resize(rows, size);
    for (size_t s = 0; s < supports.size(); ++s) {
      BodyJacobian(bodies, supports[s], n_, p_ref_,
                   J_.middleRows(static_cast<Eigen::Index>(6 * s), 6));
    }
    Y_ = llt_.solve(J_.transpose());
    S_.noalias() = J_ * Y_;
    const double epsilon = 1e-10 * S_.trace() / static_cast<double>(rows);
    S_.diagonal().array() += epsilon;
    ldlt_.compute(S_);
    velocity_.resize(size);
    velocity_.head<6>() = base_velocity;
    velocity_.tail(n_) = v;
    rhs_.noalias() = J_ * velocity_;
    rhs_ *= -1.0 / dt_s;
    rhs_.noalias() -= J_ * qdd_;
    f_ = ldlt_.solve(rhs_);
    qdd_.noalias() += Y_ * f_;
  }
  for (int k = 0; k < n_; ++k) {
    tau_[k] -= (dt_s * kd[k] + dt_s * dt_s * kp[k]) * qdd_[6 + k];
  }
  return tau_;
}

void ContactStablePd::FillSupportJacobians(const std::vector<TreeBody>& bodies,
                                           const std::vector<int>& supports,
                                           const Eigen::VectorXd& v,
                                           const Eigen::Matrix<double, 6, 1>& base_velocity) {
  const int size = 6 + n_;
  const auto rows = static_cast<Eigen::Index>(6 * supports.size());
  J_.resize(rows, size);
  for (size_t s = 0; s < supports.size(); ++s) {
    BodyJacobian(bodies, supports[s], n_, p_ref_,
                 J_.middleRows(static_cast<Eigen::Index>(6 * s), 6));
  }
  velocity_.resize(size);
  velocity_.head<6>() = base_velocity;
  velocity_.tail(n_) = v;
}

void ContactStablePd::Solve(const std::vector<int>& supports,
                            const Eigen::VectorXd* support_velocity, double dt_s) {
  A_ = M_;
  b_ = -h_;
  for (int k = 0; k < n_; ++k) {
    if (fixed_[k]) {
      b_[6 + k] += tau_[k];
    } else {
      A_(6 + k, 6 + k) += damping_[k];
      b_[6 + k] += tau_pd_[k];
    }
  }
  llt_.compute(A_);
  qdd_ = llt_.solve(b_);
  f_.resize(0);
  if (!supports.empty()) {
    // As in Torques, with the supports ending the step at support_velocity:
    // J (q̇ + dt q̈) = w.
    const auto rows = static_cast<Eigen::Index>(6 * supports.size());
    Y_ = llt_.solve(J_.transpose());
    S_.noalias() = J_ * Y_;
    const double epsilon = 1e-10 * S_.trace() / static_cast<double>(rows);
    S_.diagonal().array() += epsilon;
    ldlt_.compute(S_);
    rhs_.noalias() = J_ * velocity_;
    if (support_velocity != nullptr) rhs_ -= *support_velocity;
    rhs_ *= -1.0 / dt_s;
    rhs_.noalias() -= J_ * qdd_;
    f_ = ldlt_.solve(rhs_);
    qdd_.noalias() += Y_ * f_;
  }
  for (int k = 0; k < n_; ++k) {
    if (!fixed_[k]) tau_[k] = tau_pd_[k] - damping_[k] * qdd_[6 + k];
  }
}

const Eigen::VectorXd& ContactStablePd::ClampedTorques(
    const std::vector<TreeBody>& bodies, const std::vector<int>& supports,
    const Eigen::VectorXd& kp, const Eigen::VectorXd& kd, const Eigen::VectorXd& q_error,
    const Eigen::VectorXd& v, const Eigen::VectorXd& v_ref, const Eigen::VectorXd& tau_ff,
    const Eigen::Matrix<double, 6, 1>& base_velocity, double dt_s,
    const Eigen::VectorXd& effort_limit, const Eigen::VectorXd* support_velocity) {
  assert(kp.size() == n_ && kd.size() == n_ && q_error.size() == n_ && v.size() == n_ &&
         v_ref.size() == n_ && tau_ff.size() == n_ && effort_limit.size() == n_);
  assert(support_velocity == nullptr ||
         support_velocity->size() == static_cast<Eigen::Index>(6 * supports.size()));
  tau_pd_.resize(n_);
  damping_.resize(n_);
  tau_.resize(n_);
  fixed_.setConstant(n_, false);
  for (int k = 0; k < n_; ++k) {
    tau_pd_[k] = kp[k] * (q_error[k] - dt_s * v[k]) + kd[k] * (v_ref[k] - v[k]) + tau_ff[k];
    damping_[k] = dt_s * kd[k] + dt_s * dt_s * kp[k];
  }
  if (!supports.empty()) FillSupportJacobians(bodies, supports, v, base_velocity);
  consistent_ = false;
  for (int pass = 0; pass < kMaxClampPasses; ++pass) {
    Solve(supports, support_velocity, dt_s);
    bool clamped = false;
    for (int k = 0; k < n_; ++k) {
      const double limit = effort_limit[k];
      if (fixed_[k] || !(limit > 0.0) || !std::isfinite(limit)) continue;
      if (std::abs(tau_[k]) > limit) {
        tau_[k] = std::copysign(limit, tau_[k]);
        fixed_[k] = true;
        clamped = true;
      }
    }
    if (!clamped) {
      consistent_ = true;
      break;
    }
  }
  return tau_;
}

}  // namespace rehearse::sim
