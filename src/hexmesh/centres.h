// SPDX-License-Identifier: MIT
// Internal to src/hexmesh: the 3D positions of the face and cell centres of the 24-tet split.
#pragma once

#include <vector>

#include "core/rational.h"
#include "hexmesh/hexmesh.h"

namespace hexquant {

/// 3D positions of the split's extra vertices. Only the parameters of the induced map are fixed
/// (0, 1/2, 1); where a centre sits in 3D is free, as long as every tet of the split is positive.
struct SplitCentres {
  std::vector<Vec3d> face;  // per quad
  std::vector<Vec3d> cell;  // per hex
  int moved_faces = 0;      // centres that are not the corner average (positivity repair)
  int moved_cells = 0;
};

/// Starts from the averages of the corners (bilinear/trilinear centres) and, only in hexes whose
/// split has a tet that is not positive (exact orient3d), moves the cell centre into the kernel of
/// its 24 boundary triangles and the centres of the offending quads into the common kernel of
/// their two pyramids (small LPs maximizing the smallest distance, alternating; a move is kept
/// only if it strictly lowers the exact count of non-positive tets it touches). Hexes that stay
/// non-positive are left to the caller's exact check.
SplitCentres place_split_centres(const HexMesh& m, const HexTopology& t);

}  // namespace hexquant
