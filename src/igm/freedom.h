// SPDX-License-Identifier: MIT
// Mesh freedom where the constraints leave none (issue 13 item 2): exact detection, before any
// solve, of the elements of the tet mesh that no map satisfying the constraints can make
// positive, and of the edges that cause them. Internal to the igm stage.
#pragma once

#include <array>
#include <vector>

#include "igm/system.h"

namespace hexquant::igm {

struct OverConstrained {
  /// Tets whose det J is identically zero: for some coordinate k the four corners have the same
  /// affine expression in the free variables (X = P z + q), e.g. four corners on one integer plane.
  std::vector<int> flat_tets;
  /// Tets whose twelve corner coordinates are all constant (every corner pinned) with det <= 0.
  std::vector<int> forced_tets;
  /// Interior edges (not on the boundary, not singular, not a feature edge, not on a feature
  /// face, not on a wall when the mesh has walls) whose two ends have the same affine expression
  /// in some coordinate: both ends pinned to one integer plane or line while the edge crosses a
  /// block interior, so the tets around it cannot bend. Splitting it frees its midpoint.
  std::vector<int> pinned_edges;
  /// Interior faces (not boundary, feature or wall) whose three corners have the same affine
  /// expression in some coordinate: a face pinned to one integer plane between two tets, so one of
  /// them is folded unless the face can leave the plane (splitting it frees its centroid).
  std::vector<int> pinned_faces;
  bool empty() const {
    return flat_tets.empty() && forced_tets.empty() && pinned_edges.empty() && pinned_faces.empty();
  }
};

/// Decided exactly on the eliminated system (expressions compared as exact rationals).
OverConstrained find_over_constrained(const ParamMesh& pm, const ParamAnalysis& pa,
                                      const IgmSystem& sys);

/// The edges to split so that every over-constrained element gets a free vertex: every pinned
/// edge, and for a flat or forced tet without a pinned edge its interior edge of largest
/// physical length (none if it has no interior edge). Sorted, unique.
std::vector<int> edges_to_split(const ParamMesh& pm, const ParamAnalysis& pa,
                                const OverConstrained& oc);

/// The faces and edges to split so that the given tets (still inverted after untangling) get free
/// vertices nearby: every edge of theirs that is not constrained, and for a tet without one its
/// faces (interior ones first). Appends; the caller sorts.
void freedom_around(const ParamMesh& pm, const ParamAnalysis& pa, const std::vector<int>& tets,
                    std::vector<int>& faces, std::vector<int>& edges);

/// An edge whose ends may legitimately share a coordinate: on the boundary, singular, a feature
/// edge or on a feature face (each aligned by its own constraints).
bool constrained_edge(const ParamMesh& pm, const ParamAnalysis& pa, int e);

}  // namespace hexquant::igm
