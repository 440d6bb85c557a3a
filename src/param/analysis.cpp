// SPDX-License-Identifier: MIT
// Exact derived structure of a parametrized tet mesh: transitions, orientation, boundary
// alignment, singular edges (by exact winding count), singular nodes and links.
#include <algorithm>
#include <array>
#include <cmath>

#include "core/predicates.h"
#include "param/param.h"

namespace hexquant {
namespace {

// ---------------------------------------------------------------------------------------------
// Transitions

bool all_finite(const Vec3d& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// True if R a_i + t == b_i exactly for i = 0, 1, 2 with t = b_0 - R a_0; writes t.
bool verify_rotation(Rotation r, const Vec3Q* const a[3], const Vec3Q* const b[3], Vec3Q& t) {
  t = *b[0] - r.apply(*a[0]);
  Rational tmp;
  for (int i = 1; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      const Rational& src = (*a[i])[r.axis(k)];
      if (r.sign(k) > 0) {
        tmp = src + t[k];
      } else {
        tmp = t[k] - src;
      }
      if (tmp != (*b[i])[k]) return false;
    }
  }
  return true;
}

}  // namespace

bool face_transition(const ParamMesh& pm, int f, Transition& out) {
  const TetMesh& m = pm.mesh;
  const int ta = m.halfface_tet(2 * f), tb = m.halfface_tet(2 * f + 1);
  out = Transition::identity();
  if (tb < 0) return true;
  const auto& fv = m.face_vertices(f);
  const Vec3Q* a[3];
  const Vec3Q* b[3];
  Vec3d ad[3], bd[3];
  bool same = true;
  for (int k = 0; k < 3; ++k) {
    const int la = m.local_vertex(ta, fv[k]), lb = m.local_vertex(tb, fv[k]);
    a[k] = &pm.param(ta, la);
    b[k] = &pm.param(tb, lb);
    ad[k] = pm.param_d(ta, la);
    bd[k] = pm.param_d(tb, lb);
    same = same && *a[k] == *b[k];
  }
  if (same) return true;
  // Double residuals only order and prune the candidates: an exactly valid rotation has a residual
  // below 4e-16 times the coordinate magnitudes (conversion and subtraction errors), far below the
  // 1e-12 cut, so pruning never drops it. The verdict is always the exact check.
  bool finite = true;
  double scale = 0;
  for (int k = 0; k < 3; ++k) {
    finite = finite && all_finite(ad[k]) && all_finite(bd[k]);
    for (int c = 0; c < 3; ++c) scale += std::fabs(ad[k][c]) + std::fabs(bd[k][c]);
  }
  std::array<std::pair<double, int>, 24> cand;
  for (int r = 0; r < 24; ++r) {
    const Rotation rot = Rotation::from_index(r);
    double res = 0;
    for (int i = 1; i < 3; ++i) {
      const Vec3d da = rot.apply(ad[i] - ad[0]);
      const Vec3d db = bd[i] - bd[0];
      for (int c = 0; c < 3; ++c) res += std::fabs(da[c] - db[c]);
    }
    cand[r] = {finite ? res : 0.0, r};
  }
  std::sort(cand.begin(), cand.end());
  const double cut = 1e-12 * scale + 1e-300;
  Vec3Q t;
  for (const auto& [res, r] : cand) {
    if (finite && res > cut) break;
    if (verify_rotation(Rotation::from_index(r), a, b, t)) {
      out = {Rotation::from_index(r), t};
      return true;
    }
  }
  return false;
}

Transition ParamAnalysis::transition(int h) const {
  const auto it = transitions.find(h >> 1);
  if (it == transitions.end()) return Transition::identity();
  return (h & 1) ? it->second.inverse() : it->second;
}

Rotation ParamAnalysis::rotation(int h) const {
  const int r = face_rotation[h >> 1];
  if (r <= 0) return Rotation::identity();
  const Rotation rot = Rotation::from_index(r);
  return (h & 1) ? rot.inverse() : rot;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Singular edges by exact winding count.
//
// Around edge a -> b, the wing vector of a face is (third vertex - a). All wings are rotated into
// the chart of the first tet and projected along d = b - a onto the coordinate plane orthogonal to
// axis k (d_k != 0). With positively oriented tets each step between consecutive wings turns
// counter-clockwise by less than pi, so the number of half-open quadrant boundaries crossed, Q,
// counts the total dihedral angle in quarter turns whenever that angle is a multiple of pi/2 and
// the end wing is the start wing turned by that angle (see the cases in classify_edge).

struct Wing {
  const Vec3Q* x;   // third vertex
  const Vec3Q* a;   // edge origin
  const Vec3d* xd;  // their double conversions (mpq_get_d of *x, *a: the filter's inputs)
  const Vec3d* ad;
  Rotation r;  // into the first tet's chart
};

// -1, 0, 1 as x < y, x == y, x > y (mpq_cmp only promises the sign of its result).
int cmp_sign(const Rational& x, const Rational& y) {
  const int s = cmp(x, y);
  return (s > 0) - (s < 0);
}

// Sign of component c of r(x - a).
int wing_sign(const Wing& w, int c) {
  const int s = cmp((*w.x)[w.r.axis(c)], (*w.a)[w.r.axis(c)]);
  if (s == 0) return 0;
  return (s > 0 ? 1 : -1) * w.r.sign(c);
}

// Exact sign of w_j d_k - d_j w_k for the wing w, with a double filter (error of the converted
// inputs and the products is below 3e-15 of the magnitude sum; the cut is 1e-13). The inputs are
// the wing's cached conversions (the same values mpq_get_d gives, converted once per analysis
// instead of once per use).
int cross_sign(const Wing& w, const Vec3Q& d, const Vec3d& dd, int j, int k) {
  const int aj = w.r.axis(j), ak = w.r.axis(k);
  const double xj = (*w.xd)[aj], xa = (*w.ad)[aj];
  const double yk = (*w.xd)[ak], ya = (*w.ad)[ak];
  const double wj = w.r.sign(j) * (xj - xa), wk = w.r.sign(k) * (yk - ya);
  const double val = wj * dd[k] - dd[j] * wk;
  const double mag = (std::fabs(xj) + std::fabs(xa)) * std::fabs(dd[k]) +
                     std::fabs(dd[j]) * (std::fabs(yk) + std::fabs(ya));
  if (std::isfinite(val) && std::isfinite(mag) && mag > 1e-200) {
    if (val > 1e-13 * mag) return 1;
    if (val < -1e-13 * mag) return -1;
  }
  // Exact: the signs of the two products w_j d_k and d_j w_k decide unless both are non-zero
  // with the same sign (the filter fails mostly on exactly vanishing terms: wings and edges in
  // iso-planes), so the rational difference is formed only then.
  const int sj = cmp_sign((*w.x)[aj], (*w.a)[aj]) * w.r.sign(j);
  const int sk = cmp_sign((*w.x)[ak], (*w.a)[ak]) * w.r.sign(k);
  const int first = sj * sgn(d[k]), second = sgn(d[j]) * sk;
  if (first == 0) return -second;
  if (second == 0 || first != second) return first;
  Rational ej = (*w.x)[aj] - (*w.a)[aj];
  Rational ek = (*w.x)[ak] - (*w.a)[ak];
  if (w.r.sign(j) < 0) ej = -ej;
  if (w.r.sign(k) < 0) ek = -ek;
  const Rational e = ej * d[k] - d[j] * ek;
  return sgn(e);
}

struct Projected {
  int p = 0, q = 0;  // signs of the 2D coordinates
};

// Half-open quadrants: 0 = {p > 0, q >= 0}, 1 = {p <= 0, q > 0}, 2 = {p < 0, q <= 0},
// 3 = {p >= 0, q < 0}.
int quadrant(const Projected& s) {
  if (s.p > 0 && s.q >= 0) return 0;
  if (s.p <= 0 && s.q > 0) return 1;
  if (s.p < 0 && s.q <= 0) return 2;
  return 3;
}

struct EdgeFrame {
  Vec3Q d;
  Vec3d dd;
  int k = 0, k1 = 1, k2 = 2;
  int sign_dk = 1;
  bool axis_aligned = false;
};

Projected project(const Wing& w, const EdgeFrame& ef) {
  Projected s;
  if (ef.axis_aligned) {
    // d = (0, .., d_k, ..): the cross terms reduce to w_j d_k.
    s.p = wing_sign(w, ef.k1);
    s.q = wing_sign(w, ef.k2) * ef.sign_dk;
  } else {
    s.p = cross_sign(w, ef.d, ef.dd, ef.k1, ef.k) * ef.sign_dk;
    s.q = cross_sign(w, ef.d, ef.dd, ef.k2, ef.k);
  }
  return s;
}

int third_vertex(const TetMesh& m, int f, int a, int b) {
  for (int v : m.face_vertices(f)) {
    if (v != a && v != b) return v;
  }
  return -1;
}

bool non_seamless_on(const ParamAnalysis& pa, int f) {
  return pa.face_rotation[f] < 0;
}

// Per-analysis state of classify_edge: the chart's double conversions (computed once from the
// exact chart, never taken from ParamMesh::chart_d) and buffers reused across edges.
struct EdgeScratch {
  std::vector<Vec3d> chart_d;  // mpq_get_d of every chart coordinate, as pm.chart
  std::vector<Wing> wings;
  std::vector<Projected> proj;
  EdgeFrame frame;
};

void classify_edge(const ParamMesh& pm, ParamAnalysis& pa, int e, EdgeScratch& scratch) {
  const TetMesh& m = pm.mesh;
  EdgeInfo& info = pa.edges[e];
  const auto tets = m.edge_tets(e);
  const auto faces = m.edge_faces(e);
  const int a = m.edge_vertices(e)[0], b = m.edge_vertices(e)[1];
  const int n = static_cast<int>(tets.size());
  info.boundary = m.is_boundary_edge(e);

  // Axis alignment in every incident tet (exact).
  int axis = -1;
  bool aligned = true;
  for (int k = 0; k < n && aligned; ++k) {
    const Vec3Q& pa_ = pm.param_of(tets[k], a);
    const Vec3Q& pb_ = pm.param_of(tets[k], b);
    int differing = 0, which = -1;
    for (int c = 0; c < 3; ++c) {
      if (pa_[c] != pb_[c]) {
        ++differing;
        which = c;
      }
    }
    aligned = differing == 1;
    if (k == 0) axis = which;
  }
  info.axis = static_cast<std::int8_t>(aligned ? axis : -1);

  bool decidable = true;
  for (int t : tets) decidable = decidable && pa.param_sign[t] > 0;
  for (int f : faces) decidable = decidable && !non_seamless_on(pa, f);

  // Rotations into the first tet's chart, and the holonomy.
  Rotation acc = Rotation::identity();
  std::vector<Wing>& wings = scratch.wings;
  wings.clear();
  // Wing from chart corners (4 t + local index) of the third vertex and of the edge origin.
  auto wing = [&](int t, int x, Rotation r) {
    const std::size_t cx = 4 * static_cast<std::size_t>(t) + m.local_vertex(t, x);
    const std::size_t ca = 4 * static_cast<std::size_t>(t) + m.local_vertex(t, a);
    return Wing{&pm.chart[cx], &pm.chart[ca], &scratch.chart_d[cx], &scratch.chart_d[ca], r};
  };
  const Vec3Q& a0 = pm.param_of(tets[0], a);
  wings.push_back(wing(tets[0], third_vertex(m, faces[0], a, b), acc));
  for (int k = 0; k < n; ++k) {
    const int t = tets[k];
    const int f_exit = faces[(k + 1) % static_cast<int>(faces.size())];
    wings.push_back(wing(t, third_vertex(m, f_exit, a, b), acc));
    if (info.boundary && k + 1 == n) break;
    const int h = m.halfface_tet(2 * f_exit) == t ? 2 * f_exit : 2 * f_exit + 1;
    acc = acc * pa.rotation(h).inverse();
  }
  info.identity_holonomy = info.boundary || acc.is_identity();

  if (!decidable) {
    info.quarter_turns = 0;
  } else {
    EdgeFrame& ef = scratch.frame;  // reused: its rationals keep their limb storage
    const Vec3Q& b0 = pm.param_of(tets[0], b);
    for (int c = 0; c < 3; ++c) mpq_sub(ef.d[c].get_mpq_t(), b0[c].get_mpq_t(), a0[c].get_mpq_t());
    ef.dd = to_double(ef.d);
    ef.k = 0;
    for (int c = 1; c < 3; ++c) {
      if (std::fabs(ef.dd[c]) > std::fabs(ef.dd[ef.k])) ef.k = c;
    }
    if (sgn(ef.d[ef.k]) == 0) {  // doubles underflowed: pick any exactly non-zero component
      for (int c = 0; c < 3; ++c)
        if (sgn(ef.d[c]) != 0) ef.k = c;
    }
    ef.k1 = (ef.k + 1) % 3;
    ef.k2 = (ef.k + 2) % 3;
    ef.sign_dk = sgn(ef.d[ef.k]);
    ef.axis_aligned = sgn(ef.d[ef.k1]) == 0 && sgn(ef.d[ef.k2]) == 0;
    std::vector<Projected>& proj = scratch.proj;
    proj.resize(wings.size());
    for (std::size_t i = 0; i < wings.size(); ++i) proj[i] = project(wings[i], ef);
    int q = 0;
    for (std::size_t i = 0; i + 1 < proj.size(); ++i)
      q += (quadrant(proj[i + 1]) - quadrant(proj[i]) + 4) % 4;
    bool exact_count;
    if (!info.boundary) {
      // Identity holonomy: the end wing is the start wing, Q = 4m. A quarter or half turn about
      // a coordinate axis (then d lies on it) or a half turn about a face diagonal turns the end
      // wing by a multiple of pi/2 resp. pi, which the crossing count measures exactly. Third turns
      // about a body diagonal cannot be measured in quarter turns.
      exact_count = acc.order() != 3;
    } else {
      const Projected& s0 = proj.front();
      const Projected& s1 = proj.back();
      const bool on_rays = ef.axis_aligned && (s0.p == 0 || s0.q == 0) && (s1.p == 0 || s1.q == 0);
      // End wings with parallel projections (d, g0, g1 coplanar): the angle is a multiple of pi.
      bool parallel = false;
      if (!on_rays) {
        auto rotated = [](const Wing& w) {
          Vec3Q g;
          for (int j = 0; j < 3; ++j) {
            g[j] = (*w.x)[w.r.axis(j)] - (*w.a)[w.r.axis(j)];
            if (w.r.sign(j) < 0) g[j] = -g[j];
          }
          return g;
        };
        // Both end faces on the boundary, iso-planes of axes c0 (first chart) and c1 (last tet's
        // chart) with the last wing's rotation taking c1 to c0: d, g0 and g1 all have a zero
        // component c0, so the determinant vanishes exactly (the common case: both end faces in
        // one boundary plane). Otherwise the exact determinant decides.
        const int f0 = faces.front(), f1 = faces.back();
        auto plane_axis = [&](int f, int t) {  // boundary_face_axis is in halfface_tet(2f)'s chart
          return m.is_boundary_face(f) && m.halfface_tet(2 * f) == t ? pa.boundary_face_axis[f]
                                                                     : -1;
        };
        const int c0 = plane_axis(f0, tets[0]), c1 = plane_axis(f1, tets[n - 1]);
        if (c0 >= 0 && c1 >= 0 && wings.back().r.axis(c0) == c1) {
          parallel = true;
        } else {
          parallel = sgn(det3(ef.d, rotated(wings.front()), rotated(wings.back()))) == 0;
        }
      }
      exact_count = on_rays || parallel;
    }
    info.quarter_turns = static_cast<std::int8_t>(exact_count ? std::min(q, 127) : 0);
  }
  if (info.quarter_turns == 0) pa.undecided_edges.push_back(e);
  if (info.boundary) {
    info.singular = info.quarter_turns != 0 && info.quarter_turns != 2;
  } else {
    info.singular = info.quarter_turns != 0 ? info.quarter_turns != 4 : !info.identity_holonomy;
  }
}

void find_links(const TetMesh& m, ParamAnalysis& pa) {
  const int nv = m.n_vertices();
  pa.singular_degree.assign(nv, 0);
  for (int e : pa.singular_edges) {
    ++pa.singular_degree[m.edge_vertices(e)[0]];
    ++pa.singular_degree[m.edge_vertices(e)[1]];
  }
  std::vector<int> offset(nv + 1, 0);
  for (int v = 0; v < nv; ++v) offset[v + 1] = offset[v] + pa.singular_degree[v];
  std::vector<int> adj(offset[nv]);
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (int e : pa.singular_edges) {
      adj[fill[m.edge_vertices(e)[0]]++] = e;
      adj[fill[m.edge_vertices(e)[1]]++] = e;
    }
  }
  for (int v = 0; v < nv; ++v) {
    const int d = pa.singular_degree[v];
    if (d == 1 || d >= 3) pa.singular_nodes.push_back(v);
  }
  std::vector<char> used(m.n_edges(), 0);
  auto walk = [&](int start_vertex, int first_edge) {
    SingularLinkPath link;
    link.vertices.push_back(start_vertex);
    int v = start_vertex, e = first_edge;
    link.boundary = true;
    link.quarter_turns = pa.edges[first_edge].quarter_turns;
    while (true) {
      used[e] = 1;
      link.edges.push_back(e);
      link.boundary = link.boundary && pa.edges[e].boundary;
      const auto& ev = m.edge_vertices(e);
      v = ev[0] == v ? ev[1] : ev[0];
      link.vertices.push_back(v);
      if (pa.singular_degree[v] != 2) break;
      int next = -1;
      for (int i = offset[v]; i < offset[v + 1]; ++i)
        if (adj[i] != e) next = adj[i];
      if (next < 0 || used[next]) {
        link.cyclic = v == start_vertex;
        break;
      }
      e = next;
    }
    pa.singular_links.push_back(std::move(link));
  };
  for (int v : pa.singular_nodes) {
    for (int i = offset[v]; i < offset[v + 1]; ++i)
      if (!used[adj[i]]) walk(v, adj[i]);
  }
  for (int e : pa.singular_edges) {
    if (!used[e]) walk(m.edge_vertices(e)[0], e);
  }
}

}  // namespace

ParamAnalysis analyze(const ParamMesh& pm, const AnalyzeOptions& options) {
  const TetMesh& m = pm.mesh;
  ParamAnalysis pa;

  pa.param_sign.resize(m.n_tets());
  pa.geom_sign.resize(m.n_tets());
  for (int t = 0; t < m.n_tets(); ++t) {
    const Tet& tv = m.tet(t);
    const Sign s = orient3d(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
    pa.param_sign[t] = static_cast<std::int8_t>(s);
    if (s == Sign::Negative) ++pa.inverted_tets;
    if (s == Sign::Zero) ++pa.degenerate_tets;
    const Sign g =
        orient3d(m.position(tv[0]), m.position(tv[1]), m.position(tv[2]), m.position(tv[3]));
    pa.geom_sign[t] = static_cast<std::int8_t>(g);
    if (g == Sign::Negative) ++pa.inverted_3d_tets;
    if (g == Sign::Zero) ++pa.degenerate_3d_tets;
    pa.parametric_volume +=
        det3(pm.param_d(t, 1) - pm.param_d(t, 0), pm.param_d(t, 2) - pm.param_d(t, 0),
             pm.param_d(t, 3) - pm.param_d(t, 0)) /
        6.0;
  }

  pa.face_rotation.assign(m.n_faces(), 0);
  pa.boundary_face_axis.assign(m.n_faces(), -1);
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f)) {
      const int t = m.halfface_tet(2 * f);
      const auto& fv = m.face_vertices(f);
      const Vec3Q& p0 = pm.param_of(t, fv[0]);
      const Vec3Q& p1 = pm.param_of(t, fv[1]);
      const Vec3Q& p2 = pm.param_of(t, fv[2]);
      int constant = 0, which = -1;
      for (int c = 0; c < 3; ++c) {
        if (p0[c] == p1[c] && p1[c] == p2[c]) {
          ++constant;
          which = c;
        }
      }
      if (constant == 1) {
        pa.boundary_face_axis[f] = static_cast<std::int8_t>(which);
      } else {
        pa.unaligned_boundary_faces.push_back(f);
      }
      continue;
    }
    Transition tr;
    if (!face_transition(pm, f, tr)) {
      pa.face_rotation[f] = -1;
      pa.non_seamless_faces.push_back(f);
      continue;
    }
    pa.face_rotation[f] = static_cast<std::int8_t>(tr.rotation.index());
    if (!tr.is_identity()) pa.transitions.emplace(f, std::move(tr));
  }

  if (options.compute_singularities) {
    pa.edges.resize(m.n_edges());
    EdgeScratch scratch;
    scratch.chart_d.resize(pm.chart.size());
    for (std::size_t i = 0; i < pm.chart.size(); ++i) scratch.chart_d[i] = to_double(pm.chart[i]);
    for (int e = 0; e < m.n_edges(); ++e) {
      classify_edge(pm, pa, e, scratch);
      if (pa.edges[e].singular) {
        pa.singular_edges.push_back(e);
        if (pa.edges[e].axis < 0) pa.unaligned_singular_edges.push_back(e);
      }
    }
    find_links(m, pa);
  }
  return pa;
}

}  // namespace hexquant
