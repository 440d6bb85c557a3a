// SPDX-License-Identifier: MIT
// Internal to the blockwise layout (layout.cpp, layout_lp.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "blockwise/layout.h"

namespace hexquant::blockwise::detail {

/// Union-find over values v(x) in {+-v(root)} (parity), with a "forced zero" flag per root: a
/// class whose elements are tied with both parities, or that holds a pinned element, is 0.
class ParityUnionFind {
 public:
  explicit ParityUnionFind(int n) : parent_(n), parity_(n, 1), zero_(n, 0), why_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  /// Root of x; `p` gets the parity with v(x) = p * v(root).
  int find(int x, int& p) {
    int r = x, acc = 1;
    while (parent_[r] != r) {
      acc *= parity_[r];
      r = parent_[r];
    }
    int cur = x, cur_par = acc;
    while (parent_[cur] != cur) {  // path compression, keeping parities relative to the root
      const int next = parent_[cur];
      const int next_par = cur_par * parity_[cur];
      parent_[cur] = r;
      parity_[cur] = static_cast<std::int8_t>(cur_par);
      cur = next;
      cur_par = next_par;
    }
    p = acc;
    return r;
  }
  /// Ties v(x) = s * v(y).
  void unite(int x, int y, int s) {
    int px = 1, py = 1;
    const int rx = find(x, px), ry = find(y, py);
    if (rx == ry) {
      if (px != s * py) zero_[rx] = 1;
      return;
    }
    parent_[rx] = ry;
    parity_[rx] = static_cast<std::int8_t>(px * s * py);
    zero_[ry] = zero_[ry] | zero_[rx];
    if (why_[ry].empty()) why_[ry] = std::move(why_[rx]);
  }
  /// Forces v(x) = 0; `why` names the critical entity (kept per class, for messages).
  void pin(int x, const std::string& why) {
    int p = 1;
    const int r = find(x, p);
    zero_[r] = 1;
    if (why_[r].empty()) why_[r] = why;
  }
  const std::string& why(int x) {
    int p = 1;
    return why_[find(x, p)];
  }
  bool zero(int root) const { return zero_[root] != 0; }

 private:
  std::vector<int> parent_;
  std::vector<std::int8_t> parity_;
  std::vector<char> zero_;
  std::vector<std::string> why_;
};

/// The two node occurrences of every arc wedge (same order as Arc::wedges).
struct WedgeEnds {
  int from = -1, to = -1;
};

/// Sheet elements (3 * occurrence + axis) whose displacements must be one affine function of the
/// elements' in-plane quantized coordinates uv (zero-patch sides and normals, zero-block faces):
/// the first-order shape of a zero element is then a convex strip or slab.
struct AffineGroup {
  std::vector<int> elements;
  std::vector<std::array<std::int64_t, 2>> uv;
};

/// The affine variant of the collapse plan: the groups as affine constraints instead of ties,
/// solved by exact elimination and a linear program for the strict zero-arc inequalities. `uf`
/// holds the pins and the exact ties (links, zero arcs). Returns D per sheet element.
Result<std::vector<Rational>> affine_displacements(const MotorcycleComplex& mc,
                                                   const std::vector<std::int64_t>& length,
                                                   const std::vector<std::vector<WedgeEnds>>& ends,
                                                   const std::vector<AffineGroup>& groups,
                                                   ParityUnionFind& uf, int n_elements);

}  // namespace hexquant::blockwise::detail
