// SPDX-License-Identifier: MIT
#include "extract/distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexquant::extract_detail {

Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  // Closest point by Voronoi regions of the triangle (Ericson, Real-Time Collision
  // Detection 5.1.5).
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), e1 = dot(ac, ap);
  if (d1 <= 0 && e1 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = dot(ab, bp), e3 = dot(ac, bp);
  if (d3 >= 0 && e3 <= d3) return b;
  const double vc = d1 * e3 - d3 * e1;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3d cp = p - c;
  const double d5 = dot(ab, cp), e5 = dot(ac, cp);
  if (e5 >= 0 && d5 <= e5) return c;
  const double vb = d5 * e1 - d1 * e5;
  if (vb <= 0 && e1 >= 0 && e5 <= 0) return a + (e1 / (e1 - e5)) * ac;
  const double va = d3 * e5 - d5 * e3;
  if (va <= 0 && (e3 - d3) >= 0 && (d5 - e5) >= 0)
    return b + ((e3 - d3) / ((e3 - d3) + (d5 - e5))) * (c - b);
  const double denom = va + vb + vc;
  if (!(std::fabs(denom) > 0)) {  // degenerate triangle: nearest of its edges
    auto seg = [&](const Vec3d& s, const Vec3d& t) {
      const Vec3d st = t - s;
      const double l = dot(st, st);
      const double u = l > 0 ? std::clamp(dot(p - s, st) / l, 0.0, 1.0) : 0.0;
      return s + u * st;
    };
    const Vec3d q[3] = {seg(a, b), seg(b, c), seg(c, a)};
    int best = 0;
    for (int i = 1; i < 3; ++i)
      if (dot(p - q[i], p - q[i]) < dot(p - q[best], p - q[best])) best = i;
    return q[best];
  }
  const double v = vb / denom, w = vc / denom;
  return a + v * ab + w * ac;
}

double point_triangle_distance2(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d q = closest_point_on_triangle(p, a, b, c);
  return dot(p - q, p - q);
}

TriangleTree::TriangleTree(std::vector<std::array<Vec3d, 3>> triangles)
    : TriangleTree(std::move(triangles), {}) {}

TriangleTree::TriangleTree(std::vector<std::array<Vec3d, 3>> triangles, std::vector<int> ids)
    : tris_(std::move(triangles)), ids_(std::move(ids)) {
  if (ids_.size() != tris_.size()) {
    ids_.resize(tris_.size());
    for (std::size_t i = 0; i < ids_.size(); ++i) ids_[i] = static_cast<int>(i);
  }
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
  auto centre = [axis](const std::array<Vec3d, 3>& t) {
    return t[0][axis] + t[1][axis] + t[2][axis];
  };
  // Sort a permutation, then apply it to the triangles and their ids together.
  std::vector<int> perm(end - begin);
  for (int i = begin; i < end; ++i) perm[i - begin] = i;
  std::nth_element(perm.begin(), perm.begin() + (mid - begin), perm.end(),
                   [&](int a, int b) { return centre(tris_[a]) < centre(tris_[b]); });
  std::vector<std::array<Vec3d, 3>> t(end - begin);
  std::vector<int> d(end - begin);
  for (int i = 0; i < end - begin; ++i) {
    t[i] = tris_[perm[i]];
    d[i] = ids_[perm[i]];
  }
  std::copy(t.begin(), t.end(), tris_.begin() + begin);
  std::copy(d.begin(), d.end(), ids_.begin() + begin);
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

void TriangleTree::query(int node, const Vec3d& p, ClosestPoint& best) const {
  const Node& n = nodes_[node];
  if (n.left < 0) {
    for (int i = n.begin; i < n.end; ++i) {
      const Vec3d q = closest_point_on_triangle(p, tris_[i][0], tris_[i][1], tris_[i][2]);
      const double d2 = dot(p - q, p - q);
      if (d2 < best.distance2) best = {q, d2, ids_[i]};
    }
    return;
  }
  const double best2 = best.distance2;
  const double dl = box_distance2(p, nodes_[n.left].lo, nodes_[n.left].hi);
  const double dr = box_distance2(p, nodes_[n.right].lo, nodes_[n.right].hi);
  const int first = dl <= dr ? n.left : n.right, second = dl <= dr ? n.right : n.left;
  const double d_first = std::min(dl, dr), d_second = std::max(dl, dr);
  if (d_first < best2) query(first, p, best);
  if (d_second < best.distance2) query(second, p, best);
}

ClosestPoint TriangleTree::closest(const Vec3d& p) const {
  ClosestPoint best;
  best.distance2 = std::numeric_limits<double>::infinity();
  if (!tris_.empty()) query(0, p, best);
  return best;
}

double TriangleTree::distance(const Vec3d& p) const {
  return std::sqrt(closest(p).distance2);
}

}  // namespace hexquant::extract_detail

namespace hexquant::extract_detail {
namespace {

/// A square [s0, s0 + size] x [t0, t0 + size] of one quad's parameter domain with its bound.
struct SubPatch {
  double upper;
  int quad;
  double s0, t0, size;
  bool operator<(const SubPatch& o) const { return upper < o.upper; }
};

Vec3d bilinear(const std::array<Vec3d, 4>& q, double s, double t) {
  return ((1 - s) * (1 - t)) * q[0] + (s * (1 - t)) * q[1] + (s * t) * q[2] + ((1 - s) * t) * q[3];
}

using Tri = std::array<Vec3d, 3>;

double tri_dist2(const Vec3d& p, const Tri& t) {
  return point_triangle_distance2(p, t[0], t[1], t[2]);
}

/// Max of the distance to t over the convex hull of pts (the distance to one triangle is convex,
/// so the maximum is at an extreme point); stops early once above `cap`.
double hull_max(const Vec3d* pts, int n, const Tri& t, double cap) {
  double m = 0;
  for (int j = 0; j < n && m < cap * cap; ++j) m = std::max(m, tri_dist2(pts[j], t));
  return std::sqrt(m);
}

/// Triangles a and b share an edge (two equal vertices): its endpoints.
bool shared_edge(const Tri& a, const Tri& b, Vec3d& e0, Vec3d& e1) {
  int found = 0;
  for (const Vec3d& p : a)
    for (const Vec3d& q : b)
      if (p == q) (found++ == 0 ? e0 : e1) = p;
  return found == 2;
}

/// Bound for two triangles sharing edge (e0, e1): a plane through the edge splits the hull of the
/// corners; each side is bounded by its own triangle's convex distance at the side's extreme
/// points (the corners on that side and the plane's crossings of the corner-to-corner segments).
double pair_bound(const Vec3d* c, const Tri& a, const Tri& b, const Vec3d& e0, const Vec3d& e1,
                  double cap) {
  const Vec3d na = cross(a[1] - a[0], a[2] - a[0]), nb = cross(b[1] - b[0], b[2] - b[0]);
  const double la = norm(na), lb = norm(nb);
  if (!(la > 0) || !(lb > 0)) return cap;
  const Vec3d n = (1.0 / la) * na + (1.0 / lb) * nb;
  Vec3d w = cross(e1 - e0, n);  // plane through the edge containing the mean normal
  if (!(norm(w) > 0)) return cap;
  // Side of a's apex is "a".
  double sa = 0;
  for (const Vec3d& p : a) sa += dot(p - e0, w);
  if (sa < 0) w = -w;
  Vec3d side_a[10], side_b[10];
  int na_pts = 0, nb_pts = 0;
  double h[4];
  for (int i = 0; i < 4; ++i) {
    h[i] = dot(c[i] - e0, w);
    if (h[i] >= 0) side_a[na_pts++] = c[i];
    if (h[i] <= 0) side_b[nb_pts++] = c[i];
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if ((h[i] > 0 && h[j] < 0) || (h[i] < 0 && h[j] > 0)) {
        const double t = h[i] / (h[i] - h[j]);
        const Vec3d x = c[i] + t * (c[j] - c[i]);
        side_a[na_pts++] = x;
        side_b[nb_pts++] = x;
      }
  return std::max(hull_max(side_a, na_pts, a, cap), hull_max(side_b, nb_pts, b, cap));
}

}  // namespace

HausdorffBound hausdorff_quads(const std::vector<std::array<Vec3d, 4>>& quads,
                               const TriangleTree& tree,
                               const std::vector<std::array<Vec3d, 3>>& triangles, double relative,
                               double absolute, std::int64_t max_evaluations) {
  HausdorffBound out;
  if (quads.empty() || tree.empty()) return out;
  // Upper bound of the distance over the sub-patch with parameter square (s0, t0, size), from its
  // corners and centre; updates the realized maximum `out.lower`.
  auto bound = [&](int qi, double s0, double t0, double size) {
    const auto& q = quads[qi];
    const Vec3d pts[5] = {bilinear(q, s0, t0), bilinear(q, s0 + size, t0),
                          bilinear(q, s0 + size, t0 + size), bilinear(q, s0, t0 + size),
                          bilinear(q, s0 + 0.5 * size, t0 + 0.5 * size)};
    int cand[5];
    double radius = 0, d_centre = 0;
    for (int i = 0; i < 5; ++i) {
      const ClosestPoint c = tree.closest(pts[i]);
      ++out.evaluations;
      cand[i] = c.triangle;
      const double d = std::sqrt(c.distance2);
      out.lower = std::max(out.lower, d);
      if (i < 4) radius = std::max(radius, norm(pts[i] - pts[4]));
      if (i == 4) d_centre = d;
    }
    // 1-Lipschitz: the sub-patch lies in the convex hull of its corners, within `radius` of the
    // centre.
    double ub = d_centre + radius;
    std::sort(cand, cand + 5);
    const int n = static_cast<int>(std::unique(cand, cand + 5) - cand);
    for (int k = 0; k < n; ++k)
      if (cand[k] >= 0) ub = std::min(ub, hull_max(pts, 4, triangles[cand[k]], ub));
    for (int k = 0; k < n; ++k)
      for (int l = k + 1; l < n; ++l) {
        if (cand[k] < 0) continue;
        Vec3d e0, e1;
        if (shared_edge(triangles[cand[k]], triangles[cand[l]], e0, e1))
          ub = std::min(ub, pair_bound(pts, triangles[cand[k]], triangles[cand[l]], e0, e1, ub));
      }
    return ub;
  };
  std::vector<SubPatch> heap;
  heap.reserve(quads.size());
  for (int qi = 0; qi < static_cast<int>(quads.size()); ++qi)
    heap.push_back({bound(qi, 0, 0, 1), qi, 0, 0, 1});
  std::make_heap(heap.begin(), heap.end());
  auto gap_ok = [&](double ub) {
    return ub <= out.lower + std::max(relative * out.lower, absolute);
  };
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const SubPatch top = heap.back();
    heap.pop_back();
    if (gap_ok(top.upper)) {
      out.upper = std::max(top.upper, out.lower);
      return out;
    }
    if (out.evaluations >= max_evaluations) {
      out.upper = top.upper;
      out.converged = false;
      return out;
    }
    const double h = 0.5 * top.size;
    for (int c = 0; c < 4; ++c) {
      const double s0 = top.s0 + (c & 1) * h, t0 = top.t0 + (c >> 1) * h;
      heap.push_back({bound(top.quad, s0, t0, h), top.quad, s0, t0, h});
      std::push_heap(heap.begin(), heap.end());
    }
  }
  out.upper = out.lower;
  return out;
}

}  // namespace hexquant::extract_detail
