#include "core/motion/acceleration_limit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace rehearse::core {
namespace {

double WorstSpeedRatio(const JointTrajectory& trajectory, Eigen::Index k, double limit) {
  double worst = 0.0;
  for (int f = 1; f < trajectory.num_frames(); ++f) {
    const double dt =
        trajectory.times_s[static_cast<size_t>(f)] - trajectory.times_s[static_cast<size_t>(f - 1)];
    worst = std::max(
        worst, std::abs(trajectory.positions(f, k) - trajectory.positions(f - 1, k)) / dt / limit);
  }
  return worst;
}

// The ADMM iteration (as OSQP runs it): starting penalty, over-relaxation, how often the
// residuals are checked and the penalty adapted, and the tolerances: the primal one on the
// difference rows in units of their smallest bound (1e-4 of it), the dual one relative.
constexpr double kInitialRho = 0.1;
constexpr double kAlpha = 1.6;
constexpr int kCheckEvery = 25;
constexpr double kPrimalTolerance = 1e-4;
constexpr double kDualTolerance = 1e-5;

}  // namespace

double WorstAccelerationRatio(const JointTrajectory& trajectory, Eigen::Index k, double limit) {
  double worst = 0.0;
  const std::vector<double>& t = trajectory.times_s;
  const Eigen::MatrixXd& q = trajectory.positions;
  for (int f = 1; f + 1 < trajectory.num_frames(); ++f) {
    const auto i = static_cast<size_t>(f);
    const double v01 = (q(f, k) - q(f - 1, k)) / (t[i] - t[i - 1]);
    const double v12 = (q(f + 1, k) - q(f, k)) / (t[i + 1] - t[i]);
    worst = std::max(worst, std::abs(2.0 * (v12 - v01) / (t[i + 1] - t[i - 1])) / limit);
  }
  return worst;
}

MotionLimitReport LimitJointMotion(JointTrajectory* trajectory, const MotionBounds& bounds,
                                   double fraction, int max_iterations) {
  const Eigen::Index columns = trajectory->num_joints();
  for (const Eigen::VectorXd* v :
       {&bounds.lower, &bounds.upper, &bounds.velocity, &bounds.acceleration}) {
    if (v->size() != columns) {
      throw std::invalid_argument("LimitJointMotion: " + std::to_string(columns) +
                                  " columns but a bound has " + std::to_string(v->size()) +
                                  " values");
    }
  }
  if (!(bounds.velocity.array() > 0.0).all() || !(bounds.acceleration.array() > 0.0).all()) {
    throw std::invalid_argument("LimitJointMotion: speed and acceleration limits must be > 0");
  }
  if (!(fraction > 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("LimitJointMotion: fraction must be in (0, 1], found " +
                                std::to_string(fraction));
  }
  const int frames = trajectory->num_frames();
  const std::vector<double>& t = trajectory->times_s;
  for (int f = 1; f < frames; ++f) {
    if (!(t[static_cast<size_t>(f)] > t[static_cast<size_t>(f - 1)])) {
      throw std::invalid_argument("LimitJointMotion: time does not increase at frame " +
                                  std::to_string(f));
    }
  }
  MotionLimitReport report;
  Eigen::MatrixXd& q = trajectory->positions;
  std::vector<Eigen::Index> selected;
  for (Eigen::Index k = 0; k < columns; ++k) {
    const double speed = WorstSpeedRatio(*trajectory, k, bounds.velocity[k]);
    const double acceleration = WorstAccelerationRatio(*trajectory, k, bounds.acceleration[k]);
    report.worst_speed_ratio_before = std::max(report.worst_speed_ratio_before, speed);
    report.worst_acceleration_ratio_before =
        std::max(report.worst_acceleration_ratio_before, acceleration);
    const bool outside =
        (q.col(k).array() < bounds.lower[k]).any() || (q.col(k).array() > bounds.upper[k]).any();
    if (speed > fraction || acceleration > fraction || outside) selected.push_back(k);
  }
  report.worst_speed_ratio_after = report.worst_speed_ratio_before;
  report.worst_acceleration_ratio_after = report.worst_acceleration_ratio_before;
  if (selected.empty() || frames < 2) return report;

  // Constraint rows A x: the positions, the steps x_f − x_{f−1} (bound v · Δt_f) and the
  // scaled second differences Δt₁ Δt₂ · a_f (bound a · Δt₁ Δt₂, x₂ − 2x₁ + x₀ for a uniform
  // step): every row is a position difference.
  const int speed_rows = frames - 1;
  const int acceleration_rows = std::max(frames - 2, 0);
  const int rows = frames + speed_rows + acceleration_rows;
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> step_scale;          // Δt_f per speed row
  std::vector<double> acceleration_scale;  // Δt₁ Δt₂ per acceleration row
  for (int f = 0; f < frames; ++f) entries.emplace_back(f, f, 1.0);
  for (int f = 1; f < frames; ++f) {
    const int row = frames + f - 1;
    entries.emplace_back(row, f, 1.0);
    entries.emplace_back(row, f - 1, -1.0);
    step_scale.push_back(t[static_cast<size_t>(f)] - t[static_cast<size_t>(f - 1)]);
  }
  for (int f = 1; f + 1 < frames; ++f) {
    const int row = frames + speed_rows + f - 1;
    const auto i = static_cast<size_t>(f);
    const double dt1 = t[i] - t[i - 1];
    const double dt2 = t[i + 1] - t[i];
    const double span = t[i + 1] - t[i - 1];
    entries.emplace_back(row, f - 1, 2.0 * dt2 / span);
    entries.emplace_back(row, f, -2.0);
    entries.emplace_back(row, f + 1, 2.0 * dt1 / span);
    acceleration_scale.push_back(dt1 * dt2);
  }
  Eigen::SparseMatrix<double> A(rows, frames);
  A.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double> At = A.transpose();
  const Eigen::SparseMatrix<double> AtA = At * A;
  Eigen::SparseMatrix<double> identity(frames, frames);
  identity.setIdentity();

  const Eigen::MatrixXd before = q;
  for (const Eigen::Index k : selected) {
    // Solved in units of the smallest bound of a difference row (ξ = x / unit), so that the
    // objective, the rows and their bounds are all of order one and the penalty rho finds a
    // good value from its start.
    double unit = fraction * bounds.velocity[k] * step_scale.front();
    for (const double dt : step_scale) unit = std::min(unit, fraction * bounds.velocity[k] * dt);
    for (const double dt2 : acceleration_scale) {
      unit = std::min(unit, fraction * bounds.acceleration[k] * dt2);
    }
    Eigen::VectorXd low(rows);
    Eigen::VectorXd high(rows);
    low.head(frames).setConstant(bounds.lower[k] / unit);
    high.head(frames).setConstant(bounds.upper[k] / unit);
    for (int r = 0; r < speed_rows; ++r) {
      const double bound = fraction * bounds.velocity[k] * step_scale[static_cast<size_t>(r)];
      low[frames + r] = -bound / unit;
      high[frames + r] = bound / unit;
    }
    for (int r = 0; r < acceleration_rows; ++r) {
      const double bound =
          fraction * bounds.acceleration[k] * acceleration_scale[static_cast<size_t>(r)];
      low[frames + speed_rows + r] = -bound / unit;
      high[frames + speed_rows + r] = bound / unit;
    }
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    double rho = kInitialRho;
    auto factorise = [&] {
      solver.compute(identity + rho * AtA);
      if (solver.info() != Eigen::Success) {
        throw std::runtime_error("LimitJointMotion: factorisation of the normal matrix failed");
      }
    };
    factorise();

    const Eigen::VectorXd reference = q.col(k) / unit;
    Eigen::VectorXd x = reference;
    Eigen::VectorXd z = (A * x).cwiseMax(low).cwiseMin(high);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(rows);  // scaled dual: y = rho · u
    for (int iteration = 0; iteration < max_iterations; ++iteration) {
      ++report.iterations;
      x = solver.solve(reference + rho * (At * (z - u)));
      const Eigen::VectorXd Ax = A * x;
      const Eigen::VectorXd relaxed = kAlpha * Ax + (1.0 - kAlpha) * z;
      z = (relaxed + u).cwiseMax(low).cwiseMin(high);
      u += relaxed - z;
      if (iteration % kCheckEvery != kCheckEvery - 1) continue;
      // Residuals as OSQP forms them: primal ‖Ax − z‖, dual ‖x − r + Aᵀy‖ (P = I, q = −r).
      const double primal = (Ax - z).lpNorm<Eigen::Infinity>();
      const Eigen::VectorXd Aty = rho * (At * u);
      const double dual = (x - reference + Aty).lpNorm<Eigen::Infinity>();
      const double primal_scale = std::max(Ax.lpNorm<Eigen::Infinity>(), 1e-12);
      const double dual_scale =
          std::max({x.lpNorm<Eigen::Infinity>(), Aty.lpNorm<Eigen::Infinity>(),
                    reference.lpNorm<Eigen::Infinity>(), 1e-12});
      if (primal < kPrimalTolerance && dual < kDualTolerance * dual_scale) break;
      const double ratio = std::sqrt((primal / primal_scale) / std::max(dual / dual_scale, 1e-30));
      if (ratio > 5.0 || ratio < 0.2) {
        const double new_rho = std::clamp(rho * ratio, 1e-6, 1e8);
        u *= rho / new_rho;
        rho = new_rho;
        factorise();
      }
    }
    q.col(k) = (unit * x).cwiseMax(bounds.lower[k]).cwiseMin(bounds.upper[k]);
    // Where the iteration stopped short by more than the fraction's room, the track is drawn
    // toward a constant within the limits by the excess: speeds and accelerations scale
    // exactly, and a mix of two tracks within the position limits stays within them.
    const double excess = std::max(WorstSpeedRatio(*trajectory, k, bounds.velocity[k]),
                                   WorstAccelerationRatio(*trajectory, k, bounds.acceleration[k]));
    if (excess > 1.0) {
      const double centre = std::clamp(q.col(k).mean(), bounds.lower[k], bounds.upper[k]);
      q.col(k) = (centre + (q.col(k).array() - centre) / (excess * (1.0 + 1e-9)))
                     .matrix()
                     .cwiseMax(bounds.lower[k])
                     .cwiseMin(bounds.upper[k]);
      ++report.columns_shrunk;
    }
    report.joints.push_back(trajectory->joint_names[static_cast<size_t>(k)]);
  }

  const Eigen::MatrixXd change = (q - before).cwiseAbs();
  report.max_change = change.maxCoeff();
  for (int f = 0; f < frames; ++f) report.frames_changed += change.row(f).maxCoeff() > 1e-6 ? 1 : 0;
  report.worst_speed_ratio_after = 0.0;
  report.worst_acceleration_ratio_after = 0.0;
  for (Eigen::Index k = 0; k < columns; ++k) {
    report.worst_speed_ratio_after = std::max(report.worst_speed_ratio_after,
                                              WorstSpeedRatio(*trajectory, k, bounds.velocity[k]));
    report.worst_acceleration_ratio_after =
        std::max(report.worst_acceleration_ratio_after,
                 WorstAccelerationRatio(*trajectory, k, bounds.acceleration[k]));
  }
  return report;
}

}  // namespace rehearse::core
