// SPDX-License-Identifier: MIT
// Internal to the extract stage: point-to-triangle-soup distances (a measurement, in double).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "core/rational.h"

namespace hexquant::extract_detail {

/// Bounding-volume hierarchy over triangles for nearest-distance queries.
class TriangleTree {
 public:
  explicit TriangleTree(std::vector<std::array<Vec3d, 3>> triangles);
  /// Distance from p to the nearest triangle (infinity if there are none).
  double distance(const Vec3d& p) const;
  bool empty() const { return tris_.empty(); }

 private:
  struct Node {
    Vec3d lo, hi;
    int left = -1, right = -1;  // children; leaves have left < 0
    int begin = 0, end = 0;     // triangle range of a leaf
  };
  int build(int begin, int end);
  void query(int node, const Vec3d& p, double& best2) const;
  std::vector<std::array<Vec3d, 3>> tris_;
  std::vector<Node> nodes_;
};

/// Squared distance from p to the closed triangle (a, b, c).
double point_triangle_distance2(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace hexquant::extract_detail
