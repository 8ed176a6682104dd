#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace rehearse::sim {

/// Triangles ready to draw: three vertices per triangle, each 6 floats (x, y, z, nx, ny, nz)
/// in the shape's own frame and units.
struct RenderMesh {
  std::vector<float> vertices;
  /// Bounds of the vertex positions.
  Eigen::AlignedBox3d bounds;

  /// Number of vertices (3 per triangle).
  int num_vertices() const { return static_cast<int>(vertices.size() / 6); }
};

/// A box with unit edges centred on the origin (scale by the URDF size), flat faces.
RenderMesh MakeUnitBox();
/// A cylinder of radius 1 and length 1 along z, centred on the origin, with `segments` sides
/// (smooth normals on the side, flat caps).
RenderMesh MakeUnitCylinder(int segments);
/// A sphere of radius 1 centred on the origin, `stacks` × `slices` quads with smooth normals.
RenderMesh MakeUnitSphere(int stacks, int slices);

/// The mesh file at `path` (STL, OBJ, DAE and whatever else assimp reads, loaded by
/// sim/mesh_shapes.h LoadTriangleMesh, so Collada units apply and its up axis does not) with
/// one normal per triangle (flat shading: CAD meshes keep their sharp edges). Loaded once per
/// absolute path for the life of the process and shared; thread-safe. Throws
/// std::runtime_error naming the file when it cannot be read.
std::shared_ptr<const RenderMesh> CachedRenderMesh(const std::string& path);

}  // namespace rehearse::sim
