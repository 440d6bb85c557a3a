// SPDX-License-Identifier: MIT
// Comparison of two hex meshes as the same mesh: a bijection of the vertices by position and the
// same hexes with the same orientation (corner orders equal up to a rotation of the cube).
#pragma once

#include <string>

#include "extract/extract.h"

namespace hexquant::test {

/// Empty if a and b are the same mesh; otherwise the first difference found.
std::string mesh_difference(const HexMesh& a, const HexMesh& b);

}  // namespace hexquant::test
