#include "sim/mesh_shapes.h"

#include <filesystem>
#include <string>

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include "tests/sim/sim_test_util.h"

namespace rehearse::sim {
namespace {

Eigen::AlignedBox3d Bounds(const std::vector<Eigen::Vector3d>& points) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  return box;
}

TEST(MeshShapesTest, ReadsObjTriangles) {
  const TriangleMesh mesh = LoadTriangleMesh(testing::TestData("meshes/wedge.obj"));
  EXPECT_EQ(mesh.vertices.size(), 6u);
  EXPECT_EQ(mesh.triangles.size(), 8u);
  const Eigen::AlignedBox3d box = Bounds(mesh.vertices);
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d::Zero()));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d::Ones()));
}

TEST(MeshShapesTest, SmallHullIsExactAndCached) {
  const std::string path = testing::TestData("meshes/wedge.obj");
  const auto first = CachedConvexHullVertices(path, 100);
  const int misses = MeshCacheMisses();
  const auto second = CachedConvexHullVertices(path, 100);
  EXPECT_EQ(MeshCacheMisses(), misses);
  EXPECT_EQ(first.get(), second.get());
  EXPECT_EQ(first->size(), 6u);

  const auto shape = MakeConvexHullShape(*first, Eigen::Vector3d(2.0, 3.0, 0.5), 0.0);
  EXPECT_EQ(shape->getNumPoints(), 6);
  btVector3 aabb_min, aabb_max;
  shape->getAabb(btTransform::getIdentity(), aabb_min, aabb_max);
  EXPECT_NEAR(aabb_max.x(), 2.0, 1e-9);
  EXPECT_NEAR(aabb_max.y(), 3.0, 1e-9);
  EXPECT_NEAR(aabb_max.z(), 0.5, 1e-9);
}

TEST(MeshShapesTest, MissingFileNamesTheFile) {
  try {
    CachedConvexHullVertices("/no/such/mesh.stl", 100);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/mesh.stl"), std::string::npos) << e.what();
  }
}

TEST(MeshShapesTest, LargeStlHullIsSimplifiedInsideTheMesh) {
  const std::filesystem::path path =
      std::filesystem::path(REHEARSE_SHARED_DATA_DIR) / "robots/unitree_h1/meshes/torso_link.STL";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << path << " absent (third-party data in REHEARSE_SHARED_DATA_DIR)";
  }
  const TriangleMesh mesh = LoadTriangleMesh(path.string());
  ASSERT_GT(mesh.vertices.size(), 1000u);
  const auto hull = CachedConvexHullVertices(path.string(), 100);
  EXPECT_LE(hull->size(), 100u);
  EXPECT_GE(hull->size(), 20u);
  // Support points of the mesh: inside its bounds, and within a millimetre or two of them (the
  // 42 sampled directions are not exactly ±x, ±y, ±z).
  const Eigen::AlignedBox3d mesh_box = Bounds(mesh.vertices);
  const Eigen::AlignedBox3d hull_box = Bounds(*hull);
  EXPECT_TRUE(mesh_box.contains(hull_box));
  EXPECT_LT((mesh_box.min() - hull_box.min()).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((mesh_box.max() - hull_box.max()).cwiseAbs().maxCoeff(), 2e-3);
}

}  // namespace
}  // namespace rehearse::sim
