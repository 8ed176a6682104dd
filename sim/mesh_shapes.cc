#include "sim/mesh_shapes.h"

#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <BulletCollision/CollisionShapes/btShapeHull.h>
#include <LinearMath/btConvexHullComputer.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <btBulletDynamicsCommon.h>
#include <assimp/Importer.hpp>

namespace rehearse::sim {
namespace {

// btShapeHull samples 42 directions, or 256 + 42 in its high-resolution mode.
constexpr int kShapeHullHighResVertices = 298;

void AppendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_file_parent,
                TriangleMesh* mesh) {
  const aiMatrix4x4 X_file_node = X_file_parent * node.mTransformation;
  for (unsigned int m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& ai_mesh = *scene.mMeshes[node.mMeshes[m]];
    const int first = static_cast<int>(mesh->vertices.size());
    for (unsigned int v = 0; v < ai_mesh.mNumVertices; ++v) {
      const aiVector3D p = X_file_node * ai_mesh.mVertices[v];
      mesh->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned int f = 0; f < ai_mesh.mNumFaces; ++f) {
      const aiFace& face = ai_mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      mesh->triangles.emplace_back(first + static_cast<int>(face.mIndices[0]),
                                   first + static_cast<int>(face.mIndices[1]),
                                   first + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned int c = 0; c < node.mNumChildren; ++c) {
    AppendNode(scene, *node.mChildren[c], X_file_node, mesh);
  }
}

std::vector<Eigen::Vector3d> ComputeHull(const std::string& path, int max_vertices) {
  const TriangleMesh mesh = LoadTriangleMesh(path);
  btConvexHullComputer exact;
  exact.compute(mesh.vertices.data()->data(), static_cast<int>(sizeof(Eigen::Vector3d)),
                static_cast<int>(mesh.vertices.size()),
                /*shrink=*/0.0, /*shrinkClamp=*/0.0);
  if (exact.vertices.size() < 4) {
    throw std::runtime_error(path + ": mesh is flat or degenerate (its convex hull has " +
                             std::to_string(exact.vertices.size()) + " vertices)");
  }
  std::vector<Eigen::Vector3d> hull;
  if (exact.vertices.size() <= max_vertices) {
    hull.reserve(static_cast<size_t>(exact.vertices.size()));
    for (int i = 0; i < exact.vertices.size(); ++i) {
      const btVector3& p = exact.vertices[i];
      hull.emplace_back(p.x(), p.y(), p.z());
    }
    return hull;
  }
  btConvexHullShape exact_shape(&exact.vertices[0].x(), exact.vertices.size(),
                                static_cast<int>(sizeof(btVector3)));
  exact_shape.setMargin(0.0);
  btShapeHull simplified(&exact_shape);
  simplified.buildHull(0.0, max_vertices >= kShapeHullHighResVertices ? 1 : 0);
  hull.reserve(static_cast<size_t>(simplified.numVertices()));
  for (int i = 0; i < simplified.numVertices(); ++i) {
    const btVector3& p = simplified.getVertexPointer()[i];
    hull.emplace_back(p.x(), p.y(), p.z());
  }
  return hull;
}

struct HullCache {
  std::mutex mutex;
  std::map<std::pair<std::string, int>, std::shared_ptr<const std::vector<Eigen::Vector3d>>> hulls;
  int misses = 0;
};

HullCache& Cache() {
  static HullCache cache;
  return cache;
}

}  // namespace

TriangleMesh LoadTriangleMesh(const std::string& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw std::runtime_error(path + ": cannot read mesh: " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  AppendNode(*scene, *scene->mRootNode, aiMatrix4x4(), &mesh);
  if (mesh.triangles.empty()) {
    throw std::runtime_error(path + ": mesh file holds no triangles");
  }
  return mesh;
}

std::shared_ptr<const std::vector<Eigen::Vector3d>> CachedConvexHullVertices(
    const std::string& path, int max_vertices) {
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::absolute(path, error);
  const std::pair<std::string, int> key{error ? path : absolute.lexically_normal().string(),
                                        max_vertices};
  HullCache& cache = Cache();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    auto it = cache.hulls.find(key);
    if (it != cache.hulls.end()) return it->second;
  }
  // Computed outside the lock so that different meshes load in parallel; a rare duplicate
  // computation of the same file yields the same points.
  auto hull = std::make_shared<const std::vector<Eigen::Vector3d>>(ComputeHull(path, max_vertices));
  std::lock_guard<std::mutex> lock(cache.mutex);
  auto [it, inserted] = cache.hulls.emplace(key, hull);
  if (inserted) ++cache.misses;
  return it->second;
}

std::unique_ptr<btConvexHullShape> MakeConvexHullShape(const std::vector<Eigen::Vector3d>& vertices,
                                                       const Eigen::Vector3d& scale,
                                                       double margin_m) {
  auto shape = std::make_unique<btConvexHullShape>();
  shape->setMargin(margin_m);
  for (const Eigen::Vector3d& p : vertices) {
    const Eigen::Vector3d scaled = p.cwiseProduct(scale);
    shape->addPoint(btVector3(scaled.x(), scaled.y(), scaled.z()), /*recalculateLocalAabb=*/false);
  }
  shape->recalcLocalAabb();
  return shape;
}

int MeshCacheMisses() {
  HullCache& cache = Cache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  return cache.misses;
}

void ClearMeshCache() {
  HullCache& cache = Cache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  cache.hulls.clear();
}

}  // namespace rehearse::sim
