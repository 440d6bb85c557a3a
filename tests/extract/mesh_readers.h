// SPDX-License-Identifier: MIT
// Independent readers of the hex mesh formats, written for the tests: they rebuild HexMesh order
// (VTK corner order) from each file's own convention.
#pragma once

#include <string>

#include "extract/extract.h"

namespace hexquant::test {

/// Parses a MEDIT .mesh file (1-based Hexahedra). Fails the current test on syntax errors.
HexMesh read_medit(const std::string& path);
/// Parses a VTK legacy ASCII file of VTK_HEXAHEDRON cells.
HexMesh read_vtk(const std::string& path);
/// Parses an OpenVolumeMesh ASCII file and rebuilds each cell's 8 corners: the first half-face
/// (normal pointing into the cell, OVM's convention) gives corners 0-1-2-3, the neighbours of
/// those across the cell's other faces give 4-5-6-7. `inward_ok` is set to false if any
/// half-face of a cell does not point into it (judged by the cell centroid; for convex cells).
HexMesh read_ovm(const std::string& path, bool* inward_ok = nullptr);

}  // namespace hexquant::test
