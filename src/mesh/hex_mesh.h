// SPDX-License-Identifier: MIT
// A pure hexahedral mesh as a plain value: what extraction produces, what the hex mesh readers
// and writers (io/hex_mesh_io.h) exchange, and what hex-mesh input (requantization) consumes.
#pragma once

#include <array>
#include <vector>

#include "core/rational.h"

namespace hexquant {

/// Local cube coordinates of the 8 corners in HexMesh order (VTK/MEDIT/HexaLab order):
/// 000, 100, 110, 010, 001, 101, 111, 011.
inline constexpr int kHexCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

/// A pure hexahedral mesh. Corner order of every hex is the VTK/MEDIT/HexaLab order of local cube
/// coordinates (kHexCorner): corners 0-1-2-3 form a face whose right-hand normal points towards
/// 4-5-6-7, and corner i+4 is adjacent to corner i.
struct HexMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<int, 8>> hexes;
  int n_vertices() const { return static_cast<int>(vertices.size()); }
  int n_hexes() const { return static_cast<int>(hexes.size()); }
};

}  // namespace hexquant
