// SPDX-License-Identifier: MIT
// Test hex meshes built by hand: an nx x ny x nz lattice of hexes in HexMesh corner order.
#pragma once

#include <array>
#include <cmath>

#include "mesh/hex_mesh.h"

namespace hexquant::test {

/// bent = false: unit cubes at integer points; bent = true: a smoothly bent lattice (coordinates
/// that are not short decimals, so bitwise round trips are meaningful; every hex stays positive).
inline HexMesh hex_grid(int nx, int ny, int nz, bool bent) {
  HexMesh m;
  auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.vertices.push_back(bent ? Vec3d{i + 0.1 * std::sin(0.7 * j + 0.3 * k),
                                          j / 3.0 + 0.05 * i * i, k * std::sqrt(2.0) + 0.01 * i * j}
                                  : Vec3d{double(i), double(j), double(k)});
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::array<int, 8> h;
        for (int c = 0; c < 8; ++c)
          h[c] = id(i + kHexCorner[c][0], j + kHexCorner[c][1], k + kHexCorner[c][2]);
        m.hexes.push_back(h);
      }
  return m;
}

}  // namespace hexquant::test
