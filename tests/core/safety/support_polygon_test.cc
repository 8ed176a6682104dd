#include "core/safety/support_polygon.h"

#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

TEST(SupportPolygonTest, HullDropsInteriorAndCollinearPoints) {
  const auto hull = ConvexHull2d({{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {1, 1}});
  ASSERT_EQ(hull.size(), 4u);
  // Counter-clockwise: the signed area is positive.
  double area = 0.0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(area / 2, 1.0, 1e-12);
}

TEST(SupportPolygonTest, SignedDistanceInsideAndOutside) {
  const auto hull = ConvexHull2d({{0, 0}, {2, 0}, {2, 1}, {0, 1}});
  EXPECT_NEAR(SignedDistanceToHull(hull, {1, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(SignedDistanceToHull(hull, {1.9, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(SignedDistanceToHull(hull, {3, 0.5}), -1.0, 1e-12);
  EXPECT_NEAR(SignedDistanceToHull(hull, {3, 2}), -std::sqrt(2.0), 1e-12);
}

TEST(SupportPolygonTest, DegenerateHullsHaveNoInside) {
  EXPECT_NEAR(SignedDistanceToHull(ConvexHull2d({{0, 0}, {1, 0}}), {0.5, 0.0}), 0.0, 1e-12);
  EXPECT_NEAR(SignedDistanceToHull(ConvexHull2d({{0, 0}, {1, 0}}), {0.5, 0.2}), -0.2, 1e-12);
  EXPECT_NEAR(SignedDistanceToHull({{0, 0}}, {0, 0.3}), -0.3, 1e-12);
  EXPECT_TRUE(std::isinf(SignedDistanceToHull({}, {0, 0})));
}

}  // namespace
}  // namespace rehearse::core
