// SPDX-License-Identifier: MIT
// The input surface a hex mesh must stay on: boundary triangles and interior feature faces,
// split into patches by the feature curves; projections per patch and per curve; the vertex
// classification of hexopt.md §4.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "optimize/detail.h"

namespace hexquant {
namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

/// Patches, curves and corners from triangles + curve edges; `crease_type` (optional, per curve
/// edge: 1 convex, 3 concave, 0 other) marks corners where the crease type changes.
void finish_reference(SurfaceReference& ref, const std::vector<int>& crease_type,
                      const std::vector<char>& marked_corner) {
  const int nt = static_cast<int>(ref.triangles.size());
  const int np = static_cast<int>(ref.points.size());
  std::vector<std::uint64_t> curve_keys;
  for (const auto& e : ref.curve_edges) curve_keys.push_back(edge_key(e[0], e[1]));
  std::vector<int> order(curve_keys.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return curve_keys[a] < curve_keys[b]; });
  auto is_curve = [&](int a, int b) {
    const std::uint64_t k = edge_key(a, b);
    auto it = std::lower_bound(order.begin(), order.end(), k,
                               [&](int i, std::uint64_t key) { return curve_keys[i] < key; });
    return it != order.end() && curve_keys[*it] == k;
  };
  // Patches: triangles joined across edges that are not curve edges and have exactly 2
  // triangles.
  std::vector<std::pair<std::uint64_t, int>> tri_edges;
  tri_edges.reserve(3 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      tri_edges.push_back({edge_key(ref.triangles[t][k], ref.triangles[t][(k + 1) % 3]), t});
  std::sort(tri_edges.begin(), tri_edges.end());
  std::vector<int> parent(nt);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < tri_edges.size();) {
    std::size_t j = i;
    while (j < tri_edges.size() && tri_edges[j].first == tri_edges[i].first) ++j;
    const int a = static_cast<int>(tri_edges[i].first >> 32);
    const int b = static_cast<int>(tri_edges[i].first & 0xffffffffu);
    if (j - i == 2 && !is_curve(a, b))
      parent[find_root(parent, tri_edges[i].second)] = find_root(parent, tri_edges[i + 1].second);
    i = j;
  }
  ref.triangle_patch.assign(nt, -1);
  std::vector<int> patch_of_root(nt, -1);
  ref.n_patches = 0;
  for (int t = 0; t < nt; ++t) {
    const int r = find_root(parent, t);
    if (patch_of_root[r] < 0) patch_of_root[r] = ref.n_patches++;
    ref.triangle_patch[t] = patch_of_root[r];
  }
  // Corners: curve-graph degree != 2, marked vertices, crease type changes.
  std::vector<std::vector<int>> at(np);
  for (int e = 0; e < static_cast<int>(ref.curve_edges.size()); ++e) {
    at[ref.curve_edges[e][0]].push_back(e);
    at[ref.curve_edges[e][1]].push_back(e);
  }
  std::vector<char> corner(np, 0);
  for (int v = 0; v < np; ++v) {
    if (!marked_corner.empty() && marked_corner[v]) corner[v] = 1;
    if (!at[v].empty() && at[v].size() != 2) corner[v] = 1;
    if (at[v].size() == 2 && !crease_type.empty() && crease_type[at[v][0]] != crease_type[at[v][1]])
      corner[v] = 1;
  }
  ref.corners.clear();
  for (int v = 0; v < np; ++v)
    if (corner[v]) ref.corners.push_back(v);
  // Curves: chains of curve edges between corners (or cycles).
  ref.edge_curve.assign(ref.curve_edges.size(), -1);
  ref.n_curves = 0;
  for (int e0 = 0; e0 < static_cast<int>(ref.curve_edges.size()); ++e0) {
    if (ref.edge_curve[e0] >= 0) continue;
    const int c = ref.n_curves++;
    std::vector<int> stack{e0};
    ref.edge_curve[e0] = c;
    while (!stack.empty()) {
      const int e = stack.back();
      stack.pop_back();
      for (int end = 0; end < 2; ++end) {
        const int v = ref.curve_edges[e][end];
        if (corner[v]) continue;
        for (int f : at[v])
          if (ref.edge_curve[f] < 0) {
            ref.edge_curve[f] = c;
            stack.push_back(f);
          }
      }
    }
  }
  ref.lo = {1e300, 1e300, 1e300};
  ref.hi = {-1e300, -1e300, -1e300};
  for (const auto& t : ref.triangles)
    for (int v : t)
      for (int k = 0; k < 3; ++k) {
        ref.lo[k] = std::min(ref.lo[k], ref.points[v][k]);
        ref.hi[k] = std::max(ref.hi[k], ref.points[v][k]);
      }
  if (ref.triangles.empty()) ref.lo = ref.hi = {0, 0, 0};
}

}  // namespace

SurfaceReference surface_reference(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& m = pm.mesh;
  SurfaceReference ref;
  ref.points = m.positions();
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!m.is_boundary_face(f)) continue;
    ref.triangles.push_back(m.halfface_vertices(2 * f));
    ref.triangle_interior.push_back(0);
  }
  if (pm.has_features) {
    for (int f = 0; f < m.n_faces(); ++f) {
      if (m.is_boundary_face(f) || !pm.feature_face[f]) continue;
      ref.triangles.push_back(m.face_vertices(f));
      ref.triangle_interior.push_back(1);
    }
  }
  std::vector<int> count(m.n_edges(), 0);
  for (const auto& t : ref.triangles)
    for (int k = 0; k < 3; ++k) ++count[m.find_edge(t[k], t[(k + 1) % 3])];
  std::vector<int> crease_type;
  for (int e = 0; e < m.n_edges(); ++e) {
    const bool feature = pm.has_features && pm.feature_edge[e];
    const bool junction = count[e] > 0 && count[e] != 2;
    const bool crease =
        e < static_cast<int>(pa.edges.size()) && pa.edges[e].boundary && pa.edges[e].singular;
    if (!feature && !junction && !crease) continue;
    ref.curve_edges.push_back(m.edge_vertices(e));
    crease_type.push_back(crease ? pa.edges[e].quarter_turns : 0);
  }
  std::vector<char> marked;
  if (pm.has_features) marked = pm.feature_vertex;
  for (int t = 0; t < m.n_tets(); ++t) {
    const Tet& v = m.tet(t);
    ref.volume += det3(m.position(v[1]) - m.position(v[0]), m.position(v[2]) - m.position(v[0]),
                       m.position(v[3]) - m.position(v[0])) /
                  6.0;
  }
  finish_reference(ref, crease_type, marked);
  return ref;
}

SurfaceReference surface_reference_of(const HexMesh& m) {
  const optimize_detail::HexTopology topo = optimize_detail::hex_topology(m);
  SurfaceReference ref;
  ref.points = m.vertices;
  for (const auto& q : topo.boundary_quads) {
    ref.triangles.push_back({q[0], q[1], q[2]});
    ref.triangles.push_back({q[0], q[2], q[3]});
    ref.triangle_interior.push_back(0);
    ref.triangle_interior.push_back(0);
  }
  for (std::size_t e = 0; e < topo.edges.size(); ++e)
    if (topo.edge_boundary[e] && topo.edge_hexes[e] != 2) ref.curve_edges.push_back(topo.edges[e]);
  for (int h = 0; h < m.n_hexes(); ++h) ref.volume += hex_volume(hex_corners(m, h));
  finish_reference(ref, {}, {});
  return ref;
}

}  // namespace hexquant

namespace hexquant::optimize_detail {

const char* to_string(VertexKind k) {
  switch (k) {
    case VertexKind::Interior:
      return "interior";
    case VertexKind::Surface:
      return "surface";
    case VertexKind::Feature:
      return "feature";
    case VertexKind::Corner:
      return "corner";
    case VertexKind::Fixed:
      return "fixed";
  }
  return "?";
}

namespace {

TriangleTree tree_of(const SurfaceReference& ref, const std::vector<int>& tris) {
  std::vector<std::array<Vec3d, 3>> t;
  t.reserve(tris.size());
  for (int i : tris)
    t.push_back({ref.points[ref.triangles[i][0]], ref.points[ref.triangles[i][1]],
                 ref.points[ref.triangles[i][2]]});
  return TriangleTree(std::move(t), tris);
}

TriangleTree segment_tree(const SurfaceReference& ref, const std::vector<int>& edges) {
  std::vector<std::array<Vec3d, 3>> t;
  t.reserve(edges.size());
  for (int e : edges) {
    const Vec3d& a = ref.points[ref.curve_edges[e][0]];
    const Vec3d& b = ref.points[ref.curve_edges[e][1]];
    t.push_back({a, b, b});
  }
  return TriangleTree(std::move(t), edges);
}

}  // namespace

SurfaceProjector::SurfaceProjector(const SurfaceReference& ref)
    : ref_(ref), boundary_({}), interior_({}), curves_({}), corners_({}) {
  std::vector<std::vector<int>> by_patch(ref.n_patches), by_curve(ref.n_curves);
  std::vector<int> bnd, inner, all_edges;
  for (int t = 0; t < static_cast<int>(ref.triangles.size()); ++t) {
    by_patch[ref.triangle_patch[t]].push_back(t);
    (ref.triangle_interior[t] ? inner : bnd).push_back(t);
  }
  for (int e = 0; e < static_cast<int>(ref.curve_edges.size()); ++e) {
    by_curve[ref.edge_curve[e]].push_back(e);
    all_edges.push_back(e);
  }
  for (const auto& p : by_patch) patch_trees_.push_back(tree_of(ref, p));
  for (const auto& c : by_curve) curve_trees_.push_back(segment_tree(ref, c));
  boundary_ = tree_of(ref, bnd);
  interior_ = tree_of(ref, inner);
  curves_ = segment_tree(ref, all_edges);
  std::vector<std::array<Vec3d, 3>> cp;
  std::vector<int> ids;
  for (int i = 0; i < static_cast<int>(ref.corners.size()); ++i) {
    const Vec3d& p = ref.points[ref.corners[i]];
    cp.push_back({p, p, p});
    ids.push_back(i);
  }
  corners_ = TriangleTree(std::move(cp), std::move(ids));
  boundary_tris_.resize(ref.triangles.size());
  for (int t = 0; t < static_cast<int>(ref.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) boundary_tris_[t][k] = ref.points[ref.triangles[t][k]];
}

ClosestPoint SurfaceProjector::on_patch(int patch, const Vec3d& p) const {
  return patch_trees_[patch].closest(p);
}
ClosestPoint SurfaceProjector::on_curve(int curve, const Vec3d& p) const {
  return curve_trees_[curve].closest(p);
}
ClosestPoint SurfaceProjector::on_boundary(const Vec3d& p) const {
  return boundary_.closest(p);
}
ClosestPoint SurfaceProjector::on_interior_feature(const Vec3d& p) const {
  return interior_.closest(p);
}
ClosestPoint SurfaceProjector::on_any_curve(const Vec3d& p) const {
  return curves_.closest(p);
}
ClosestPoint SurfaceProjector::on_corner(const Vec3d& p) const {
  return corners_.closest(p);
}

Vec3d SurfaceProjector::triangle_normal(int t) const {
  const auto& v = ref_.triangles[t];
  const Vec3d n =
      cross(ref_.points[v[1]] - ref_.points[v[0]], ref_.points[v[2]] - ref_.points[v[0]]);
  const double l = norm(n);
  return l > 0 ? (1.0 / l) * n : Vec3d{0, 0, 0};
}

Vec3d SurfaceProjector::curve_direction(int edge) const {
  const Vec3d d = ref_.points[ref_.curve_edges[edge][1]] - ref_.points[ref_.curve_edges[edge][0]];
  const double l = norm(d);
  return l > 0 ? (1.0 / l) * d : Vec3d{0, 0, 0};
}

std::vector<VertexClass> classify_vertices(const HexMesh& m, const HexTopology& topo,
                                           const SurfaceProjector& proj, double tol) {
  const SurfaceReference& ref = proj.reference();
  const double tol2 = tol * tol;
  std::vector<VertexClass> cls(m.n_vertices());
  const bool interior_features =
      std::find(ref.triangle_interior.begin(), ref.triangle_interior.end(), 1) !=
      ref.triangle_interior.end();
  for (int v = 0; v < m.n_vertices(); ++v) {
    const Vec3d& p = m.vertices[v];
    VertexClass& c = cls[v];
    const bool bnd = topo.boundary_vertex[v] != 0;
    if (!bnd && !interior_features) continue;  // interior vertex, no interior features
    if (proj.on_corner(p).distance2 <= tol2) {
      c.kind = VertexKind::Corner;
      continue;
    }
    const ClosestPoint cc = proj.on_any_curve(p);
    if (cc.triangle >= 0 && cc.distance2 <= tol2) {
      c.kind = VertexKind::Feature;
      c.curve = ref.edge_curve[cc.triangle];
      continue;
    }
    if (!bnd) {
      const ClosestPoint ci = proj.on_interior_feature(p);
      if (ci.triangle >= 0 && ci.distance2 <= tol2) {
        c.kind = VertexKind::Surface;
        c.patch = ref.triangle_patch[ci.triangle];
      }
      continue;
    }
    const int crease = topo.crease_degree[v];
    if (crease != 0 && crease != 2) {
      c.kind = VertexKind::Fixed;
      continue;
    }
    if (crease == 2) {
      double shortest = 1e300;
      for (auto [it, end] = topo.neighbors_of(v); it != end; ++it)
        shortest = std::min(shortest, norm(m.vertices[*it] - p));
      if (cc.triangle >= 0 && std::sqrt(cc.distance2) <= 0.5 * shortest) {
        c.kind = VertexKind::Feature;
        c.curve = ref.edge_curve[cc.triangle];
      } else {
        c.kind = VertexKind::Fixed;
      }
      continue;
    }
    const ClosestPoint cb = proj.on_boundary(p);
    if (cb.triangle < 0) {
      c.kind = VertexKind::Fixed;
      continue;
    }
    c.kind = VertexKind::Surface;
    c.patch = ref.triangle_patch[cb.triangle];
  }
  return cls;
}

ClosestPoint project(const SurfaceProjector& proj, const VertexClass& c, const Vec3d& p) {
  if (c.kind == VertexKind::Surface) return proj.on_patch(c.patch, p);
  if (c.kind == VertexKind::Feature) return proj.on_curve(c.curve, p);
  return {p, 0, -1};
}

namespace {

Rational dotq(const Vec3Q& a, const Vec3Q& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

Vec3Q q_of(const Vec3d& p) {
  return {from_double(p[0]), from_double(p[1]), from_double(p[2])};
}

// Exact closest point (Ericson's Voronoi-region test in rationals).
Vec3Q closest_exact(const Vec3Q& p, const Vec3Q& a, const Vec3Q& b, const Vec3Q& c) {
  const Vec3Q ab = b - a, ac = c - a, ap = p - a;
  const Rational d1 = dotq(ab, ap), e1 = dotq(ac, ap);
  if (sgn(d1) <= 0 && sgn(e1) <= 0) return a;
  const Vec3Q bp = p - b;
  const Rational d3 = dotq(ab, bp), e3 = dotq(ac, bp);
  if (sgn(d3) >= 0 && e3 <= d3) return b;
  const Rational vc = d1 * e3 - d3 * e1;
  if (sgn(vc) <= 0 && sgn(d1) >= 0 && sgn(d3) <= 0) return a + Rational(d1 / (d1 - d3)) * ab;
  const Vec3Q cp = p - c;
  const Rational d5 = dotq(ab, cp), e5 = dotq(ac, cp);
  if (sgn(e5) >= 0 && d5 <= e5) return c;
  const Rational vb = d5 * e1 - d1 * e5;
  if (sgn(vb) <= 0 && sgn(e1) >= 0 && sgn(e5) <= 0) return a + Rational(e1 / (e1 - e5)) * ac;
  const Rational va = d3 * e5 - d5 * e3;
  if (sgn(va) <= 0 && e3 - d3 >= 0 && d5 - e5 >= 0)
    return b + Rational((e3 - d3) / ((e3 - d3) + (d5 - e5))) * (c - b);
  const Rational denom = va + vb + vc;
  if (sgn(denom) == 0) {  // degenerate (collinear) triangle: nearest of its edges
    auto seg = [&](const Vec3Q& s, const Vec3Q& t) {
      const Vec3Q st = t - s;
      const Rational l = dotq(st, st);
      if (sgn(l) == 0) return s;
      Rational u = dotq(p - s, st) / l;
      if (u < 0) u = 0;
      if (u > 1) u = 1;
      return s + u * st;
    };
    Vec3Q best = seg(a, b);
    for (const Vec3Q& q : {seg(b, c), seg(c, a)})
      if (dotq(p - q, p - q) < dotq(p - best, p - best)) best = q;
    return best;
  }
  return a + Rational(vb / denom) * ab + Rational(vc / denom) * ac;
}

}  // namespace

bool within_distance_exact(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c,
                           double tol2) {
  // Filter: a point of the closed triangle within the tolerance decides "yes". The double closest
  // point's barycentric coordinates are clamped into the triangle, so x = a + v (b - a) + w (c - a)
  // is in it up to the rounding of 1 - v (u |c - a|); |p - x| is evaluated with an error below
  // 16u (|p| + |a| + |b - a| + |c - a|) (a few operations on values bounded by that sum).
  {
    const Vec3d q = extract_detail::closest_point_on_triangle(p, a, b, c);
    const Vec3d e1 = b - a, e2 = c - a, r = q - a;
    const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2);
    const double det = g11 * g22 - g12 * g12;
    if (det > 0) {
      const double r1 = dot(r, e1), r2 = dot(r, e2);
      const double v = std::clamp((g22 * r1 - g12 * r2) / det, 0.0, 1.0);
      const double w = std::clamp((g11 * r2 - g12 * r1) / det, 0.0, 1.0 - v);
      const Vec3d x = a + v * e1 + w * e2;
      const double scale = norm(p) + norm(a) + std::sqrt(g11) + std::sqrt(g22);
      const double d = norm(p - x) + 2e-15 * scale;
      if (std::isfinite(d) && d * d <= tol2) return true;
    }
  }
  const Vec3Q pq = q_of(p);
  const Vec3Q q = closest_exact(pq, q_of(a), q_of(b), q_of(c));
  const Vec3Q d = pq - q;
  return dotq(d, d) <= from_double(tol2);
}

}  // namespace hexquant::optimize_detail
