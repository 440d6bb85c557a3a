// SPDX-License-Identifier: MIT
// Point-to-triangle-soup distances, closest points and the one-sided Hausdorff distance of
// bilinear quads to a triangle soup (measurements and projections, in double). Shared by the
// extract stage (report) and the optimize stage (projection onto the input surface).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "core/rational.h"

namespace hexquant::extract_detail {

/// Closest point of a query: the point, its squared distance and the id of the triangle it is on
/// (-1 if there are no triangles).
struct ClosestPoint {
  Vec3d point;
  double distance2 = 0;
  int triangle = -1;
};

/// Bounding-volume hierarchy over triangles for nearest-distance queries. Degenerate triangles
/// are allowed: (a, b, b) is the segment ab and (a, a, a) the point a.
class TriangleTree {
 public:
  explicit TriangleTree(std::vector<std::array<Vec3d, 3>> triangles);
  /// ids[i] names triangles[i] in closest() answers (default: i).
  TriangleTree(std::vector<std::array<Vec3d, 3>> triangles, std::vector<int> ids);
  /// Distance from p to the nearest triangle (infinity if there are none).
  double distance(const Vec3d& p) const;
  /// Closest point on the nearest triangle (distance2 = infinity if there are none). `hint`: the
  /// id of a triangle likely to be near (its distance starts the search; -1 for none).
  ClosestPoint closest(const Vec3d& p, int hint = -1) const;
  bool empty() const { return tris_.empty(); }
  int size() const { return static_cast<int>(tris_.size()); }

 private:
  struct Node {
    Vec3d lo, hi;
    int left = -1, right = -1;  // children; leaves have left < 0
    int begin = 0, end = 0;     // triangle range of a leaf
  };
  int build(int begin, int end);
  void query(int node, const Vec3d& p, ClosestPoint& best) const;
  std::vector<std::array<Vec3d, 3>> tris_;
  std::vector<int> ids_;
  std::vector<int> position_of_id_;  // ids_[position_of_id_[id]] == id (-1: not in the tree)
  std::vector<Node> nodes_;
};

/// Squared distance from p to the closed triangle (a, b, c).
double point_triangle_distance2(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);
/// Closest point of the closed triangle (a, b, c) to p (Voronoi regions; degenerate triangles
/// fall back to their edges).
Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);

/// One-sided Hausdorff distance max_{q in quads} dist(q, tree) of bilinear quads (corners in
/// cyclic order) to the tree's triangles, by branch and bound on the quads' parameter squares:
/// `lower` is a distance realized at a point of the quads, `upper` a proven bound (each bilinear
/// sub-patch lies in the convex hull of its corners; the distance to one triangle is convex, so
/// is the distance to each of two triangles on its side of a plane through their common edge, and
/// the distance to the soup is 1-Lipschitz). Refines until upper - lower <= max(relative x lower,
/// absolute) or `max_evaluations` distance queries were spent (then `converged` is false).
struct HausdorffBound {
  double lower = 0, upper = 0;
  std::int64_t evaluations = 0;
  bool converged = true;
};
HausdorffBound hausdorff_quads(const std::vector<std::array<Vec3d, 4>>& quads,
                               const TriangleTree& tree,
                               const std::vector<std::array<Vec3d, 3>>& triangles, double relative,
                               double absolute,
                               std::int64_t max_evaluations = std::int64_t{1} << 22);
/// The per-vertex star data of a triangle soup that hausdorff_quads derives from `triangles`
/// (sorting all corners): built once by a caller that measures many quad sets against one soup.
struct TriangleStars;
std::shared_ptr<const TriangleStars> triangle_stars(
    const std::vector<std::array<Vec3d, 3>>& triangles);
/// The same with the stars of `triangles` given (triangle_stars(triangles)).
HausdorffBound hausdorff_quads(const std::vector<std::array<Vec3d, 4>>& quads,
                               const TriangleTree& tree,
                               const std::vector<std::array<Vec3d, 3>>& triangles,
                               const TriangleStars& stars, double relative, double absolute,
                               std::int64_t max_evaluations = std::int64_t{1} << 22);

}  // namespace hexquant::extract_detail
