// SPDX-License-Identifier: MIT
#include "extract/distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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
    const int max_id = *std::max_element(ids_.begin(), ids_.end());
    if (max_id >= 0 && max_id < (1 << 30)) {
      position_of_id_.assign(static_cast<std::size_t>(max_id) + 1, -1);
      for (int i = 0; i < static_cast<int>(ids_.size()); ++i)
        if (ids_[i] >= 0) position_of_id_[ids_[i]] = i;
    }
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

ClosestPoint TriangleTree::closest(const Vec3d& p, int hint) const {
  ClosestPoint best;
  best.distance2 = std::numeric_limits<double>::infinity();
  if (tris_.empty()) return best;
  if (hint >= 0 && hint < static_cast<int>(position_of_id_.size()) && position_of_id_[hint] >= 0) {
    const auto& t = tris_[position_of_id_[hint]];
    const Vec3d q = closest_point_on_triangle(p, t[0], t[1], t[2]);
    best = {q, dot(p - q, p - q), hint};
  }
  query(0, p, best);
  return best;
}

double TriangleTree::distance(const Vec3d& p) const {
  return std::sqrt(closest(p).distance2);
}

}  // namespace hexquant::extract_detail

namespace hexquant::extract_detail {
namespace {

/// A distance query's answer at one sample point.
struct Sample {
  double d = 0;
  int tri = -1;
};

/// A square [s0, s0 + size] x [t0, t0 + size] of one quad's parameter domain with its bound and
/// its samples (corners 00, 10, 11, 01, then the centre).
struct SubPatch {
  double upper = 0;
  int quad = 0;
  double s0 = 0, t0 = 0, size = 1;
  Sample smp[5];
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

/// The star of each triangle vertex (vertices identified by equal coordinates), for the bound
/// near a vertex of a flat region: if the star lies within `delta` of a plane through the vertex
/// and its projection covers the disc of radius `radius` around the vertex (the projected fan
/// turns once around it), every point q whose projection is in that disc is within
/// |dist(q, plane)| + delta of the star.
struct TriangleStars {
  std::vector<Vec3d> point;                 // unique vertices
  std::vector<std::array<int, 3>> corner;   // per triangle: vertex ids
  std::vector<Vec3d> normal;                // unit, per vertex (zero if unusable)
  std::vector<double> delta, radius;        // per vertex

  explicit TriangleStars(const std::vector<Tri>& tris) {
    std::vector<std::pair<std::array<double, 3>, int>> keys;
    keys.reserve(3 * tris.size());
    for (int t = 0; t < static_cast<int>(tris.size()); ++t)
      for (int k = 0; k < 3; ++k) keys.push_back({tris[t][k].c, 3 * t + k});
    std::sort(keys.begin(), keys.end());
    corner.resize(tris.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (i == 0 || keys[i].first != keys[i - 1].first) point.push_back(tris[keys[i].second / 3][keys[i].second % 3]);
      corner[keys[i].second / 3][keys[i].second % 3] = static_cast<int>(point.size()) - 1;
    }
    const int nv = static_cast<int>(point.size());
    std::vector<std::vector<int>> star(nv);
    for (int t = 0; t < static_cast<int>(tris.size()); ++t)
      for (int k = 0; k < 3; ++k) star[corner[t][k]].push_back(t);
    normal.assign(nv, {0, 0, 0});
    delta.assign(nv, 0);
    radius.assign(nv, 0);
    for (int v = 0; v < nv; ++v) {
      Vec3d n{0, 0, 0};
      for (int t : star[v]) n += cross(tris[t][1] - tris[t][0], tris[t][2] - tris[t][0]);
      const double ln = norm(n);
      if (!(ln > 0)) continue;
      n = (1.0 / ln) * n;
      const Vec3d& o = point[v];
      // Projected fan: each triangle contributes the angle at v between its two other corners;
      // they must be consistently oriented and sum to one full turn.
      double turn = 0, d = 0, r = 1e300;
      bool ok = true;
      for (int t : star[v]) {
        int k = 0;
        while (corner[t][k] != v) ++k;
        const Vec3d a = tris[t][(k + 1) % 3] - o, b = tris[t][(k + 2) % 3] - o;
        const Vec3d pa = a - dot(a, n) * n, pb = b - dot(b, n) * n;
        const double sn = dot(cross(pa, pb), n), cs = dot(pa, pb);
        if (!(sn > 0)) ok = false;
        turn += std::atan2(sn, cs);
        d = std::max({d, std::fabs(dot(a, n)), std::fabs(dot(b, n))});
        // Distance from v to the projected link segment (pa, pb).
        const Vec3d e = pb - pa;
        const double l = dot(e, e);
        const double u = l > 0 ? std::clamp(-dot(pa, e) / l, 0.0, 1.0) : 0.0;
        r = std::min(r, norm(pa + u * e));
      }
      if (!ok || std::fabs(turn - 2 * std::numbers::pi) > 1e-9) continue;
      normal[v] = n;
      delta[v] = d;
      radius[v] = r;
    }
  }

  /// Bound on the distance to the soup over the hull of c[0..3] from the star of v, or infinity.
  double bound(int v, const Vec3d* c) const {
    if (!(radius[v] > 0)) return 1e300;
    const Vec3d& n = normal[v];
    double h = 0;
    for (int i = 0; i < 4; ++i) {
      const Vec3d x = c[i] - point[v];
      const double z = dot(x, n);
      // Projected distance below the radius, with a relative margin for rounding.
      if (norm(x - z * n) >= (1 - 1e-9) * radius[v]) return 1e300;
      h = std::max(h, std::fabs(z));
    }
    return h + delta[v];
  }
};

std::shared_ptr<const TriangleStars> triangle_stars(
    const std::vector<std::array<Vec3d, 3>>& triangles) {
  return std::make_shared<const TriangleStars>(triangles);
}

HausdorffBound hausdorff_quads(const std::vector<std::array<Vec3d, 4>>& quads,
                               const TriangleTree& tree,
                               const std::vector<std::array<Vec3d, 3>>& triangles, double relative,
                               double absolute, std::int64_t max_evaluations) {
  if (quads.empty() || tree.empty()) return {};
  const TriangleStars stars(triangles);
  return hausdorff_quads(quads, tree, triangles, stars, relative, absolute, max_evaluations);
}

HausdorffBound hausdorff_quads(const std::vector<std::array<Vec3d, 4>>& quads,
                               const TriangleTree& tree,
                               const std::vector<std::array<Vec3d, 3>>& triangles,
                               const TriangleStars& stars, double relative, double absolute,
                               std::int64_t max_evaluations) {
  HausdorffBound out;
  if (quads.empty() || tree.empty()) return out;
  // One distance query (the realized maximum `out.lower` is updated).
  auto eval = [&](const Vec3d& p, Sample& smp, int hint) {
    const ClosestPoint c = tree.closest(p, hint);
    ++out.evaluations;
    smp.d = std::sqrt(c.distance2);
    smp.tri = c.triangle;
    out.lower = std::max(out.lower, smp.d);
  };
  // Upper bound of the distance over a sub-patch from its corners and centre (samples 0-3 the
  // corners in cyclic order, 4 the centre).
  auto bound = [&](const Vec3d* pts, const Sample* smp) {
    double radius = 0;
    for (int i = 0; i < 4; ++i) radius = std::max(radius, norm(pts[i] - pts[4]));
    // 1-Lipschitz: the sub-patch lies in the convex hull of its corners, within `radius` of the
    // centre.
    double ub = smp[4].d + radius;
    int cand[5];
    for (int i = 0; i < 5; ++i) cand[i] = smp[i].tri;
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
    for (int k = 0; k < n; ++k)
      if (cand[k] >= 0)
        for (int v : stars.corner[cand[k]]) ub = std::min(ub, stars.bound(v, pts));
    return ub;
  };
  auto make = [&](int qi, double s0, double t0, double size, const Sample* known, int known_mask) {
    SubPatch sp;
    sp.quad = qi;
    sp.s0 = s0;
    sp.t0 = t0;
    sp.size = size;
    const auto& q = quads[qi];
    const double ps[5][2] = {{s0, t0}, {s0 + size, t0}, {s0 + size, t0 + size}, {s0, t0 + size},
                             {s0 + 0.5 * size, t0 + 0.5 * size}};
    Vec3d pts[5];
    for (int i = 0; i < 5; ++i) {
      pts[i] = bilinear(q, ps[i][0], ps[i][1]);
      if (known_mask & (1 << i)) {
        sp.smp[i] = known[i];
      } else {
        eval(pts[i], sp.smp[i], known_mask ? known[0].tri : (i > 0 ? sp.smp[0].tri : -1));
      }
    }
    sp.upper = bound(pts, sp.smp);
    return sp;
  };
  std::vector<SubPatch> heap;
  heap.reserve(quads.size());
  for (int qi = 0; qi < static_cast<int>(quads.size()); ++qi)
    heap.push_back(make(qi, 0, 0, 1, nullptr, 0));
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
    // Children reuse the parent's corners and centre; the four edge midpoints are shared.
    const double h = 0.5 * top.size, s0 = top.s0, t0 = top.t0;
    const auto& q = quads[top.quad];
    Sample mid[4];  // bottom, right, top, left edge midpoints
    const double mp[4][2] = {{s0 + h, t0}, {s0 + 2 * h, t0 + h}, {s0 + h, t0 + 2 * h}, {s0, t0 + h}};
    for (int i = 0; i < 4; ++i) eval(bilinear(q, mp[i][0], mp[i][1]), mid[i], top.smp[4].tri);
    const Sample* c = top.smp;  // 0-3 corners (00, 10, 11, 01), 4 centre
    const Sample kids[4][4] = {{c[0], mid[0], c[4], mid[3]},
                               {mid[0], c[1], mid[1], c[4]},
                               {c[4], mid[1], c[2], mid[2]},
                               {mid[3], c[4], mid[2], c[3]}};
    const double origin[4][2] = {{s0, t0}, {s0 + h, t0}, {s0 + h, t0 + h}, {s0, t0 + h}};
    for (int k = 0; k < 4; ++k) {
      heap.push_back(make(top.quad, origin[k][0], origin[k][1], h, kids[k], 0xf));
      std::push_heap(heap.begin(), heap.end());
    }
  }
  out.upper = out.lower;
  return out;
}

}  // namespace hexquant::extract_detail
