// SPDX-License-Identifier: MIT
#include "generate/generate_checks.h"

#include <numeric>
#include <set>

#include "core/predicates.h"

namespace hexquant::test {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
  int roots(const std::vector<char>& member) {
    int n = 0;
    for (int i = 0; i < static_cast<int>(parent.size()); ++i) n += member[i] && find(i) == i;
    return n;
  }
};

}  // namespace

Rational exact_parametric_volume(const ParamMesh& pm) {
  Rational v = 0;
  for (int t = 0; t < pm.mesh.n_tets(); ++t)
    v += det3(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
  return v / 6;
}

SingularCounts singular_counts(const ParamAnalysis& pa) {
  SingularCounts c;
  for (int e : pa.singular_edges)
    (pa.edges[e].boundary ? c.boundary : c.interior)[pa.edges[e].quarter_turns]++;
  return c;
}

WallComplex wall_complex(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& m = pm.mesh;
  WallComplex w;
  UnionFind tets(m.n_tets());
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!m.is_boundary_face(f) && !pm.wall_face[f])
      tets.unite(m.halfface_tet(2 * f), m.halfface_tet(2 * f + 1));
  }
  w.blocks = tets.roots(std::vector<char>(m.n_tets(), 1));

  std::vector<int> wall_faces_at(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e)
    for (int f : m.edge_faces(e)) wall_faces_at[e] += pm.wall_face[f];
  std::vector<char> arc_edge(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e)
    arc_edge[e] = wall_faces_at[e] > 0 && (wall_faces_at[e] != 2 || pa.edges[e].singular);

  UnionFind faces(m.n_faces());
  for (int e = 0; e < m.n_edges(); ++e) {
    if (arc_edge[e] || wall_faces_at[e] != 2) continue;
    int first = -1;
    for (int f : m.edge_faces(e)) {
      if (!pm.wall_face[f]) continue;
      if (first < 0) first = f;
      else faces.unite(first, f);
    }
  }
  w.patches = faces.roots(pm.wall_face);

  std::vector<std::vector<int>> arcs_at(m.n_vertices());
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!arc_edge[e]) continue;
    arcs_at[m.edge_vertices(e)[0]].push_back(e);
    arcs_at[m.edge_vertices(e)[1]].push_back(e);
  }
  auto other = [&](int e, int v) {
    const auto& ev = m.edge_vertices(e);
    return ev[0] == v ? ev[1] : ev[0];
  };
  std::vector<char> node(m.n_vertices(), 0);
  for (int v = 0; v < m.n_vertices(); ++v) {
    const auto& a = arcs_at[v];
    if (a.empty()) continue;
    bool corner = a.size() != 2;
    if (!corner) {
      // Two arc edges in one tet meet at an angle (three vertices of a tet are never collinear).
      const int x = other(a[0], v), y = other(a[1], v);
      for (int t : m.vertex_tets(v))
        corner = corner || (m.local_vertex(t, x) >= 0 && m.local_vertex(t, y) >= 0);
    }
    node[v] = corner;
    w.nodes += corner;
  }
  int node_incidences = 0;
  for (int v = 0; v < m.n_vertices(); ++v)
    if (node[v]) node_incidences += static_cast<int>(arcs_at[v].size());
  // Cycles: chains of arc edges without any node.
  std::vector<char> seen(m.n_edges(), 0);
  int cycles = 0;
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!arc_edge[e] || seen[e]) continue;
    bool touches_node = false;
    std::vector<int> stack = {e};
    seen[e] = 1;
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (int v : m.edge_vertices(x)) {
        if (node[v]) {
          touches_node = true;
          continue;
        }
        for (int y : arcs_at[v])
          if (!seen[y]) {
            seen[y] = 1;
            stack.push_back(y);
          }
      }
    }
    cycles += !touches_node;
  }
  w.arcs = node_incidences / 2 + cycles;
  return w;
}

}  // namespace hexquant::test
