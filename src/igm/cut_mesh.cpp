// SPDX-License-Identifier: MIT
#include "igm/cut_mesh.h"

#include <algorithm>
#include <numeric>
#include <queue>

namespace hexquant::igm {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Union-find with a parity bit: parity(x) relative to its root.
struct ParityUnionFind {
  std::vector<int> parent;
  std::vector<std::int8_t> parity;
  explicit ParityUnionFind(int n) : parent(n), parity(n, 0) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  std::pair<int, int> find(int x) {
    int p = 0;
    int r = x;
    while (parent[r] != r) {
      p ^= parity[r];
      r = parent[r];
    }
    // Path compression with parity bookkeeping.
    int acc = p;
    while (parent[x] != x) {
      const int next = parent[x];
      const int px = parity[x];
      parent[x] = r;
      parity[x] = static_cast<std::int8_t>(acc);
      acc ^= px;
      x = next;
    }
    return {r, p};
  }
  // Requires parity(a) ^ parity(b) == rel; returns false on conflict (nothing merged).
  bool unite(int a, int b, int rel) {
    auto [ra, pa] = find(a);
    auto [rb, pb] = find(b);
    if (ra == rb) return (pa ^ pb) == rel;
    parent[rb] = ra;
    parity[rb] = static_cast<std::int8_t>(pa ^ pb ^ rel);
    return true;
  }
};

int halfface_of_tet(const TetMesh& m, int f, int t) {
  return m.halfface_tet(2 * f) == t ? 2 * f : 2 * f + 1;
}

}  // namespace

CutMesh build_cut_mesh(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& m = pm.mesh;
  const int nt = m.n_tets(), nf = m.n_faces();
  CutMesh cut;

  // Components of tets joined by identity faces keep their charts up to one common G.
  UnionFind comps(nt);
  for (int f = 0; f < nf; ++f) {
    if (m.is_boundary_face(f) || pa.transitions.count(f)) continue;
    comps.unite(m.halfface_tet(2 * f), m.halfface_tet(2 * f + 1));
  }
  std::vector<Transition> comp_map(nt);
  std::vector<char> comp_done(nt, 0), tet_done(nt, 0);
  cut.chart_map.assign(nt, Transition::identity());
  for (int seed = 0; seed < nt; ++seed) {
    if (tet_done[seed]) continue;
    const int c0 = comps.find(seed);
    if (!comp_done[c0]) comp_done[c0] = 1;  // G = identity for the first component reached
    std::queue<int> queue;
    queue.push(seed);
    tet_done[seed] = 1;
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop();
      const Transition& gt = comp_map[comps.find(t)];
      for (int i = 0; i < 4; ++i) {
        const int h = m.tet_halfface(t, i);
        const int nb = m.halfface_tet(h ^ 1);
        if (nb < 0 || tet_done[nb]) continue;
        const int cn = comps.find(nb);
        if (!comp_done[cn]) {
          // G_nb = G_t o T^{-1}, which makes this face an identity face in the working charts.
          comp_map[cn] = pa.transition(h).inverse().then(gt);
          comp_done[cn] = 1;
        }
        tet_done[nb] = 1;
        queue.push(nb);
      }
    }
  }
  for (int t = 0; t < nt; ++t) cut.chart_map[t] = comp_map[comps.find(t)];

  // Working-chart transitions: T' = G_1 o T o G_0^{-1}.
  for (int f = 0; f < nf; ++f) {
    if (m.is_boundary_face(f)) continue;
    const int t0 = m.halfface_tet(2 * f), t1 = m.halfface_tet(2 * f + 1);
    // Identity faces inside a component stay identity; a non-identity face may also join a
    // component to itself (a ring's seam) and then keeps its transition.
    if (comps.find(t0) == comps.find(t1) && !pa.transitions.count(f)) continue;
    Transition w = cut.chart_map[t0].inverse().then(pa.transition(2 * f)).then(cut.chart_map[t1]);
    if (!w.is_identity()) cut.cut_transition.emplace(f, std::move(w));
  }
  auto working = [&](int h) {
    const auto it = cut.cut_transition.find(h >> 1);
    if (it == cut.cut_transition.end()) return Transition::identity();
    return (h & 1) ? it->second.inverse() : it->second;
  };

  // Pieces: join two cut faces at an interior edge when the transitions from the tets between
  // them on one side (B) into the other side (A) agree.
  ParityUnionFind pieces(nf);
  for (int e = 0; e < m.n_edges(); ++e) {
    if (m.is_boundary_edge(e)) continue;
    const auto faces = m.edge_faces(e);
    const auto tets = m.edge_tets(e);
    const int n = static_cast<int>(tets.size());
    int pos[2] = {-1, -1}, count = 0;
    for (int k = 0; k < static_cast<int>(faces.size()); ++k) {
      if (!cut.cut_transition.count(faces[k])) continue;
      if (count < 2) pos[count] = k;
      ++count;
    }
    if (count != 2) continue;
    // tets[k] lies between faces[k] and faces[k + 1]; A = tets[i .. j-1].
    const int i = pos[0], j = pos[1];
    const int fi = faces[i], fj = faces[j];
    const int hi = halfface_of_tet(m, fi, tets[(i - 1 + n) % n]);  // B side of f_i
    const int hj = halfface_of_tet(m, fj, tets[j % n]);            // B side of f_j
    if (!(working(hi) == working(hj))) continue;
    pieces.unite(fi, fj, (hi & 1) ^ (hj & 1));
  }
  cut.face_piece.assign(nf, -1);
  cut.face_source.assign(nf, 0);
  std::vector<int> root_piece(nf, -1);
  std::vector<int> order;
  for (const auto& kv : cut.cut_transition) order.push_back(kv.first);
  std::sort(order.begin(), order.end());  // deterministic piece numbering
  for (int f : order) {
    // The source side of f is its half-face 2f + parity (the root's source side is 2r).
    const auto [r, parity] = pieces.find(f);
    const Transition tf = working(2 * f + parity);
    int p = root_piece[r];
    if (p < 0 || !(cut.piece_transition[p] == tf)) {
      // New piece; a face whose oriented transition differs from its class (defensive) gets its
      // own, which is always correct: pieces only merge identical unknowns.
      p = static_cast<int>(cut.piece_transition.size());
      cut.piece_transition.push_back(tf);
      cut.piece_size.push_back(0);
      if (root_piece[r] < 0) root_piece[r] = p;
    }
    cut.face_piece[f] = p;
    cut.face_source[f] = static_cast<std::int8_t>(parity);
    ++cut.piece_size[p];
  }

  // Regions: corners joined across faces not in S.
  UnionFind corners(4 * nt);
  for (int f = 0; f < nf; ++f) {
    if (m.is_boundary_face(f) || cut.face_piece[f] >= 0) continue;
    const int t0 = m.halfface_tet(2 * f), t1 = m.halfface_tet(2 * f + 1);
    for (int x : m.face_vertices(f)) {
      corners.unite(4 * t0 + m.local_vertex(t0, x), 4 * t1 + m.local_vertex(t1, x));
    }
  }
  cut.corner_region.assign(4 * static_cast<std::size_t>(nt), -1);
  std::vector<int> id(4 * static_cast<std::size_t>(nt), -1);
  for (int c = 0; c < 4 * nt; ++c) {
    const int r = corners.find(c);
    if (id[r] < 0) {
      id[r] = cut.n_regions();
      cut.region_vertex.push_back(m.tet(c / 4)[c % 4]);
    }
    cut.corner_region[c] = id[r];
  }
  return cut;
}

}  // namespace hexquant::igm
