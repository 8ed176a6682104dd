#include "sim/render/trajectory_sampler.h"

#include <algorithm>
#include <stdexcept>

namespace rehearse::sim {

TrajectorySampler::TrajectorySampler(core::BoundTrajectory motion,
                                     std::vector<Eigen::Isometry3d> X_world_root)
    : motion_(std::move(motion)), X_world_root_(std::move(X_world_root)) {
  if (motion_.num_frames() == 0) {
    throw std::invalid_argument(motion_.source + ": the motion has no frames");
  }
  if (static_cast<int>(X_world_root_.size()) != motion_.num_frames()) {
    throw std::invalid_argument(motion_.source + ": " + std::to_string(X_world_root_.size()) +
                                " base poses for " + std::to_string(motion_.num_frames()) +
                                " frames");
  }
}

SampledPose TrajectorySampler::At(double t_s) const {
  const std::vector<double>& times = motion_.times_s;
  SampledPose pose;
  if (t_s <= times.front() || times.size() == 1) {
    pose.q = motion_.q.row(0).transpose();
    pose.X_world_root = X_world_root_.front();
    return pose;
  }
  if (t_s >= times.back()) {
    pose.q = motion_.q.row(motion_.num_frames() - 1).transpose();
    pose.X_world_root = X_world_root_.back();
    return pose;
  }
  const auto after = std::upper_bound(times.begin(), times.end(), t_s);
  const auto b = static_cast<Eigen::Index>(after - times.begin());
  const Eigen::Index a = b - 1;
  const double w = (t_s - times[static_cast<size_t>(a)]) /
                   (times[static_cast<size_t>(b)] - times[static_cast<size_t>(a)]);
  pose.q = ((1 - w) * motion_.q.row(a) + w * motion_.q.row(b)).transpose();
  const Eigen::Isometry3d& Xa = X_world_root_[static_cast<size_t>(a)];
  const Eigen::Isometry3d& Xb = X_world_root_[static_cast<size_t>(b)];
  pose.X_world_root.translation() = (1 - w) * Xa.translation() + w * Xb.translation();
  pose.X_world_root.linear() =
      Eigen::Quaterniond(Xa.linear()).slerp(w, Eigen::Quaterniond(Xb.linear())).toRotationMatrix();
  return pose;
}

}  // namespace rehearse::sim
