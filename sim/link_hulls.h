#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::sim {

/// Points whose convex hull, inflated by `radius_m`, is one collision shape (link frame): the
/// 8 corners of a box, 2 × 32 rim points of a cylinder, the centre of a sphere (radius r), the
/// convex-hull vertices of a mesh (scaled).
struct ShapePoints {
  std::vector<Eigen::Vector3d> p_link;
  double radius_m = 0.0;
};

/// The collision geometry of every link as point sets: enough to find how low a link reaches
/// and where it touches the floor, without a collision world.
class LinkHulls {
 public:
  /// Meshes are read through the process-wide hull cache (sim/mesh_shapes.h); throws
  /// std::runtime_error naming the mesh file when one cannot be read.
  explicit LinkHulls(const core::RobotModel& model);

  /// True when link `link` has collision geometry.
  bool has_geometry(int link) const { return !shapes_.at(static_cast<size_t>(link)).empty(); }

  /// Lowest world z reached by the link's collision geometry; +inf without geometry.
  double LowestZ(int link, const Eigen::Isometry3d& X_world_link) const;

  /// Appends the floor-plane (x, y) of every point of the link's geometry that is within
  /// `max_height_m` of the floor (z = 0), lowest point of spheres included.
  void FloorPoints(int link, const Eigen::Isometry3d& X_world_link, double max_height_m,
                   std::vector<Eigen::Vector2d>* points_xy) const;

 private:
  std::vector<std::vector<ShapePoints>> shapes_;
};

/// The links allowed to touch the floor: `names` when given (each must be a link of the
/// model, else std::invalid_argument), otherwise every link whose name contains "ankle_roll",
/// "foot" or "ankle_link" and has collision geometry.
std::vector<int> FindFootLinks(const core::RobotModel& model, const LinkHulls& hulls,
                               const std::vector<std::string>& names);

/// The pose of the root link in the world at every frame of the motion. A motion with its own
/// base trajectory uses it. Without one, the robot stands where it is: the root is upright at
/// the origin and lowered at each frame so that the lowest point of the foot links rests on
/// the floor (a squat keeps its feet down; the base height follows the legs).
std::vector<Eigen::Isometry3d> MotionBasePoses(const core::RobotModel& model,
                                               const LinkHulls& hulls,
                                               const std::vector<int>& foot_links,
                                               const core::BoundTrajectory& motion);

}  // namespace rehearse::sim
