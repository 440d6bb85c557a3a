// SPDX-License-Identifier: MIT
#include "extract/distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexquant::extract_detail {

double point_triangle_distance2(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  // Closest point by Voronoi regions of the triangle (Ericson, Real-Time Collision Detection 5.1.5).
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  auto d2 = [&](const Vec3d& q) { return dot(p - q, p - q); };
  const double d1 = dot(ab, ap), e1 = dot(ac, ap);
  if (d1 <= 0 && e1 <= 0) return d2(a);
  const Vec3d bp = p - b;
  const double d3 = dot(ab, bp), e3 = dot(ac, bp);
  if (d3 >= 0 && e3 <= d3) return d2(b);
  const double vc = d1 * e3 - d3 * e1;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return d2(a + (d1 / (d1 - d3)) * ab);
  const Vec3d cp = p - c;
  const double d5 = dot(ab, cp), e5 = dot(ac, cp);
  if (e5 >= 0 && d5 <= e5) return d2(c);
  const double vb = d5 * e1 - d1 * e5;
  if (vb <= 0 && e1 >= 0 && e5 <= 0) return d2(a + (e1 / (e1 - e5)) * ac);
  const double va = d3 * e5 - d5 * e3;
  if (va <= 0 && (e3 - d3) >= 0 && (d5 - e5) >= 0)
    return d2(b + ((e3 - d3) / ((e3 - d3) + (d5 - e5))) * (c - b));
  const double denom = va + vb + vc;
  if (!(std::fabs(denom) > 0)) {  // degenerate triangle: nearest of its edges
    auto seg = [&](const Vec3d& s, const Vec3d& t) {
      const Vec3d st = t - s;
      const double l = dot(st, st);
      const double u = l > 0 ? std::clamp(dot(p - s, st) / l, 0.0, 1.0) : 0.0;
      return d2(s + u * st);
    };
    return std::min({seg(a, b), seg(b, c), seg(c, a)});
  }
  const double v = vb / denom, w = vc / denom;
  return d2(a + v * ab + w * ac);
}

TriangleTree::TriangleTree(std::vector<std::array<Vec3d, 3>> triangles)
    : tris_(std::move(triangles)) {
  if (!tris_.empty()) {
    nodes_.reserve(2 * tris_.size());
    build(0, static_cast<int>(tris_.size()));
  }
}

int TriangleTree::build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (int i = begin; i < end; ++i)
    for (const Vec3d& v : tris_[i])
      for (int j = 0; j < 3; ++j) {
        lo[j] = std::min(lo[j], v[j]);
        hi[j] = std::max(hi[j], v[j]);
      }
  nodes_[id].lo = lo;
  nodes_[id].hi = hi;
  if (end - begin <= 4) {
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    return id;
  }
  int axis = 0;
  for (int j = 1; j < 3; ++j)
    if (hi[j] - lo[j] > hi[axis] - lo[axis]) axis = j;
  const int mid = (begin + end) / 2;
  auto centre = [axis](const std::array<Vec3d, 3>& t) { return t[0][axis] + t[1][axis] + t[2][axis]; };
  std::nth_element(tris_.begin() + begin, tris_.begin() + mid, tris_.begin() + end,
                   [&](const auto& a, const auto& b) { return centre(a) < centre(b); });
  const int l = build(begin, mid);
  const int r = build(mid, end);
  nodes_[id].left = l;
  nodes_[id].right = r;
  return id;
}

namespace {
double box_distance2(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  double d = 0;
  for (int j = 0; j < 3; ++j) {
    const double e = p[j] < lo[j] ? lo[j] - p[j] : (p[j] > hi[j] ? p[j] - hi[j] : 0.0);
    d += e * e;
  }
  return d;
}
}  // namespace

void TriangleTree::query(int node, const Vec3d& p, double& best2) const {
  const Node& n = nodes_[node];
  if (n.left < 0) {
    for (int i = n.begin; i < n.end; ++i)
      best2 = std::min(best2, point_triangle_distance2(p, tris_[i][0], tris_[i][1], tris_[i][2]));
    return;
  }
  const double dl = box_distance2(p, nodes_[n.left].lo, nodes_[n.left].hi);
  const double dr = box_distance2(p, nodes_[n.right].lo, nodes_[n.right].hi);
  const int first = dl <= dr ? n.left : n.right, second = dl <= dr ? n.right : n.left;
  const double d_first = std::min(dl, dr), d_second = std::max(dl, dr);
  if (d_first < best2) query(first, p, best2);
  if (d_second < best2) query(second, p, best2);
}

double TriangleTree::distance(const Vec3d& p) const {
  if (tris_.empty()) return std::numeric_limits<double>::infinity();
  double best2 = std::numeric_limits<double>::infinity();
  query(0, p, best2);
  return std::sqrt(best2);
}

}  // namespace hexquant::extract_detail
