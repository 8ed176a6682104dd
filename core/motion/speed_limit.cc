#include "core/motion/speed_limit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rehearse::core {

SpeedLimitReport LimitJointSpeed(JointTrajectory* trajectory,
                                 const Eigen::VectorXd& velocity_limits, double fraction) {
  if (trajectory->num_joints() != velocity_limits.size()) {
    throw std::invalid_argument("LimitJointSpeed: " + std::to_string(trajectory->num_joints()) +
                                " columns but " + std::to_string(velocity_limits.size()) +
                                " velocity limits");
  }
  if (!(fraction > 0.0)) throw std::invalid_argument("LimitJointSpeed: fraction must be > 0");
  SpeedLimitReport report;
  Eigen::MatrixXd& q = trajectory->positions;
  const int frames = trajectory->num_frames();
  std::vector<bool> touched(static_cast<size_t>(q.cols()), false);
  auto step = [&](int f, Eigen::Index k) {
    return fraction * velocity_limits[k] *
           (trajectory->times_s[static_cast<size_t>(f)] -
            trajectory->times_s[static_cast<size_t>(f - 1)]);
  };
  for (int f = 1; f < frames; ++f) {
    bool limited = false;
    for (Eigen::Index k = 0; k < q.cols(); ++k) {
      const double allowed = step(f, k);
      const double delta = std::abs(q(f, k) - q(f - 1, k));
      if (allowed > 0.0) report.worst_ratio = std::max(report.worst_ratio, delta / allowed);
      if (delta <= allowed) continue;
      limited = true;
      ++report.values_limited;
      touched[static_cast<size_t>(k)] = true;
    }
    report.frames_limited += limited ? 1 : 0;
  }
  if (report.values_limited == 0) return report;
  Eigen::MatrixXd forward = q;
  Eigen::MatrixXd backward = q;
  for (int f = 1; f < frames; ++f) {
    for (Eigen::Index k = 0; k < q.cols(); ++k) {
      const double allowed = step(f, k);
      forward(f, k) =
          forward(f - 1, k) + std::clamp(forward(f, k) - forward(f - 1, k), -allowed, allowed);
    }
  }
  for (int f = frames - 2; f >= 0; --f) {
    for (Eigen::Index k = 0; k < q.cols(); ++k) {
      const double allowed = step(f + 1, k);
      backward(f, k) =
          backward(f + 1, k) + std::clamp(backward(f, k) - backward(f + 1, k), -allowed, allowed);
    }
  }
  q = 0.5 * (forward + backward);
  for (size_t k = 0; k < touched.size(); ++k) {
    if (touched[k]) report.joints.push_back(trajectory->joint_names[k]);
  }
  return report;
}

void SmoothTrajectory(JointTrajectory* trajectory, int half_frames) {
  if (half_frames <= 0 || trajectory->num_frames() < 2) return;
  const Eigen::MatrixXd in = trajectory->positions;
  const int frames = trajectory->num_frames();
  double total = 0.0;
  for (int i = -half_frames; i <= half_frames; ++i) total += half_frames + 1 - std::abs(i);
  for (int f = 0; f < frames; ++f) {
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(in.cols());
    Eigen::RowVectorXd low = in.row(f);
    Eigen::RowVectorXd high = in.row(f);
    for (int i = -half_frames; i <= half_frames; ++i) {
      const int source = std::clamp(f + i, 0, frames - 1);
      sum += (half_frames + 1 - std::abs(i)) * in.row(source);
      low = low.cwiseMin(in.row(source));
      high = high.cwiseMax(in.row(source));
    }
    // Rounding must not carry a mean of values at a limit past it.
    trajectory->positions.row(f) = (sum / total).cwiseMax(low).cwiseMin(high);
  }
}

}  // namespace rehearse::core
