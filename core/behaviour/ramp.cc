#include "core/behaviour/ramp.h"

#include <algorithm>
#include <cmath>

namespace rehearse::core {

double MinimumJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

Eigen::VectorXd InterpolatePose(const std::vector<double>& times_s, const Eigen::MatrixXd& q,
                                double t) {
  if (t <= times_s.front()) return q.row(0).transpose();
  if (t >= times_s.back()) return q.row(q.rows() - 1).transpose();
  const size_t i =
      static_cast<size_t>(std::upper_bound(times_s.begin(), times_s.end(), t) - times_s.begin());
  const double a = (t - times_s[i - 1]) / (times_s[i] - times_s[i - 1]);
  return ((1.0 - a) * q.row(static_cast<Eigen::Index>(i - 1)) +
          a * q.row(static_cast<Eigen::Index>(i)))
      .transpose();
}

double RampDuration(const RobotModel& model, const Eigen::VectorXd& from,
                    const Eigen::VectorXd& to) {
  const Eigen::VectorXd delta = (to - from).cwiseAbs();
  if (delta.maxCoeff() < 1e-3) return 0.0;
  const Eigen::VectorXd velocity = model.velocity_limits();
  double t = 0.5;
  for (Eigen::Index k = 0; k < delta.size(); ++k) {
    // Peak speed of a minimum-jerk move is 1.875 Δ/T, peak acceleration 5.7735 Δ/T².
    t = std::max(t, 1.875 * delta[k] / (0.5 * velocity[k]));
    t = std::max(t, std::sqrt(5.7735 * delta[k] / 50.0));
  }
  return t;
}

}  // namespace rehearse::core
