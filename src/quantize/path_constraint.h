// SPDX-License-Identifier: MIT
// The hand-off from quantization to the integer-grid map: differential path constraints
// (paper Sec. 6.1, eq. 13). A plain data type; produced by the quantize stage, consumed by igm.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/rational.h"

namespace hexquant {

/// One constraint of eq. (13): u(tet_to, vertex_to) - tau(u(tet_from, vertex_from)) = offset,
/// where tau is the composition of the transitions of the crossed half-faces (transition(h) maps
/// the chart of h's tet into the chart of the opposite tet) and offset is expressed in the chart of
/// tet_to. Only the components flagged in `constrained` are imposed (a vertex on a singular link
/// needs integers only across the link, one on a boundary region only along its normal).
struct PathConstraint {
  int vertex_from = -1, vertex_to = -1;  // vertices of the input tet mesh
  int tet_from = -1, tet_to = -1;        // tets containing them (chart of each endpoint)
  /// Half-faces crossed in order: halfface_tet(h_1) == tet_from, the tet behind opposite(h_i) is
  /// the tet of h_{i+1}, and the tet behind opposite(h_k) is tet_to. Empty if tet_from == tet_to.
  std::vector<int> halffaces;
  Vec3i offset;
  std::array<bool, 3> constrained{true, true, true};
};

/// All path constraints of one quantization. The root vertex is pinned to the origin in the chart
/// of root_tet; together with the constraints this fixes every integer degree of freedom of the
/// integer-grid map (paper Sec. 6.1).
struct PathConstraintSet {
  std::int64_t hexes = 0;  // quantized parametric volume (number of hexes)
  double scale = 1.0;      // s of objective (9): target lengths are s * ||phi(a)||
  int root_vertex = -1, root_tet = -1;
  std::vector<PathConstraint> constraints;
};

}  // namespace hexquant
