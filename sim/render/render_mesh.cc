#include "sim/render/render_mesh.h"

#include <cassert>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>

#include "sim/mesh_shapes.h"

namespace rehearse::sim {
namespace {

void AddVertex(RenderMesh* mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  for (int i = 0; i < 3; ++i) mesh->vertices.push_back(static_cast<float>(p[i]));
  for (int i = 0; i < 3; ++i) mesh->vertices.push_back(static_cast<float>(n[i]));
  mesh->bounds.extend(p);
}

// One flat triangle; its normal from the winding, or `fallback` when degenerate.
void AddFlatTriangle(RenderMesh* mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c) {
  Eigen::Vector3d n = (b - a).cross(c - a);
  const double norm = n.norm();
  n = norm > 0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::UnitZ();
  AddVertex(mesh, a, n);
  AddVertex(mesh, b, n);
  AddVertex(mesh, c, n);
}

struct Cache {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const RenderMesh>> meshes;
};

Cache& MeshCache() {
  static Cache cache;
  return cache;
}

}  // namespace

RenderMesh MakeUnitBox() {
  RenderMesh mesh;
  // Each face: its normal axis and sign, drawn as two counter-clockwise triangles.
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      Eigen::Vector3d corner[4];
      const double du[4] = {-0.5, 0.5, 0.5, -0.5};
      const double dv[4] = {-0.5, -0.5, 0.5, 0.5};
      for (int k = 0; k < 4; ++k) {
        corner[k][axis] = 0.5 * sign;
        corner[k][u] = du[k] * sign;
        corner[k][v] = dv[k];
      }
      AddFlatTriangle(&mesh, corner[0], corner[1], corner[2]);
      AddFlatTriangle(&mesh, corner[0], corner[2], corner[3]);
    }
  }
  return mesh;
}

RenderMesh MakeUnitCylinder(int segments) {
  assert(segments >= 3);
  RenderMesh mesh;
  const Eigen::Vector3d top(0, 0, 0.5);
  const Eigen::Vector3d bottom(0, 0, -0.5);
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * std::numbers::pi * i / segments;
    const double a1 = 2 * std::numbers::pi * (i + 1) / segments;
    const Eigen::Vector3d n0(std::cos(a0), std::sin(a0), 0);
    const Eigen::Vector3d n1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3d b0 = n0 + bottom, b1 = n1 + bottom, t0 = n0 + top, t1 = n1 + top;
    AddVertex(&mesh, b0, n0);
    AddVertex(&mesh, b1, n1);
    AddVertex(&mesh, t1, n1);
    AddVertex(&mesh, b0, n0);
    AddVertex(&mesh, t1, n1);
    AddVertex(&mesh, t0, n0);
    AddFlatTriangle(&mesh, top, t0, t1);
    AddFlatTriangle(&mesh, bottom, b1, b0);
  }
  return mesh;
}

RenderMesh MakeUnitSphere(int stacks, int slices) {
  assert(stacks >= 2 && slices >= 3);
  RenderMesh mesh;
  const auto point = [&](int stack, int slice) {
    const double polar = std::numbers::pi * stack / stacks;
    const double azimuth = 2 * std::numbers::pi * slice / slices;
    return Eigen::Vector3d(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                           std::cos(polar));
  };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const Eigen::Vector3d p00 = point(i, j), p01 = point(i, j + 1);
      const Eigen::Vector3d p10 = point(i + 1, j), p11 = point(i + 1, j + 1);
      // On a unit sphere the position is the normal.
      if (i > 0) {
        AddVertex(&mesh, p00, p00);
        AddVertex(&mesh, p10, p10);
        AddVertex(&mesh, p01, p01);
      }
      if (i + 1 < stacks) {
        AddVertex(&mesh, p01, p01);
        AddVertex(&mesh, p10, p10);
        AddVertex(&mesh, p11, p11);
      }
    }
  }
  return mesh;
}

std::shared_ptr<const RenderMesh> CachedRenderMesh(const std::string& path) {
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(path, error);
  const std::string key = error ? path : absolute.lexically_normal().string();
  Cache& cache = MeshCache();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    auto it = cache.meshes.find(key);
    if (it != cache.meshes.end()) return it->second;
  }
  // Loaded outside the lock so that different files load in parallel.
  const TriangleMesh triangles = LoadTriangleMesh(path);
  auto mesh = std::make_shared<RenderMesh>();
  mesh->vertices.reserve(triangles.triangles.size() * 18);
  for (const Eigen::Vector3i& t : triangles.triangles) {
    AddFlatTriangle(mesh.get(), triangles.vertices[static_cast<size_t>(t[0])],
                    triangles.vertices[static_cast<size_t>(t[1])],
                    triangles.vertices[static_cast<size_t>(t[2])]);
  }
  std::lock_guard<std::mutex> lock(cache.mutex);
  return cache.meshes.emplace(key, std::move(mesh)).first->second;
}

}  // namespace rehearse::sim
