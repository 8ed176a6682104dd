#pragma once

#include <vector>

#include <Eigen/Core>

namespace rehearse::core {

/// Convex hull of 2-D points, counter-clockwise, without repeated or collinear points
/// (Andrew's monotone chain). Fewer than 3 distinct points give a degenerate hull of 1 or 2
/// points.
std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> points);

/// Signed distance from `p` to the boundary of the convex polygon `hull` (as returned by
/// ConvexHull2d): positive inside, negative outside (m). A degenerate hull (a point or a
/// segment) has no inside: the result is minus the distance to it. An empty hull gives -inf.
double SignedDistanceToHull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);

}  // namespace rehearse::core
