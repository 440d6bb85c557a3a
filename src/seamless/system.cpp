// SPDX-License-Identifier: MIT
// Sectors, sheets and the exact equation system of sanitization (sanitize.md §5.4-5.9, in the
// formulation described in seamless.h).
//
// Scalar unknowns ("graph nodes"): coordinate c of sector s (3 s + c) and the value of aligned
// sheet p (3 n_sectors + p). Every equation has the form  node_u = s * node_w + o  with s = +-1
// and o either 0 or one coordinate of a cut sheet's translation t_S:
//   (T) x_to[k] = sign_k(R_S) x_from[axis_k(R_S)] + t_S[k]  per cut sheet, vertex and sector pair,
//   (B) x_sigma[axis] = plane_P                              per aligned sheet and sector,
//   (E) x_sigma_v[j] = x_sigma_w[j], j != axis               per explicitly aligned edge.
// A breadth-first spanning forest expresses every node as  sign * root + sum_j c_j t_j
// (exact propagation with the exact transitions, the "fill"); each equation off the forest is a
// consistency condition, an integer row over roots and translations (the node system).
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "seamless/detail.h"

namespace hexquant::seamless_detail {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) {
    for (int i = 0; i < n; ++i) parent[i] = i;
  }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Union-find where each element carries an orientation relative to its root.
struct ParityUnionFind {
  std::vector<int> parent;
  std::vector<char> parity;  // relative to parent
  explicit ParityUnionFind(int n) : parent(n), parity(n, 0) {
    for (int i = 0; i < n; ++i) parent[i] = i;
  }
  std::pair<int, int> find(int x) {
    int p = 0, r = x;
    while (parent[r] != r) {
      p ^= parity[r];
      r = parent[r];
    }
    // Path compression with parities.
    int acc = p;
    while (parent[x] != x) {
      const int next = parent[x];
      const int px = parity[x];
      parent[x] = r;
      parity[x] = static_cast<char>(acc);
      acc ^= px;
      x = next;
    }
    return {r, p};
  }
  // orientation(a) = orientation(b) xor p. A contradicting relation is not recorded (the
  // equations of both faces stay in the system and enforce it).
  void unite(int a, int b, int p) {
    auto [ra, pa] = find(a);
    auto [rb, pb] = find(b);
    if (ra == rb) return;
    if (ra < rb) {
      std::swap(ra, rb);
      std::swap(pa, pb);
    }
    parent[ra] = rb;
    parity[ra] = static_cast<char>(pa ^ pb ^ p);
  }
};

struct PairHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (auto x : k) h = (h ^ static_cast<std::uint64_t>(x)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};
using Key = std::array<std::int64_t, 3>;

struct GraphEdge {
  int u, w;
  std::int8_t s;
  int toff;    // translation coordinate index or -1
  int vu, vw;  // mesh vertices of u and w (-1 for a plane)
};

}  // namespace

// a * sa + b * sb + (extra >= 0 ? ec * t_extra : 0)
Lin combine(const Lin& a, int sa, const Lin& b, int sb, int extra, int ec) {
  Lin out;
  out.reserve(a.size() + b.size() + 1);
  std::size_t i = 0, j = 0;
  auto push = [&](int var, std::int64_t c) {
    if (c == 0) return;
    if (!out.empty() && out.back().first == var) {
      out.back().second += c;
      if (out.back().second == 0) out.pop_back();
    } else {
      out.emplace_back(var, c);
    }
  };
  bool extra_done = extra < 0;
  while (i < a.size() || j < b.size() || !extra_done) {
    int best = INT32_MAX;
    if (i < a.size()) best = std::min(best, a[i].first);
    if (j < b.size()) best = std::min(best, b[j].first);
    if (!extra_done) best = std::min(best, extra);
    std::int64_t c = 0;
    if (i < a.size() && a[i].first == best) c += sa * a[i++].second;
    if (j < b.size() && b[j].first == best) c += sb * b[j++].second;
    if (!extra_done && extra == best) {
      c += ec;
      extra_done = true;
    }
    push(best, c);
  }
  return out;
}

SystemSolution solve_system(const ParamMesh& pm, const Working& w,
                            const std::vector<EdgeAlignment>& edge_constraints,
                            const SystemOptions& o) {
  const TetMesh& m = pm.mesh;
  const int nt = m.n_tets(), nf = m.n_faces();
  SystemSolution sol;
  auto corner = [&](int t, int v) { return 4 * t + m.local_vertex(t, v); };

  // --- Sectors: tet corners of one vertex joined across continuous faces.
  UnionFind corners(4 * nt);
  std::vector<char> cut(nf, 0);
  for (int f = 0; f < nf; ++f) {
    const int ta = m.halfface_tet(2 * f), tb = m.halfface_tet(2 * f + 1);
    if (tb < 0) continue;
    const auto& fv = m.face_vertices(f);
    bool continuous = false;
    if (w.rotation[f] == 0) {
      bool same = true;
      double diff = 0, scale = 0;
      for (int k = 0; k < 3; ++k) {
        const int ca = corner(ta, fv[k]), cb = corner(tb, fv[k]);
        same = same && w.value[ca] == w.value[cb];
        const Vec3d d = w.value_d[cb] - w.value_d[ca];
        for (int c = 0; c < 3; ++c) diff = std::max(diff, std::fabs(d[c]));
        const int k1 = (k + 1) % 3;
        scale = std::max({scale, norm(w.value_d[corner(ta, fv[k1])] - w.value_d[ca]),
                          norm(w.value_d[corner(tb, fv[k1])] - w.value_d[cb])});
      }
      continuous = same || diff <= std::max(o.identity_tolerance * scale, o.floor);
    }
    if (continuous) {
      for (int v : fv) corners.unite(corner(ta, v), corner(tb, v));
    } else {
      cut[f] = 1;
      ++sol.cut_faces;
    }
  }
  std::vector<int> sector(4 * nt, -1);
  std::vector<int> sector_vertex;
  for (int c = 0; c < 4 * nt; ++c) {
    const int r = corners.find(c);
    if (sector[r] < 0) {
      sector[r] = static_cast<int>(sector_vertex.size());
      sector_vertex.push_back(m.tet(r / 4)[r % 4]);
    }
    sector[c] = sector[r];
  }
  const int ns = static_cast<int>(sector_vertex.size());

  // --- Cut sheets: faces whose equations at a shared vertex are identical share (R, t).
  ParityUnionFind sheets(nf);
  {
    std::unordered_map<Key, std::pair<int, int>, PairHash> first;
    for (int f = 0; f < nf; ++f) {
      if (!cut[f]) continue;
      const int ta = m.halfface_tet(2 * f), tb = m.halfface_tet(2 * f + 1);
      const Rotation r = Rotation::from_index(w.rotation[f]);
      for (int v : m.face_vertices(f)) {
        const int sa = sector[corner(ta, v)], sb = sector[corner(tb, v)];
        Key key;
        int parity;
        if (sa < sb || (sa == sb && r.index() <= r.inverse().index())) {
          key = {sa, sb, r.index()};
          parity = 0;
        } else {
          key = {sb, sa, r.inverse().index()};
          parity = 1;
        }
        auto [it, inserted] = first.try_emplace(key, f, parity);
        if (!inserted) sheets.unite(f, it->second.first, parity ^ it->second.second);
      }
    }
  }
  std::vector<int> sheet_id(nf, -1);
  std::vector<Rotation> sheet_rotation;
  std::vector<char> orientation(nf, 0);
  for (int f = 0; f < nf; ++f) {
    if (!cut[f]) continue;
    const auto [root, parity] = sheets.find(f);
    if (sheet_id[root] < 0) {
      sheet_id[root] = static_cast<int>(sheet_rotation.size());
      sheet_rotation.push_back(Rotation::from_index(w.rotation[root]));
    }
    sheet_id[f] = sheet_id[root];
    orientation[f] = static_cast<char>(parity);
  }
  const int n_sheets = static_cast<int>(sheet_rotation.size());
  sol.cut_sheets = n_sheets;
  sol.face_cut_sheet = sheet_id;

  // (T) equations, deduplicated per (from, to, sheet).
  struct SheetEq {
    int from, to, sheet;
  };
  std::vector<SheetEq> sheet_eqs;
  {
    std::unordered_set<Key, PairHash> seen;
    for (int f = 0; f < nf; ++f) {
      if (!cut[f]) continue;
      const int ta = m.halfface_tet(2 * f), tb = m.halfface_tet(2 * f + 1);
      for (int v : m.face_vertices(f)) {
        int from = sector[corner(ta, v)], to = sector[corner(tb, v)];
        if (orientation[f]) std::swap(from, to);
        if (seen.insert({from, to, sheet_id[f]}).second)
          sheet_eqs.push_back({from, to, sheet_id[f]});
      }
    }
  }

  // --- Aligned sheets: aligned faces sharing (sector, axis) at a vertex share a plane.
  std::vector<int> plane_of_face(nf, -1);
  std::vector<std::pair<int, int>> plane_keys;  // distinct (sector, axis); plane via its face
  std::vector<int> plane_key_face;
  {
    UnionFind planes(nf);
    std::unordered_map<Key, int, PairHash> first;
    for (int f = 0; f < nf; ++f) {
      if (w.axis[f] < 0) continue;
      const int ta = m.halfface_tet(2 * f);
      for (int v : m.face_vertices(f)) {
        const Key key{sector[corner(ta, v)], w.axis[f], 0};
        auto [it, inserted] = first.try_emplace(key, f);
        if (inserted) {
          plane_keys.emplace_back(static_cast<int>(key[0]), static_cast<int>(key[1]));
          plane_key_face.push_back(f);
        } else {
          planes.unite(f, it->second);
        }
      }
    }
    std::vector<char> has_boundary;
    for (int f = 0; f < nf; ++f) {
      if (w.axis[f] < 0) continue;
      const int r = planes.find(f);
      if (plane_of_face[r] < 0) {
        plane_of_face[r] = static_cast<int>(has_boundary.size());
        has_boundary.push_back(0);
      }
      plane_of_face[f] = plane_of_face[r];
      if (m.is_boundary_face(f)) has_boundary[plane_of_face[f]] = 1;
    }
    for (char b : has_boundary) ++(b ? sol.boundary_sheets : sol.feature_sheets);
  }
  const int n_planes = sol.boundary_sheets + sol.feature_sheets;
  sol.face_plane = plane_of_face;

  // --- Equation graph.
  std::vector<GraphEdge> edges;
  edges.reserve(3 * sheet_eqs.size() + plane_keys.size() + 2 * edge_constraints.size());
  for (const SheetEq& q : sheet_eqs) {
    const Rotation r = sheet_rotation[q.sheet];
    const int v = sector_vertex[q.to];
    for (int k = 0; k < 3; ++k) {
      edges.push_back({3 * q.to + k, 3 * q.from + r.axis(k), static_cast<std::int8_t>(r.sign(k)),
                       3 * q.sheet + k, v, v});
    }
  }
  for (std::size_t i = 0; i < plane_keys.size(); ++i) {
    const auto [s, axis] = plane_keys[i];
    edges.push_back(
        {3 * s + axis, 3 * ns + plane_of_face[plane_key_face[i]], 1, -1, sector_vertex[s], -1});
  }
  for (const EdgeAlignment& a : edge_constraints) {
    const auto& ev = m.edge_vertices(a.edge);
    const int s0 = sector[corner(a.tet, ev[0])], s1 = sector[corner(a.tet, ev[1])];
    for (int j = 0; j < 3; ++j) {
      if (j != a.axis) edges.push_back({3 * s0 + j, 3 * s1 + j, 1, -1, ev[0], ev[1]});
    }
  }
  const int n_nodes = 3 * ns + n_planes;
  std::vector<int> offset(n_nodes + 1, 0);
  for (const GraphEdge& e : edges) {
    ++offset[e.u + 1];
    if (e.w != e.u) ++offset[e.w + 1];
  }
  for (int i = 0; i < n_nodes; ++i) offset[i + 1] += offset[i];
  std::vector<int> adj(offset[n_nodes]);
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
      adj[fill[edges[i].u]++] = i;
      if (edges[i].w != edges[i].u) adj[fill[edges[i].w]++] = i;
    }
  }

  // --- Estimates (input values), on the dyadic grid when requested.
  std::vector<Vec3Q> mean(ns);
  std::vector<int> count(ns, 0);
  std::vector<char> identical(ns, 1);
  std::vector<int> first_corner(ns, -1);
  for (int c = 0; c < 4 * nt; ++c) {
    const int s = sector[c];
    if (count[s]++ == 0) {
      mean[s] = w.value[c];
      first_corner[s] = c;
    } else {
      mean[s] += w.value[c];
      if (identical[s] && !(w.value[c] == w.value[first_corner[s]])) identical[s] = 0;
    }
  }
  for (int s = 0; s < ns; ++s) {
    if (identical[s]) {
      mean[s] = w.value[first_corner[s]];
    } else {
      for (int c = 0; c < 3; ++c) mean[s][c] /= count[s];
    }
  }
  double max_abs = 0;
  for (const Vec3d& x : w.value_d)
    for (int c = 0; c < 3; ++c) max_abs = std::max(max_abs, std::fabs(x[c]));
  const int grid_exponent = (max_abs > 0 ? std::ilogb(max_abs) + 1 : 0) - 48;
  auto snap = [&](const Rational& q) {
    return o.double_grid ? round_to_grid(q, grid_exponent) : q;
  };

  std::vector<Rational> t_est(3 * n_sheets);
  {
    std::vector<int> n_eq(n_sheets, 0);
    for (const SheetEq& q : sheet_eqs) {
      const Rotation r = sheet_rotation[q.sheet];
      ++n_eq[q.sheet];
      for (int k = 0; k < 3; ++k) {
        Rational d = mean[q.to][k];
        if (r.sign(k) > 0) {
          d -= mean[q.from][r.axis(k)];
        } else {
          d += mean[q.from][r.axis(k)];
        }
        t_est[3 * q.sheet + k] += d;
      }
    }
    for (int i = 0; i < 3 * n_sheets; ++i) t_est[i] = snap(Rational(t_est[i] / n_eq[i / 3]));
  }
  std::vector<Rational> node_est(n_nodes);
  {
    std::vector<int> n_key(n_planes, 0);
    for (std::size_t i = 0; i < plane_keys.size(); ++i) {
      const int p = plane_of_face[plane_key_face[i]];
      node_est[3 * ns + p] += mean[plane_keys[i].first][plane_keys[i].second];
      ++n_key[p];
    }
    for (int p = 0; p < n_planes; ++p)
      node_est[3 * ns + p] = snap(Rational(node_est[3 * ns + p] / n_key[p]));
    for (int s = 0; s < ns; ++s) {
      for (int c = 0; c < 3; ++c) {
        const int node = 3 * s + c;
        const bool isolated = offset[node + 1] == offset[node];
        node_est[node] =
            (isolated && identical[s] && o.keep_untouched) ? mean[s][c] : snap(mean[s][c]);
      }
    }
  }

  // --- Spanning forest (planes first, so that each plane is the root of its component).
  std::vector<Expr> expr(n_nodes);
  std::vector<char> tree_edge(edges.size(), 0);
  std::queue<int> queue;
  auto grow = [&](int root) {
    if (expr[root].root >= 0 || offset[root + 1] == offset[root]) return;
    expr[root].root = root;
    queue.push(root);
    while (!queue.empty()) {
      const int x = queue.front();
      queue.pop();
      for (int i = offset[x]; i < offset[x + 1]; ++i) {
        const GraphEdge& e = edges[adj[i]];
        if (x == e.u && expr[e.w].root < 0) {  // w = s (u - t)
          expr[e.w] = {root, e.s * expr[x].sign, combine(expr[x].lin, e.s, {}, 0, e.toff, -e.s)};
          tree_edge[adj[i]] = 1;
          queue.push(e.w);
        } else if (x == e.w && expr[e.u].root < 0) {  // u = s w + t
          expr[e.u] = {root, e.s * expr[x].sign, combine(expr[x].lin, e.s, {}, 0, e.toff, 1)};
          tree_edge[adj[i]] = 1;
          queue.push(e.u);
        }
      }
    }
  };
  for (int p = 0; p < n_planes; ++p) grow(3 * ns + p);
  for (int node = 0; node < 3 * ns; ++node) grow(node);

  // --- Snapping to the structure: vertices near wall planes, nearly coincident planes.
  StructureRows structure;
  if (o.structure_tolerance > 0 && o.singular) {
    std::vector<double> t_est_d(t_est.size());
    for (std::size_t i = 0; i < t_est.size(); ++i) t_est_d[i] = t_est[i].get_d();
    std::vector<char> none;
    if (o.excluded_vertex.empty()) none.assign(m.n_vertices(), 0);
    const StructureContext cx{pm,
                              w,
                              sector,
                              cut,
                              sheet_id,
                              orientation,
                              sheet_rotation,
                              t_est_d,
                              expr,
                              o.excluded_vertex.empty() ? none : o.excluded_vertex};
    structure = structure_rows(cx, o);
    sol.structure = structure.stats;
    sol.structure.vertex_gap.assign(m.n_vertices(), 0);
    for (std::size_t i = 0; i < structure.rows.size(); ++i) {
      const int v = structure.row_vertex[i];
      if (v >= 0)
        sol.structure.vertex_gap[v] = std::max(sol.structure.vertex_gap[v], structure.row_gap[i]);
    }
  }

  // --- The node system: one row per non-trivial equation off the forest.
  ExactSystem system;
  for (int i = 0; i < 3 * n_sheets; ++i) system.add_variable(t_est[i], 0);
  std::unordered_map<int, int> root_var;
  std::vector<char> is_node(m.n_vertices(), 0);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (tree_edge[i]) continue;
    const GraphEdge& e = edges[i];
    const Expr& eu = expr[e.u];
    const Expr& ew = expr[e.w];
    const int root_coeff = eu.sign - e.s * ew.sign;
    Lin row = combine(eu.lin, 1, ew.lin, -e.s, e.toff, -1);
    if (root_coeff == 0 && row.empty()) continue;  // implied by the forest
    if (root_coeff != 0) {
      auto [it, inserted] = root_var.try_emplace(eu.root, system.n_variables());
      if (inserted) system.add_variable(node_est[eu.root], 1);
      row.emplace_back(it->second, root_coeff);
    }
    system.add_row(std::move(row));
    if (e.vu >= 0) is_node[e.vu] = 1;
    if (e.vw >= 0) is_node[e.vw] = 1;
  }
  // Structure rows a == b; a root outside the forest becomes its own root.
  for (const auto& [a, b] : structure.rows) {
    Lin row = combine(a.lin, 1, b.lin, -1, -1, 0);
    auto add_root = [&](int root, int coeff) {
      if (coeff == 0) return;
      auto [it, inserted] = root_var.try_emplace(root, system.n_variables());
      if (inserted) system.add_variable(node_est[root], 1);
      row.emplace_back(it->second, coeff);
      if (expr[root].root < 0) expr[root] = {root, 1, {}};
    };
    if (a.root == b.root) {
      add_root(a.root, a.sign - b.sign);
    } else {
      add_root(a.root, a.sign);
      add_root(b.root, -b.sign);
    }
    system.add_row(std::move(row));
  }
  {
    std::vector<char> used(system.n_variables(), 0);
    system.mark_used(used);
    sol.unknowns = static_cast<int>(std::count(used.begin(), used.end(), 1));
  }
  sol.equations = system.n_rows();
  std::vector<Rational> var_value;
  sol.rank = system.solve(var_value);

  // --- Evaluate every node, then every corner.
  std::vector<Rational> node_value(n_nodes);
  Rational tmp;
  for (int node = 0; node < n_nodes; ++node) {
    const Expr& ex = expr[node];
    if (ex.root < 0) {
      node_value[node] = node_est[node];
      continue;
    }
    const auto it = root_var.find(ex.root);
    Rational v = it != root_var.end() ? var_value[it->second] : node_est[ex.root];
    if (ex.sign < 0) v = -v;
    for (const auto& [var, c] : ex.lin) {
      tmp = var_value[var];
      tmp *= c;
      v += tmp;
    }
    node_value[node] = std::move(v);
  }
  sol.value.resize(4 * static_cast<std::size_t>(nt));
  for (int c = 0; c < 4 * nt; ++c) {
    const int s = sector[c];
    sol.value[c] = {node_value[3 * s], node_value[3 * s + 1], node_value[3 * s + 2]};
  }

  sol.structure_rows = std::move(structure);

  // --- The freedom left: roots in no row whose trees hold copies of one vertex only.
  {
    std::vector<int> owner(3 * ns, -1);  // per root: its vertex, -2 if the tree holds several
    auto root_of = [&](int node) { return expr[node].root >= 0 ? expr[node].root : node; };
    for (int node = 0; node < 3 * ns; ++node) {
      const int r = root_of(node);
      if (r >= 3 * ns) continue;
      const int v = sector_vertex[node / 3];
      owner[r] = owner[r] == -1 || owner[r] == v ? v : -2;
    }
    sol.free_root.assign(3 * ns, -1);
    sol.free_sign.assign(3 * ns, 1);
    for (int node = 0; node < 3 * ns; ++node) {
      const int r = root_of(node);
      if (r >= 3 * ns || owner[r] < 0 || root_var.count(r)) continue;
      sol.free_root[node] = r;
      sol.free_sign[node] = static_cast<std::int8_t>(expr[node].root >= 0 ? expr[node].sign : 1);
    }
    sol.sector = sector;
    sol.grid_exponent = grid_exponent;
    sol.double_grid = o.double_grid;
  }

  // --- Counts for the report.
  std::vector<int> sectors_at(m.n_vertices(), 0);
  for (int s = 0; s < ns; ++s) {
    ++sectors_at[sector_vertex[s]];
    bool touched = false;
    for (int c = 0; c < 3; ++c) touched = touched || offset[3 * s + c + 1] > offset[3 * s + c];
    sol.sectors += touched;
  }
  for (int v = 0; v < m.n_vertices(); ++v) {
    if (!is_node[v]) continue;
    ++sol.nodes;
    sol.node_sectors += sectors_at[v];
  }
  return sol;
}

}  // namespace hexquant::seamless_detail
