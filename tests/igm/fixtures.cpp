// SPDX-License-Identifier: MIT
#include "igm/fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

#include "core/predicates.h"

namespace hexquant::test {
namespace {

constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

// The 6 Kuhn tets of the unit cube as corner offsets; consistent across neighbouring cubes.
std::vector<std::array<std::array<int, 3>, 4>> kuhn_tets() {
  std::vector<std::array<std::array<int, 3>, 4>> out;
  for (const auto& p : kPerm) {
    std::array<std::array<int, 3>, 4> t{};
    std::array<int, 3> c{0, 0, 0};
    t[0] = c;
    for (int s = 0; s < 3; ++s) {
      c[p[s]] = 1;
      t[s + 1] = c;
    }
    out.push_back(t);
  }
  return out;
}

// Appends a tet given its four vertices and charts, oriented positively in the chart.
void add_tet(std::vector<Tet>& tets, std::vector<Vec3Q>& chart, std::array<int, 4> v,
             std::array<Vec3Q, 4> u) {
  if (orient3d(u[0], u[1], u[2], u[3]) == Sign::Negative) {
    std::swap(v[2], v[3]);
    std::swap(u[2], u[3]);
  }
  tets.push_back({v[0], v[1], v[2], v[3]});
  for (auto& x : u) chart.push_back(std::move(x));
}

ParamMesh build(std::vector<Vec3d> p, std::vector<Tet> t, std::vector<Vec3Q> c) {
  auto pm = make_param_mesh(std::move(p), std::move(t), std::move(c));
  EXPECT_TRUE(pm.ok()) << (pm.ok() ? "" : pm.error().message);
  return std::move(pm).value();
}

}  // namespace

int box_vertex(const BoxSpec& s, int i, int j, int k) {
  return i + (s.nx + 1) * (j + (s.ny + 1) * k);
}

ParamMesh make_box(const BoxSpec& s) {
  std::vector<Vec3d> pos((s.nx + 1) * (s.ny + 1) * (s.nz + 1));
  auto coord = [&](int i, int j, int k) {
    return Vec3Q(Rational(s.a * i / s.nx), Rational(s.b * j / s.ny), Rational(s.c * k / s.nz));
  };
  for (int k = 0; k <= s.nz; ++k)
    for (int j = 0; j <= s.ny; ++j)
      for (int i = 0; i <= s.nx; ++i) pos[box_vertex(s, i, j, k)] = to_double(coord(i, j, k));
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i)
        for (const auto& kt : kuhn_tets()) {
          std::array<int, 4> v{};
          std::array<Vec3Q, 4> u;
          for (int c = 0; c < 4; ++c) {
            const int a = i + kt[c][0], b = j + kt[c][1], cc = k + kt[c][2];
            v[c] = box_vertex(s, a, b, cc);
            u[c] = s.scale * coord(a, b, cc);
          }
          add_tet(tets, chart, v, u);
        }
  return build(std::move(pos), std::move(tets), std::move(chart));
}

ParamMesh scramble_charts(const ParamMesh& pm, unsigned seed, std::vector<Rotation>* rotations,
                          bool integer_translations) {
  std::vector<Vec3Q> chart = pm.chart;
  unsigned state = seed * 2654435761u + 12345u;
  auto next = [&]() {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  if (rotations) rotations->assign(pm.mesh.n_tets(), Rotation::identity());
  for (int t = 0; t < pm.mesh.n_tets(); ++t) {
    const Rotation r = Rotation::from_index(static_cast<int>(next() % 24));
    const int den = integer_translations ? 1 : 7;
    const Vec3Q tr(Rational(static_cast<long>(next() % 41) - 20, den),
                   Rational(static_cast<long>(next() % 41) - 20, den),
                   Rational(static_cast<long>(next() % 41) - 20, den));
    Vec3Q trc = tr;
    for (int k = 0; k < 3; ++k) trc[k].canonicalize();
    for (int i = 0; i < 4; ++i) chart[4 * t + i] = r.apply(chart[4 * t + i]) + trc;
    if (rotations) (*rotations)[t] = r;
  }
  return build(pm.mesh.positions(), pm.mesh.tets(), std::move(chart));
}

Prism make_prism(const PrismSpec& s) {
  Prism out;
  const int k = s.k, n = s.n, m = s.m;
  // Global ids: axis (l), spoke j at distance d >= 1 (j, d, l), interior (i, p >= 1, q >= 1, l).
  const int n_axis = m + 1, n_spoke = k * n * (m + 1);
  auto id = [&](int i, int p, int q, int l) {
    if (p == 0 && q == 0) return l;
    if (q == 0) return n_axis + ((i * n) + (p - 1)) * (m + 1) + l;
    if (p == 0) return n_axis + ((((i + 1) % k) * n) + (q - 1)) * (m + 1) + l;
    return n_axis + n_spoke + (((i * n + (p - 1)) * n) + (q - 1)) * (m + 1) + l;
  };
  const int nv = n_axis + n_spoke + k * n * n * (m + 1);
  std::vector<Vec3d> pos(nv);
  const double pi = std::acos(-1.0);
  for (int i = 0; i < k; ++i) {
    const Vec3d d0(std::cos(2 * pi * i / k), std::sin(2 * pi * i / k), 0);
    const Vec3d d1(std::cos(2 * pi * (i + 1) / k), std::sin(2 * pi * (i + 1) / k), 0);
    for (int p = 0; p <= n; ++p)
      for (int q = 0; q <= n; ++q)
        for (int l = 0; l <= m; ++l) {
          const double a = double(p) / n, b = double(q) / n;
          pos[id(i, p, q, l)] = Vec3d(a * d0[0] + b * d1[0], a * d0[1] + b * d1[1], double(l) / m);
        }
  }
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
  for (int i = 0; i < k; ++i)
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q)
        for (int l = 0; l < m; ++l)
          for (const auto& kt : kuhn_tets()) {
            std::array<int, 4> v{};
            std::array<Vec3Q, 4> u;
            for (int c = 0; c < 4; ++c) {
              const int a = p + kt[c][0], b = q + kt[c][1], h = l + kt[c][2];
              v[c] = id(i, a, b, h);
              u[c] = Vec3Q(Rational(s.side * a / n), Rational(s.side * b / n),
                           Rational(s.height * h / m));
            }
            add_tet(tets, chart, v, u);
            out.wedge_of_tet.push_back(i);
          }
  out.pm = build(std::move(pos), std::move(tets), std::move(chart));
  out.axis_bottom = id(0, 0, 0, 0);
  out.axis_top = id(0, 0, 0, m);
  for (int i = 0; i < k; ++i) out.outer_corner.push_back(id(i, n, n, 0));
  return out;
}

int Ring::vertex(int i, int j, int k) const {
  return ((i % nx) + nx) % nx + nx * (j + (ny + 1) * k);
}

Ring make_ring(int nx, int ny, int nz, const Rational& a, const Rational& b, const Rational& c) {
  Ring ring;
  ring.nx = nx;
  ring.ny = ny;
  ring.nz = nz;
  const double pi = std::acos(-1.0), r0 = 2.0;
  std::vector<Vec3d> pos(nx * (ny + 1) * (nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double th = 2 * pi * i / nx, r = r0 + b.get_d() * j / ny;
        pos[ring.vertex(i, j, k)] = Vec3d(r * std::cos(th), -r * std::sin(th), c.get_d() * k / nz);
      }
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& kt : kuhn_tets()) {
          std::array<int, 4> v{};
          std::array<Vec3Q, 4> u;
          for (int cc = 0; cc < 4; ++cc) {
            const int x = i + kt[cc][0], y = j + kt[cc][1], z = k + kt[cc][2];
            v[cc] = ring.vertex(x, y, z);
            u[cc] = Vec3Q(Rational(a * x / nx), Rational(b * y / ny), Rational(c * z / nz));
          }
          add_tet(tets, chart, v, u);
          ring.cell_x_of_tet.push_back(i);
        }
  ring.pm = build(std::move(pos), std::move(tets), std::move(chart));
  return ring;
}

std::vector<int> tet_path(const TetMesh& m, int t_from, int t_to,
                          const std::function<bool(int)>& blocked) {
  std::vector<int> parent_h(m.n_tets(), -1);
  std::vector<char> seen(m.n_tets(), 0);
  std::queue<int> q;
  q.push(t_from);
  seen[t_from] = 1;
  while (!q.empty()) {
    const int t = q.front();
    q.pop();
    if (t == t_to) break;
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(t, i);
      const int nb = m.halfface_tet(h ^ 1);
      if (nb < 0 || seen[nb] || (blocked && blocked(h >> 1))) continue;
      seen[nb] = 1;
      parent_h[nb] = h;
      q.push(nb);
    }
  }
  EXPECT_TRUE(seen[t_to]) << "no tet path";
  std::vector<int> path;
  for (int t = t_to; t != t_from; t = m.halfface_tet(parent_h[t])) path.push_back(parent_h[t]);
  std::reverse(path.begin(), path.end());
  return path;
}

int tet_with_vertex(const TetMesh& m, int v, const std::function<bool(int)>& pred) {
  for (int t : m.vertex_tets(v))
    if (!pred || pred(t)) return t;
  return -1;
}

PathConstraint make_constraint(const TetMesh& m, int v_from, int t_from, int v_to, int t_to,
                               Vec3i offset, std::array<bool, 3> constrained,
                               const std::function<bool(int)>& blocked) {
  PathConstraint c;
  c.vertex_from = v_from;
  c.tet_from = t_from;
  c.vertex_to = v_to;
  c.tet_to = t_to;
  c.halffaces = tet_path(m, t_from, t_to, blocked);
  c.offset = offset;
  c.constrained = constrained;
  return c;
}

PathConstraintSet constraints_from_igm(const ParamMesh& igm, const ParamAnalysis& pa,
                                       int root_vertex, int root_tet) {
  const TetMesh& m = igm.mesh;
  std::vector<int> parent(m.n_tets(), -1);
  std::vector<Transition> tau(m.n_tets());
  std::vector<char> seen(m.n_tets(), 0);
  std::queue<int> q;
  q.push(root_tet);
  seen[root_tet] = 1;
  while (!q.empty()) {
    const int t = q.front();
    q.pop();
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(t, i), nb = m.halfface_tet(h ^ 1);
      if (nb < 0 || seen[nb]) continue;
      seen[nb] = 1;
      parent[nb] = h;
      tau[nb] = tau[t].then(pa.transition(h));
      q.push(nb);
    }
  }
  auto path = [&](int t) {
    std::vector<int> p;
    for (; t != root_tet; t = m.halfface_tet(parent[t])) p.push_back(parent[t]);
    std::reverse(p.begin(), p.end());
    return p;
  };
  const Vec3Q& root = igm.param_of(root_tet, root_vertex);
  PathConstraintSet pcs;
  pcs.root_vertex = root_vertex;
  pcs.root_tet = root_tet;
  std::map<std::pair<int, int>, std::array<bool, 3>> wanted;  // (vertex, tet) -> components
  auto want = [&](int v, int t, int k) { wanted[{v, t}][k] = true; };
  for (int f = 0; f < m.n_faces(); ++f) {
    const int t = m.halfface_tet(2 * f);
    const bool feature = igm.has_features && igm.feature_face[f];
    if (!m.is_boundary_face(f) && !feature) continue;
    const auto& fv = m.face_vertices(f);
    int axis = pa.boundary_face_axis[f];
    if (axis < 0) {
      for (int k = 0; k < 3; ++k)
        if (igm.param_of(t, fv[0])[k] == igm.param_of(t, fv[1])[k] &&
            igm.param_of(t, fv[1])[k] == igm.param_of(t, fv[2])[k])
          axis = k;
    }
    for (int v : fv) want(v, t, axis);
  }
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!pa.edges[e].singular && !(igm.has_features && igm.feature_edge[e])) continue;
    const int t = m.edge_tets(e)[0];
    const int a = m.edge_vertices(e)[0], b = m.edge_vertices(e)[1];
    for (int k = 0; k < 3; ++k) {
      if (igm.param_of(t, a)[k] != igm.param_of(t, b)[k]) continue;
      want(a, t, k);
      want(b, t, k);
    }
  }
  if (igm.has_features) {
    for (int v = 0; v < m.n_vertices(); ++v)
      if (igm.feature_vertex[v])
        for (int k = 0; k < 3; ++k) want(v, m.vertex_tets(v)[0], k);
  }
  auto offset_of = [&](const Vec3Q& d, const std::array<bool, 3>& cons) {
    Vec3i o(0, 0, 0);
    for (int k = 0; k < 3; ++k) {
      if (!cons[k]) continue;
      EXPECT_EQ(d[k].get_den(), 1) << "component " << k << " = " << to_string(d[k]);
      o[k] = d[k].get_num().get_si();
    }
    return o;
  };
  for (const auto& [key, cons] : wanted) {
    const auto [v, t] = key;
    PathConstraint c;
    c.vertex_from = root_vertex;
    c.tet_from = root_tet;
    c.vertex_to = v;
    c.tet_to = t;
    c.halffaces = path(t);
    c.constrained = cons;
    c.offset = offset_of(igm.param_of(t, v) - tau[t].apply(root), cons);
    pcs.constraints.push_back(std::move(c));
  }
  // Every translation, by cycles from the root: for each face off the BFS tree whose loop (tree
  // path to side 0, across the face, tree path back from side 1) has a non-trivial holonomy.
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f)) continue;
    const int t0 = m.halfface_tet(2 * f), t1 = m.halfface_tet(2 * f + 1);
    if (parent[t1] == 2 * f || parent[t0] == 2 * f + 1) continue;  // a tree face
    const Transition loop = tau[t0].then(pa.transition(2 * f)).then(tau[t1].inverse());
    if (loop.is_identity()) continue;
    PathConstraint c;
    c.vertex_from = c.vertex_to = root_vertex;
    c.tet_from = c.tet_to = root_tet;
    c.halffaces = path(t0);
    c.halffaces.push_back(2 * f);
    const std::vector<int> back = path(t1);
    for (auto it = back.rbegin(); it != back.rend(); ++it) c.halffaces.push_back(*it ^ 1);
    c.offset = offset_of(root - loop.apply(root), c.constrained);
    pcs.constraints.push_back(std::move(c));
  }
  return pcs;
}

}  // namespace hexquant::test
