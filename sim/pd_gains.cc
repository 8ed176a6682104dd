#include "sim/pd_gains.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/robot/kinematics.h"

namespace rehearse::sim {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

void RequireSize(const core::RobotModel& model, const Eigen::VectorXd& q, const char* where) {
  if (q.size() != model.num_positions()) {
    throw std::invalid_argument(std::string(where) + ": q has " + std::to_string(q.size()) +
                                " entries, robot '" + model.name() + "' has " +
                                std::to_string(model.num_positions()) + " coordinates");
  }
}

}  // namespace

Eigen::MatrixXd JointSpaceMassMatrix(const core::RobotModel& model, const Eigen::VectorXd& q,
                                     bool floating_base) {
  RequireSize(model, q, "JointSpaceMassMatrix");
  const auto X_world_link = core::ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  const int n = model.num_positions();
  const int offset = floating_base ? 6 : 0;
  const int size = offset + n;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(size, size);
  // M = Σ_links Jvᵀ m Jv + Jwᵀ I Jw, with the Jacobians of each link's centre of mass.
  Eigen::MatrixXd Jv(3, size);
  Eigen::MatrixXd Jw(3, size);
  for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
    const core::Inertial& inertial = model.link(l).inertial;
    if (!(inertial.mass_kg > 0.0)) continue;
    const Eigen::Isometry3d& X = X_world_link[static_cast<size_t>(l)];
    const Eigen::Vector3d c = X * inertial.p_link_com;
    const Eigen::Matrix3d I_world = X.linear() * inertial.I_com_link * X.linear().transpose();
    Jv.setZero();
    Jw.setZero();
    if (floating_base) {
      Jv.block<3, 3>(0, 0).setIdentity();
      Jv.block<3, 3>(0, 3) = -Skew(c);  // ω × c, root at the origin
      Jw.block<3, 3>(0, 3).setIdentity();
    }
    // Walk up to the root through the joints that move this link.
    for (int a = l; a > 0;) {
      const core::Joint& joint = model.joint(model.link(a).parent_joint);
      if (joint.q_index >= 0) {
        // The axis is the same in the joint and child frames; the child origin lies on it.
        const Eigen::Isometry3d& X_child = X_world_link[static_cast<size_t>(joint.child_link)];
        const Eigen::Vector3d axis = X_child.linear() * joint.axis.normalized();
        const int column = offset + joint.q_index;
        if (joint.type == core::JointType::kPrismatic) {
          Jv.col(column) = axis;
        } else {
          Jv.col(column) = axis.cross(c - X_child.translation());
          Jw.col(column) = axis;
        }
      }
      a = joint.parent_link;
    }
    M += inertial.mass_kg * Jv.transpose() * Jv + Jw.transpose() * I_world * Jw;
  }
  return M;
}

namespace {

// M⁻¹ on the coordinates that carry mass (the others make M singular), with row_of mapping a
// coordinate of M to its row in the result (-1 when dropped).
Eigen::MatrixXd InverseOnMassiveCoordinates(const Eigen::MatrixXd& M,
                                            std::vector<Eigen::Index>* row_of) {
  std::vector<Eigen::Index> kept;
  row_of->assign(static_cast<size_t>(M.rows()), -1);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    if (M(i, i) > 1e-12) {
      (*row_of)[static_cast<size_t>(i)] = static_cast<Eigen::Index>(kept.size());
      kept.push_back(i);
    }
  }
  const auto size = static_cast<Eigen::Index>(kept.size());
  Eigen::MatrixXd M_kept(size, size);
  for (Eigen::Index i = 0; i < size; ++i) {
    for (Eigen::Index j = 0; j < size; ++j) {
      M_kept(i, j) = M(kept[static_cast<size_t>(i)], kept[static_cast<size_t>(j)]);
    }
  }
  return M_kept.ldlt().solve(Eigen::MatrixXd::Identity(size, size));
}

// Largest ω·dt for which semi-implicit Euler keeps x'' + 2ζωλ x' + ω²λ x = 0 stable:
// λx² + 4ζλx < 4 (the damping bound 2ζλx < 2 is always looser).
double StableOmegaDt(double lambda, double damping_ratio) {
  return 2.0 *
         (std::sqrt(damping_ratio * damping_ratio * lambda * lambda + lambda) -
          damping_ratio * lambda) /
         lambda;
}

}  // namespace

Eigen::VectorXd EffectiveJointInertia(const core::RobotModel& model, const Eigen::VectorXd& q,
                                      bool floating_base) {
  const Eigen::MatrixXd M = JointSpaceMassMatrix(model, q, floating_base);
  const int offset = floating_base ? 6 : 0;
  std::vector<Eigen::Index> row_of;
  const Eigen::MatrixXd M_inv = InverseOnMassiveCoordinates(M, &row_of);
  Eigen::VectorXd inertia = Eigen::VectorXd::Zero(model.num_positions());
  for (int k = 0; k < model.num_positions(); ++k) {
    const Eigen::Index row = row_of[static_cast<size_t>(offset + k)];
    if (row >= 0) inertia[k] = 1.0 / M_inv(row, row);
  }
  return inertia;
}

PdGains StablePdGains(const core::RobotModel& model, const Eigen::VectorXd& q, double dt_s,
                      double natural_frequency_rad_s, double damping_ratio,
                      double stability_fraction, bool floating_base) {
  for (const auto& [name, value] : {std::pair<const char*, double>{"dt_s", dt_s},
                                    {"natural_frequency_rad_s", natural_frequency_rad_s},
                                    {"damping_ratio", damping_ratio},
                                    {"stability_fraction", stability_fraction}}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("StablePdGains: ") + name +
                                  ": expected a positive number, found " + std::to_string(value));
    }
  }
  RequireSize(model, q, "StablePdGains");
  const Eigen::MatrixXd M = JointSpaceMassMatrix(model, q, floating_base);
  const int offset = floating_base ? 6 : 0;
  std::vector<Eigen::Index> row_of;
  const Eigen::MatrixXd M_inv = InverseOnMassiveCoordinates(M, &row_of);
  // Effective inertia m_k = 1 / (M⁻¹)_kk of the joints that move mass.
  std::vector<Eigen::Index> rows;
  Eigen::VectorXd m = Eigen::VectorXd::Zero(model.num_positions());
  for (int k = 0; k < model.num_positions(); ++k) {
    const Eigen::Index row = row_of[static_cast<size_t>(offset + k)];
    if (row < 0) continue;
    m[k] = 1.0 / M_inv(row, row);
    rows.push_back(row);
  }
  // K = ω² diag(m) and D = 2ζω diag(m) share the modes of S = diag(√m) M⁻¹ diag(√m) (unit
  // diagonal): a mode with eigenvalue λ has stiffness ω²λ and damping 2ζωλ.
  double lambda_max = 1.0;
  if (!rows.empty()) {
    const auto na = static_cast<Eigen::Index>(rows.size());
    Eigen::VectorXd sqrt_m(na);
    for (Eigen::Index i = 0; i < na; ++i) {
      sqrt_m[i] =
          1.0 / std::sqrt(M_inv(rows[static_cast<size_t>(i)], rows[static_cast<size_t>(i)]));
    }
    Eigen::MatrixXd S(na, na);
    for (Eigen::Index i = 0; i < na; ++i) {
      for (Eigen::Index j = 0; j < na; ++j) {
        S(i, j) = sqrt_m[i] * sqrt_m[j] *
                  M_inv(rows[static_cast<size_t>(i)], rows[static_cast<size_t>(j)]);
      }
    }
    lambda_max =
        std::max(1.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly)
                          .eigenvalues()
                          .maxCoeff());
  }
  const double omega =
      std::min(natural_frequency_rad_s,
               stability_fraction * StableOmegaDt(lambda_max, damping_ratio) / dt_s);
  PdGains gains;
  gains.kp = m * (omega * omega);
  gains.kd = m * (2.0 * damping_ratio * omega);
  gains.natural_frequency_rad_s = omega;
  return gains;
}

}  // namespace rehearse::sim
