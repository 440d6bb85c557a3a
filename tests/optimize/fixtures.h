// SPDX-License-Identifier: MIT
// Hex meshes with known answers for the optimize tests.
#pragma once

#include <random>

#include "optimize/optimize.h"

namespace hexquant::test {

/// nx x ny x nz grid of cubes of edge h, VTK corner order; vertex (i, j, k) has index
/// i + (nx + 1) (j + (ny + 1) k).
HexMesh grid_mesh(int nx, int ny, int nz, double h = 1);
int grid_vertex(int nx, int ny, int i, int j, int k);

/// Per-hex 8-corner positivity (exact).
std::vector<char> positive_hexes(const HexMesh& m);
/// Hexes whose exact certificate is Valid.
std::vector<char> certified_hexes(const HexMesh& m);

/// Independent check that every boundary vertex of `m` listed in `on_surface` lies within tol of
/// the reference triangles (brute force over all triangles, in double with the exact distance
/// of the nearest one re-checked by a rational evaluation).
double max_distance_to_triangles(const HexMesh& m, const std::vector<int>& vertices,
                                 const SurfaceReference& ref);
/// Distance of p to the reference's curve edges (brute force).
double distance_to_curves(const Vec3d& p, const SurfaceReference& ref);

/// Hex-mesh boundary vertices (in a quad with one hex), brute force over faces.
std::vector<int> boundary_vertices(const HexMesh& m);

/// The invariants every optimize_hex_mesh result must satisfy against its input (gtest
/// expectations): same connectivity, no positive (certified) hex of `in` stops being positive
/// (certified), boundary vertices within 1e-9 x the bbox diagonal of the reference triangles,
/// vertices on curves stay on curves, corners do not move.
void expect_invariants(const HexMesh& in, const OptimizeResult& r, const SurfaceReference& ref);

}  // namespace hexquant::test
