// SPDX-License-Identifier: MIT
// Synthetic seamless maps with forced motorcycle complexes (mc.md §9.2/§9.3): boxes made of unit
// cells, N-sector prisms around a singular axis, and a ring closed by a translation.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "param/param.h"

namespace hexquant::test {

/// Unit cells (x, y) of a one-layer prism, identity chart; every cell is cut into n^3 sub-cubes of
/// 6 tets (Freudenthal), so walls run through tets unless n == 1.
/// With perturb != 0 every vertex moves by a random rational offset (below 1/(16n)) in each
/// coordinate in which it is not on a boundary plane, so interior walls cut through tets.
ParamMesh grid_prism(const std::vector<std::array<int, 2>>& cells, int n = 1, std::uint64_t perturb = 0);
inline ParamMesh cube(int n = 1) { return grid_prism({{0, 0}}, n); }
inline ParamMesh l_prism(int n = 1, std::uint64_t perturb = 0) {
  return grid_prism({{0, 0}, {1, 0}, {0, 1}}, n, perturb);
}
inline ParamMesh u_prism(int n = 1) { return grid_prism({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}}, n); }
/// N rhombic prisms around a vertical axis, each mapped to the unit cube; neighbouring sectors
/// differ by a quarter turn about w, so the axis is singular for N != 4 (N = 3: valence 3).
ParamMesh sector_prism(int sectors, int n = 1);
/// N trapezoidal prisms around an axis, prism i mapped to [i, i+1] x [0,1]^2, closed by u -> u - N.
ParamMesh ring(int sectors, int n = 1);
/// Replaces every tet's chart by R x + t with a random rotation of Oct and a random rational t.
void scramble(ParamMesh& pm, std::uint64_t seed);

}  // namespace hexquant::test
