#include "sim/render/scene.h"

#include <algorithm>
#include <stdexcept>

#include "core/robot/kinematics.h"
#include "sim/render/render_mesh.h"

namespace rehearse::sim {
namespace {

void CheckRobot(const SceneRobot& robot) {
  if (robot.model == nullptr) throw std::invalid_argument("scene robot without a model");
  if (robot.q.size() != robot.model->num_positions()) {
    throw std::invalid_argument("scene robot '" + robot.model->name() + "': q has " +
                                std::to_string(robot.q.size()) + " values, the model has " +
                                std::to_string(robot.model->num_positions()) + " coordinates");
  }
}

std::vector<int> LinkIndices(const SceneRobot& robot, const std::vector<std::string>& names,
                             const char* what) {
  CheckRobot(robot);
  std::vector<int> links;
  for (const std::string& name : names) {
    const int link = robot.model->FindLink(name);
    if (link < 0) {
      throw std::invalid_argument(std::string(what) + " link '" + name +
                                  "' is not a link of robot '" + robot.model->name() + "'");
    }
    links.push_back(link);
  }
  return links;
}

}  // namespace

Eigen::AlignedBox3d VisualBounds(const std::vector<SceneRobot>& scene) {
  Eigen::AlignedBox3d bounds;
  std::vector<Eigen::Isometry3d> X_world_link;
  for (const SceneRobot& robot : scene) {
    const std::vector<int> hidden = HiddenLinkIndices(robot);
    core::ForwardKinematics(*robot.model, robot.X_world_root, robot.q, &X_world_link);
    for (size_t l = 0; l < X_world_link.size(); ++l) {
      if (std::find(hidden.begin(), hidden.end(), static_cast<int>(l)) != hidden.end()) continue;
      for (const core::Geometry& shape : robot.model->links()[l].visuals) {
        const Eigen::Isometry3d X_world_shape = X_world_link[l] * shape.X_link_shape;
        if (shape.type != core::ShapeType::kMesh) {
          bounds.extend(core::ShapeBounds(shape, X_world_shape));
          continue;
        }
        const Eigen::AlignedBox3d local = CachedRenderMesh(shape.mesh_path)->bounds;
        if (local.isEmpty()) continue;
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d p =
              local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
          bounds.extend(X_world_shape * p.cwiseProduct(shape.mesh_scale));
        }
      }
    }
  }
  return bounds;
}

std::vector<int> TintedLinkIndices(const SceneRobot& robot) {
  return LinkIndices(robot, robot.tinted_links, "tinted");
}

std::vector<int> HiddenLinkIndices(const SceneRobot& robot) {
  return LinkIndices(robot, robot.hidden_links, "hidden");
}

}  // namespace rehearse::sim
