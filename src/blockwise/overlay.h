// SPDX-License-Identifier: MIT
// Internal to the blockwise stage: the overlay of the tet mesh with the cone cells of every block
// (step 3 of blockwise.h) and the map on it.
#pragma once

#include <vector>

#include "blockwise/cone.h"
#include "core/error.h"
#include "mc/mc.h"
#include "param/param.h"

namespace hexquant::blockwise {

struct OverlayMesh {
  std::vector<Vec3d> positions;  // input vertices first, with their ids
  std::vector<std::array<int, 4>> tets;
  std::vector<Vec3Q> chart;  // 4 per tet: the map in the layout chart of the tet's block
  std::vector<int> origin;   // per tet: the input tet it lies in
  /// Per vertex: the one patch it lies on, -1 inside a block, -2 on several patches (arcs, nodes).
  std::vector<int> vertex_patch;
  int clipped_tets = 0;      // input tets clipped against the cone cells
  int multi_piece_tets = 0;  // clipped tets that the cells cut into more than one piece
  int subdivided_tets = 0;   // unclipped tets coned from their centroid (points on their faces)
  int rounds = 0;            // rounds of the selective overlay
};

/// The map H o phi (H the cone map of each block) on a refinement of the tet mesh: tets on which
/// its interpolation is positive are kept, the others are clipped against the cone cells, their
/// neighbours subdivided conformingly (selective.cpp). `cones[b]` belongs to block b of mc. With
/// check_tiling, also checks exactly that the pieces of every clipped tet have its volume.
Result<OverlayMesh> build_overlay(const ParamMesh& pm, const MotorcycleComplex& mc,
                                  const std::vector<BlockCone>& cones, bool check_tiling);

}  // namespace hexquant::blockwise

namespace hexquant::blockwise {

/// The output ParamMesh of an overlay: walls on the faces that lie on patches of mc, feature
/// faces on those that lie on input feature faces, the input's feature edges and vertices (arcs
/// and nodes keep their mesh edges and vertices).
Result<ParamMesh> assemble_map(const ParamMesh& pm, const MotorcycleComplex& mc, OverlayMesh&& ov);

}  // namespace hexquant::blockwise

namespace hexquant::blockwise {

/// Replaces the chart values of the vertices by the nearest doubles in one chart (integers stay
/// exact, so the critical coordinates keep their integer planes and lines), mapped exactly into
/// the other charts by the patch transitions (so the transitions stay the same integer ones).
/// Vertices of tets that this would make non-positive, and vertices on arcs and nodes, keep their
/// exact values. Returns the number of vertices kept exact.
int round_new_vertices(const MotorcycleComplex& mc, OverlayMesh& ov, int n_input_vertices);

}  // namespace hexquant::blockwise
