#include "sim/link_hulls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/robot/kinematics.h"
#include "sim/mesh_shapes.h"

namespace rehearse::sim {
namespace {

constexpr int kCylinderRimPoints = 32;
// Hull vertices kept per mesh: enough for floor contact, cheap to transform every frame.
constexpr int kMeshHullVertices = 64;

ShapePoints PointsOf(const core::Geometry& shape) {
  ShapePoints out;
  const Eigen::Isometry3d& X = shape.X_link_shape;
  switch (shape.type) {
    case core::ShapeType::kBox: {
      const Eigen::Vector3d half = 0.5 * shape.box_size_m;
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                     (i & 4) ? half.z() : -half.z());
        out.p_link.push_back(X * corner);
      }
      break;
    }
    case core::ShapeType::kCylinder:
      for (int i = 0; i < kCylinderRimPoints; ++i) {
        const double a = 2.0 * M_PI * i / kCylinderRimPoints;
        for (double z : {-0.5 * shape.length_m, 0.5 * shape.length_m}) {
          out.p_link.push_back(
              X * Eigen::Vector3d(shape.radius_m * std::cos(a), shape.radius_m * std::sin(a), z));
        }
      }
      break;
    case core::ShapeType::kSphere:
      out.p_link.push_back(X.translation());
      out.radius_m = shape.radius_m;
      break;
    case core::ShapeType::kMesh: {
      const auto hull = CachedConvexHullVertices(shape.mesh_path, kMeshHullVertices);
      for (const Eigen::Vector3d& v : *hull) {
        out.p_link.push_back(X * Eigen::Vector3d(v.cwiseProduct(shape.mesh_scale)));
      }
      break;
    }
  }
  return out;
}

bool NameLooksLikeFoot(const std::string& name) {
  return name.find("ankle_roll") != std::string::npos || name.find("foot") != std::string::npos ||
         name.find("ankle_link") != std::string::npos;
}

}  // namespace

LinkHulls::LinkHulls(const core::RobotModel& model) : shapes_(model.links().size()) {
  for (size_t l = 0; l < model.links().size(); ++l) {
    for (const core::Geometry& shape : model.links()[l].collisions) {
      shapes_[l].push_back(PointsOf(shape));
    }
  }
}

double LinkHulls::LowestZ(int link, const Eigen::Isometry3d& X_world_link) const {
  double lowest = std::numeric_limits<double>::infinity();
  for (const ShapePoints& shape : shapes_.at(static_cast<size_t>(link))) {
    for (const Eigen::Vector3d& p : shape.p_link) {
      lowest = std::min(lowest, (X_world_link * p).z() - shape.radius_m);
    }
  }
  return lowest;
}

void LinkHulls::FloorPoints(int link, const Eigen::Isometry3d& X_world_link, double max_height_m,
                            std::vector<Eigen::Vector2d>* points_xy) const {
  for (const ShapePoints& shape : shapes_.at(static_cast<size_t>(link))) {
    for (const Eigen::Vector3d& p : shape.p_link) {
      const Eigen::Vector3d p_world = X_world_link * p;
      if (p_world.z() - shape.radius_m <= max_height_m) points_xy->push_back(p_world.head<2>());
    }
  }
}

std::vector<int> FindFootLinks(const core::RobotModel& model, const LinkHulls& hulls,
                               const std::vector<std::string>& names) {
  std::vector<int> feet;
  if (!names.empty()) {
    for (const std::string& name : names) {
      const int link = model.FindLink(name);
      if (link < 0) {
        throw std::invalid_argument("ground.foot_links: '" + name + "' is not a link of robot '" +
                                    model.name() + "'");
      }
      feet.push_back(link);
    }
    return feet;
  }
  for (size_t l = 0; l < model.links().size(); ++l) {
    const int link = static_cast<int>(l);
    if (NameLooksLikeFoot(model.links()[l].name) && hulls.has_geometry(link)) feet.push_back(link);
  }
  return feet;
}

std::vector<Eigen::Isometry3d> MotionBasePoses(const core::RobotModel& model,
                                               const LinkHulls& hulls,
                                               const std::vector<int>& foot_links,
                                               const core::BoundTrajectory& motion) {
  std::vector<Eigen::Isometry3d> bases(static_cast<size_t>(motion.num_frames()));
  if (motion.base_poses) {
    for (size_t f = 0; f < bases.size(); ++f) bases[f] = (*motion.base_poses)[f].ToIsometry();
    return bases;
  }
  std::vector<Eigen::Isometry3d> X_world_link;
  for (int f = 0; f < motion.num_frames(); ++f) {
    const Eigen::VectorXd q = motion.q.row(f).transpose();
    core::ForwardKinematics(model, Eigen::Isometry3d::Identity(), q, &X_world_link);
    double lowest = std::numeric_limits<double>::infinity();
    for (int link : foot_links) {
      lowest = std::min(lowest, hulls.LowestZ(link, X_world_link[static_cast<size_t>(link)]));
    }
    if (!std::isfinite(lowest)) {
      // No foot geometry: rest the whole robot's lowest point on the floor instead.
      for (size_t l = 0; l < X_world_link.size(); ++l) {
        lowest = std::min(lowest, hulls.LowestZ(static_cast<int>(l), X_world_link[l]));
      }
    }
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    if (std::isfinite(lowest)) base.translation().z() = -lowest;
    bases[static_cast<size_t>(f)] = base;
  }
  return bases;
}

}  // namespace rehearse::sim
