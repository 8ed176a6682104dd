#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

class btConvexHullShape;

namespace rehearse::sim {

/// A triangle mesh as read from a file, in the file's own units and frame.
struct TriangleMesh {
  /// Vertex positions with every node transform of the file applied (units of the file, which
  /// for URDF meshes are metres before the URDF `scale`).
  std::vector<Eigen::Vector3d> vertices;
  /// Vertex indices of each triangle, counter-clockwise seen from outside when the file says so.
  std::vector<Eigen::Vector3i> triangles;
};

/// Reads every mesh of a file that assimp understands (STL, OBJ, DAE, PLY, glTF, ...) into one
/// triangle mesh, applying the node hierarchy's transforms (a Collada `<unit>` scales the
/// vertices; its `<up_axis>` is ignored, as ROS tools do: vertices are used as written).
/// Throws std::runtime_error naming the file when it cannot be read or holds no triangles.
TriangleMesh LoadTriangleMesh(const std::string& path);

/// Vertices of the convex hull of the mesh in `path` (file units, unscaled). The exact hull is
/// computed first; when it has more than `max_vertices` vertices it is simplified with
/// btShapeHull (support points in 42 sampled directions, or 256 + 42 when `max_vertices` is at
/// least 298), so the simplified hull lies inside the exact one. Results are computed once per
/// (absolute path, max_vertices) and cached for the life of the process; the call is
/// thread-safe and the returned vertices are shared and immutable.
/// Throws std::runtime_error like LoadTriangleMesh.
std::shared_ptr<const std::vector<Eigen::Vector3d>> CachedConvexHullVertices(
    const std::string& path, int max_vertices);

/// Makes a new Bullet convex hull from hull vertices, each scaled per axis by `scale`, with
/// collision margin `margin_m` (Bullet inflates hulls outwards by their margin). The caller owns
/// the shape.
std::unique_ptr<btConvexHullShape> MakeConvexHullShape(const std::vector<Eigen::Vector3d>& vertices,
                                                       const Eigen::Vector3d& scale,
                                                       double margin_m);

/// Number of mesh files read from disk by CachedConvexHullVertices since the process started
/// (cache misses); lets tests check that a mesh is loaded once.
int MeshCacheMisses();

/// Forgets every cached hull (shapes already built keep their own copies of the points).
void ClearMeshCache();

}  // namespace rehearse::sim
