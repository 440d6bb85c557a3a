// SPDX-License-Identifier: MIT
// Hex-mesh adjacency and the per-hex status the invariants are stated in.
#include <algorithm>

#include "optimize/detail.h"

namespace hexquant::optimize_detail {
namespace {

std::uint64_t key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

void csr(int n, const std::vector<std::pair<int, int>>& pairs, std::vector<int>& offset,
         std::vector<int>& items) {
  offset.assign(n + 1, 0);
  for (const auto& [a, b] : pairs) ++offset[a + 1];
  for (int i = 0; i < n; ++i) offset[i + 1] += offset[i];
  items.assign(pairs.size(), 0);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (const auto& [a, b] : pairs) items[fill[a]++] = b;
}

}  // namespace

HexTopology hex_topology(const HexMesh& m) {
  HexTopology t;
  const int nv = m.n_vertices(), nh = m.n_hexes();
  t.boundary_vertex.assign(nv, 0);
  // Quads: sorted keys, count 1 = boundary.
  struct QuadRec {
    std::array<int, 4> key, cycle;
    int hex;
  };
  std::vector<QuadRec> quads;
  quads.reserve(6 * static_cast<std::size_t>(nh));
  for (int h = 0; h < nh; ++h)
    for (const auto& f : kHexQuad) {
      QuadRec r;
      for (int i = 0; i < 4; ++i) r.cycle[i] = m.hexes[h][f[i]];
      r.key = r.cycle;
      std::sort(r.key.begin(), r.key.end());
      r.hex = h;
      quads.push_back(r);
    }
  std::sort(quads.begin(), quads.end(),
            [](const QuadRec& a, const QuadRec& b) { return a.key < b.key; });
  for (std::size_t i = 0; i < quads.size();) {
    std::size_t j = i;
    while (j < quads.size() && quads[j].key == quads[i].key) ++j;
    if (j - i == 1) {
      t.boundary_quads.push_back(quads[i].cycle);
      t.boundary_quad_hex.push_back(quads[i].hex);
      for (int v : quads[i].cycle) t.boundary_vertex[v] = 1;
    }
    i = j;
  }
  // Edges with their hex counts.
  std::vector<std::uint64_t> ek;
  ek.reserve(12 * static_cast<std::size_t>(nh));
  for (const auto& hex : m.hexes)
    for (const auto& e : kHexEdge) ek.push_back(key(hex[e[0]], hex[e[1]]));
  std::sort(ek.begin(), ek.end());
  std::vector<std::uint64_t> bk;
  for (const auto& q : t.boundary_quads)
    for (int i = 0; i < 4; ++i) bk.push_back(key(q[i], q[(i + 1) % 4]));
  std::sort(bk.begin(), bk.end());
  bk.erase(std::unique(bk.begin(), bk.end()), bk.end());
  t.crease_degree.assign(nv, 0);
  std::vector<std::pair<int, int>> nbr;
  for (std::size_t i = 0; i < ek.size();) {
    std::size_t j = i;
    while (j < ek.size() && ek[j] == ek[i]) ++j;
    const int a = static_cast<int>(ek[i] >> 32), b = static_cast<int>(ek[i] & 0xffffffffu);
    const bool bnd = std::binary_search(bk.begin(), bk.end(), ek[i]);
    t.edges.push_back({a, b});
    t.edge_hexes.push_back(static_cast<int>(j - i));
    t.edge_boundary.push_back(bnd ? 1 : 0);
    if (bnd && j - i != 2) {
      ++t.crease_degree[a];
      ++t.crease_degree[b];
    }
    nbr.push_back({a, b});
    nbr.push_back({b, a});
    i = j;
  }
  csr(nv, nbr, t.neighbor_offset, t.vertex_neighbors);
  std::vector<std::pair<int, int>> vh;
  vh.reserve(8 * static_cast<std::size_t>(nh));
  for (int h = 0; h < nh; ++h) {
    std::array<int, 8> s = m.hexes[h];
    std::sort(s.begin(), s.end());
    for (int c = 0; c < 8; ++c)
      if (c == 0 || s[c] != s[c - 1]) vh.push_back({s[c], h});
  }
  csr(nv, vh, t.hex_offset, t.vertex_hexes);
  return t;
}

std::int8_t hex_status_of(const Hex& x, int certificate_depth) {
  if (!corners_positive(x)) return 0;
  return certify_hex(x, certificate_depth).status == HexValidity::Valid ? 2 : 1;
}

std::vector<std::int8_t> hex_status(const HexMesh& m, int certificate_depth) {
  std::vector<std::int8_t> s(m.n_hexes());
  for (int h = 0; h < m.n_hexes(); ++h) s[h] = hex_status_of(hex_corners(m, h), certificate_depth);
  return s;
}

}  // namespace hexquant::optimize_detail
