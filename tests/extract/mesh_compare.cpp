// SPDX-License-Identifier: MIT
#include "extract/mesh_compare.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace hexquant::test {
namespace {

constexpr int kBitsToVtk[8] = {0, 1, 3, 2, 4, 5, 7, 6};

/// The 24 rotations of the cube as permutations of the VTK corner indices.
std::vector<std::array<int, 8>> cube_rotations() {
  std::vector<std::array<int, 8>> out;
  std::array<int, 3> perm{0, 1, 2};
  do {
    const int parity = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
    for (int signs = 0; signs < 8; ++signs) {
      const int flips = std::popcount(static_cast<unsigned>(signs));
      if ((parity + flips) % 2 != 0) continue;  // det = +1 only
      std::array<int, 8> r{};
      for (int bits = 0; bits < 8; ++bits) {
        int nb = 0;
        for (int i = 0; i < 3; ++i) nb |= (((bits >> perm[i]) & 1) ^ ((signs >> i) & 1)) << i;
        r[kBitsToVtk[bits]] = kBitsToVtk[nb];
      }
      out.push_back(r);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

std::vector<std::array<int, 8>> canonical_hexes(const HexMesh& m, const std::vector<int>& rank) {
  static const auto rotations = cube_rotations();
  std::vector<std::array<int, 8>> out;
  out.reserve(m.hexes.size());
  for (const auto& h : m.hexes) {
    std::array<int, 8> best{};
    bool first = true;
    for (const auto& r : rotations) {
      std::array<int, 8> c{};
      for (int i = 0; i < 8; ++i) c[r[i]] = rank[h[i]];
      if (first || c < best) best = c;
      first = false;
    }
    out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// rank[v] = position of vertex v in the sorted vertex list; false if two vertices coincide.
bool position_ranks(const HexMesh& m, std::vector<int>& rank, std::vector<Vec3d>& sorted) {
  std::vector<int> order(m.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) { return m.vertices[a].c < m.vertices[b].c; };
  std::sort(order.begin(), order.end(), less);
  rank.assign(order.size(), 0);
  sorted.clear();
  for (std::size_t i = 0; i < order.size(); ++i) {
    rank[order[i]] = static_cast<int>(i);
    sorted.push_back(m.vertices[order[i]]);
    if (i > 0 && sorted[i] == sorted[i - 1]) return false;
  }
  return true;
}

}  // namespace

std::string mesh_difference(const HexMesh& a, const HexMesh& b) {
  if (a.n_hexes() != b.n_hexes())
    return std::to_string(a.n_hexes()) + " vs " + std::to_string(b.n_hexes()) + " hexes";
  if (a.n_vertices() != b.n_vertices())
    return std::to_string(a.n_vertices()) + " vs " + std::to_string(b.n_vertices()) + " vertices";
  std::vector<int> ra, rb;
  std::vector<Vec3d> pa, pb;
  if (!position_ranks(a, ra, pa) || !position_ranks(b, rb, pb))
    return "two vertices have the same position";
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (!(pa[i] == pb[i]))
      return "vertex positions differ (sorted index " + std::to_string(i) + ")";
  }
  const auto ha = canonical_hexes(a, ra), hb = canonical_hexes(b, rb);
  for (std::size_t i = 0; i < ha.size(); ++i)
    if (ha[i] != hb[i]) return "hexes differ (sorted index " + std::to_string(i) + ")";
  return "";
}

}  // namespace hexquant::test
