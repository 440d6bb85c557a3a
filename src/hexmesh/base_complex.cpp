// SPDX-License-Identifier: MIT
// Base complex of a hex mesh (Gao et al. 2015; paper Sec. 7.2.1) and its singular graph.
// Separatrix surfaces start at every irregular edge and continue straight (to the opposite quad
// of each regular interior edge) until they reach the boundary or another irregular edge; with
// the boundary they cut the mesh into the blocks. Each block is then laid out on the integer
// lattice by a separate walk that knows nothing about separatrices, which confirms it is an
// m x n x o box (or reports that it is not).
#include <algorithm>
#include <deque>
#include <numeric>
#include <unordered_map>

#include "hexmesh/hexmesh.h"

namespace hexquant {
namespace {

// Local edges of each local face.
std::array<std::array<int, 4>, 6> face_edges() {
  std::array<std::array<int, 4>, 6> out{};
  for (int f = 0; f < 6; ++f) {
    int n = 0;
    for (int j = 0; j < 12; ++j) {
      const auto* q = kHexFace[f];
      if (std::find(q, q + 4, kHexEdge[j][0]) != q + 4 &&
          std::find(q, q + 4, kHexEdge[j][1]) != q + 4)
        out[f][n++] = j;
    }
  }
  return out;
}

std::vector<char> trace_separatrices(const HexTopology& t, int& interior) {
  static const auto kFaceEdges = face_edges();
  std::vector<char> sep(t.n_quads(), 0);
  std::deque<int> queue;
  auto mark = [&](int q) {
    if (sep[q]) return;
    sep[q] = 1;
    queue.push_back(q);
  };
  for (int q = 0; q < t.n_quads(); ++q) sep[q] = t.boundary_quad(q);
  for (int e = 0; e < t.n_edges(); ++e) {
    if (!t.singular(e)) continue;
    for (int k = t.edge_quad_offset[e]; k < t.edge_quad_offset[e + 1]; ++k) mark(t.edge_quads[k]);
  }
  while (!queue.empty()) {
    const int q = queue.front();
    queue.pop_front();
    const int h0 = t.quad_hex[q][0] / 6, h1 = t.quad_hex[q][1] / 6;
    for (int le : kFaceEdges[t.quad_hex[q][0] % 6]) {
      const int e = t.hex_edge[h0][le];
      // Irregular edges have all their quads already; at a regular boundary edge the surface
      // ends on the boundary.
      if (t.singular(e) || t.edge_boundary[e]) continue;
      for (int k = t.edge_quad_offset[e]; k < t.edge_quad_offset[e + 1]; ++k) {
        const int o = t.edge_quads[k];
        const int a = t.quad_hex[o][0] / 6, b = t.quad_hex[o][1] / 6;
        if (a != h0 && a != h1 && b != h0 && b != h1) mark(o);  // the opposite quad
      }
    }
  }
  interior = 0;
  for (int q = 0; q < t.n_quads(); ++q) interior += sep[q] && !t.boundary_quad(q);
  return sep;
}

int label_blocks(const HexTopology& t, const std::vector<char>& sep, std::vector<int>& block) {
  const int nh = static_cast<int>(t.hex_quad.size());
  block.assign(nh, -1);
  int n = 0;
  std::vector<int> stack;
  for (int s = 0; s < nh; ++s) {
    if (block[s] >= 0) continue;
    block[s] = n;
    stack.push_back(s);
    while (!stack.empty()) {
      const int h = stack.back();
      stack.pop_back();
      for (int q : t.hex_quad[h]) {
        if (sep[q]) continue;
        const int o = t.quad_hex[q][0] / 6 == h ? t.quad_hex[q][1] / 6 : t.quad_hex[q][0] / 6;
        if (block[o] < 0) {
          block[o] = n;
          stack.push_back(o);
        }
      }
    }
    ++n;
  }
  return n;
}

using Lattice = std::array<long long, 3>;

// Local corner c' of a hex reached through its local face f: the corner across the hex from c.
int flip(int c, int axis) {
  for (int d = 0; d < 8; ++d) {
    bool ok = true;
    for (int a = 0; a < 3; ++a)
      ok = ok && kHexCorner[d][a] == (a == axis ? 1 - kHexCorner[c][a] : kHexCorner[c][a]);
    if (ok) return d;
  }
  return -1;
}

// Corners of one hex form a unit lattice cube in the hex's own corner order.
bool unit_cube(const std::array<Lattice, 8>& x) {
  std::array<Lattice, 3> d;
  const int along[3] = {1, 3, 4};
  for (int a = 0; a < 3; ++a) {
    int nonzero = 0;
    for (int k = 0; k < 3; ++k) {
      d[a][k] = x[along[a]][k] - x[0][k];
      if (d[a][k] != 0) ++nonzero;
      if (d[a][k] < -1 || d[a][k] > 1) return false;
    }
    if (nonzero != 1) return false;
  }
  for (int c = 0; c < 8; ++c)
    for (int k = 0; k < 3; ++k) {
      const long long want = x[0][k] + kHexCorner[c][0] * d[0][k] + kHexCorner[c][1] * d[1][k] +
                             kHexCorner[c][2] * d[2][k];
      if (x[c][k] != want) return false;
    }
  return d[0] != d[1] && d[1] != d[2] && d[0] != d[2];
}

// Lays block b out on the lattice by walking across quads between hexes of the same block.
std::array<int, 3> block_extents(const HexMesh& m, const HexTopology& t,
                                 const std::vector<int>& block, int b, int seed) {
  std::unordered_map<int, Lattice> at;
  std::vector<char> seen(m.hexes.size(), 0);
  std::vector<int> stack{seed}, members;
  for (int c = 0; c < 8; ++c)
    at[m.hexes[seed][c]] = {kHexCorner[c][0], kHexCorner[c][1], kHexCorner[c][2]};
  seen[seed] = 1;
  while (!stack.empty()) {
    const int h = stack.back();
    stack.pop_back();
    members.push_back(h);
    for (int f = 0; f < 6; ++f) {
      const int q = t.hex_quad[h][f];
      if (t.boundary_quad(q)) continue;
      const int side = t.quad_hex[q][0] / 6 == h ? 1 : 0;
      const int o = t.quad_hex[q][side] / 6, of = t.quad_hex[q][side] % 6;
      if (block[o] != b || seen[o]) continue;
      std::array<Lattice, 8> x;
      for (int i = 0; i < 4; ++i) {
        const int co = kHexFace[of][i], v = m.hexes[o][co];
        const int ch = static_cast<int>(std::find(m.hexes[h].begin(), m.hexes[h].end(), v) -
                                        m.hexes[h].begin());
        const Lattice& p = at.at(v);
        const Lattice& behind = at.at(m.hexes[h][flip(ch, f / 2)]);
        x[co] = p;
        for (int k = 0; k < 3; ++k) x[flip(co, of / 2)][k] = 2 * p[k] - behind[k];
      }
      if (!unit_cube(x)) return {0, 0, 0};
      for (int c = 0; c < 8; ++c) {
        const auto [it, inserted] = at.try_emplace(m.hexes[o][c], x[c]);
        if (!inserted && it->second != x[c]) return {0, 0, 0};  // closes up on itself
      }
      seen[o] = 1;
      stack.push_back(o);
    }
  }
  Lattice lo = at.begin()->second, hi = lo;
  std::vector<Lattice> coords;
  for (const auto& [v, p] : at) {
    coords.push_back(p);
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  std::sort(coords.begin(), coords.end());
  if (std::adjacent_find(coords.begin(), coords.end()) != coords.end()) return {0, 0, 0};
  const long long e0 = hi[0] - lo[0], e1 = hi[1] - lo[1], e2 = hi[2] - lo[2];
  if (e0 * e1 * e2 != static_cast<long long>(members.size()) ||
      (e0 + 1) * (e1 + 1) * (e2 + 1) != static_cast<long long>(coords.size()))
    return {0, 0, 0};
  return {static_cast<int>(e0), static_cast<int>(e1), static_cast<int>(e2)};
}

}  // namespace

BaseComplex base_complex(const HexMesh& m, const HexTopology& t) {
  BaseComplex bc;
  bc.separatrix_quad = trace_separatrices(t, bc.interior_separatrix_quads);
  bc.blocks = label_blocks(t, bc.separatrix_quad, bc.hex_block);
  std::vector<int> seed(bc.blocks, -1);
  for (int h = 0; h < static_cast<int>(bc.hex_block.size()); ++h)
    if (seed[bc.hex_block[h]] < 0) seed[bc.hex_block[h]] = h;
  bc.block_extents.resize(bc.blocks);
  for (int b = 0; b < bc.blocks; ++b) {
    bc.block_extents[b] = block_extents(m, t, bc.hex_block, b, seed[b]);
    bc.non_box_blocks += bc.block_extents[b][0] == 0;
  }
  return bc;
}

int SingularGraph::n_links() const {
  int n = 0;
  for (const auto& [k, c] : links) n += c;
  return n;
}
int SingularGraph::n_edges() const {
  int n = 0;
  for (const auto& [k, c] : edges) n += c;
  return n;
}

SingularGraph singular_graph(const HexTopology& t) {
  SingularGraph g;
  const int nv = static_cast<int>(t.vertex_used.size());
  std::vector<std::vector<int>> at(nv);
  for (int e = 0; e < t.n_edges(); ++e) {
    if (!t.singular(e)) continue;
    ++g.edges[{static_cast<bool>(t.edge_boundary[e]), t.valence(e)}];
    for (int v : t.edge_vertices[e]) at[v].push_back(e);
  }
  auto is_node = [&](int v) { return at[v].size() == 1 || at[v].size() >= 3; };
  for (int v = 0; v < nv; ++v) g.nodes += is_node(v);
  std::vector<char> used(t.n_edges(), 0);
  // Walks a link from vertex v along edge e until a node (or back to the start of a cycle).
  auto walk = [&](int v, int e, bool cyclic) {
    const bool boundary = t.edge_boundary[e];
    const int valence = t.valence(e);
    bool mixed = false;
    while (!used[e]) {
      used[e] = 1;
      mixed = mixed || static_cast<bool>(t.edge_boundary[e]) != boundary || t.valence(e) != valence;
      v = t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0];
      if (is_node(v)) break;
      e = at[v][0] == e ? at[v][1] : at[v][0];
    }
    ++g.links[{boundary, valence, cyclic}];
    g.mixed_links += mixed;
  };
  for (int v = 0; v < nv; ++v) {
    if (!is_node(v)) continue;
    for (int e : at[v])
      if (!used[e]) walk(v, e, false);
  }
  for (int e = 0; e < t.n_edges(); ++e)
    if (t.singular(e) && !used[e]) walk(t.edge_vertices[e][0], e, true);
  return g;
}

std::string to_string(const SingularGraph& g) {
  std::string s = std::to_string(g.n_edges()) + " irregular edges, " + std::to_string(g.nodes) +
                  " nodes, " + std::to_string(g.n_links()) + " links";
  for (const auto& [k, n] : g.links) {
    const auto& [boundary, valence, cyclic] = k;
    s += "; " + std::to_string(n) + " x " + (boundary ? "boundary" : "interior") + " valence " +
         std::to_string(valence) + (cyclic ? " cycle" : "");
  }
  return s;
}

}  // namespace hexquant
