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
  /// Per vertex: the patch a new vertex lies on (inside it), -1 for new vertices inside blocks
  /// and for input vertices.
  std::vector<int> vertex_patch;
  int clipped_tets = 0;  // input tets cut into more than one piece
};

/// Clips every tet of every block against the cells of its block's cone, triangulates the pieces
/// canonically and evaluates the cell maps. `cones[b]` belongs to block b of mc.
Result<OverlayMesh> build_overlay(const ParamMesh& pm, const MotorcycleComplex& mc,
                                  const std::vector<BlockCone>& cones);

}  // namespace hexquant::blockwise

namespace hexquant::blockwise {

/// The output ParamMesh of an overlay: walls on the faces that lie on patches of mc, feature
/// faces on those that lie on input feature faces, the input's feature edges and vertices (arcs
/// and nodes keep their mesh edges and vertices).
Result<ParamMesh> assemble_map(const ParamMesh& pm, const MotorcycleComplex& mc, OverlayMesh&& ov);

}  // namespace hexquant::blockwise
