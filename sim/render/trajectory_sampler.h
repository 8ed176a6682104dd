#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "core/trajectory/joint_trajectory.h"

namespace rehearse::sim {

/// A robot's configuration and base pose at one instant.
struct SampledPose {
  Eigen::VectorXd q;
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
};

/// Samples a bound trajectory at any time: q linearly interpolated between the two frames
/// around t, the base position likewise and its orientation by slerp. Before the first frame
/// the first pose holds, after the last the last. Used to render a motion at the video's frame
/// rate whatever its own rate.
class TrajectorySampler {
 public:
  /// `X_world_root` gives the root pose per frame of `motion` (e.g. from MotionBasePoses);
  /// throws std::invalid_argument when its size differs from the number of frames or the
  /// motion has none.
  TrajectorySampler(core::BoundTrajectory motion, std::vector<Eigen::Isometry3d> X_world_root);

  SampledPose At(double t_s) const;

  /// Time of the first and last frame (s).
  double start_s() const { return motion_.times_s.front(); }
  double end_s() const { return motion_.times_s.back(); }

 private:
  core::BoundTrajectory motion_;
  std::vector<Eigen::Isometry3d> X_world_root_;
};

}  // namespace rehearse::sim
