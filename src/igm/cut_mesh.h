// SPDX-License-Identifier: MIT
// The cut mesh M^c of reparam.md §2: working charts, cut faces grouped into pieces, and the
// vertex copies ("regions"). Internal to the igm stage.
#pragma once

#include <unordered_map>
#include <vector>

#include "core/octahedral.h"
#include "param/param.h"

namespace hexquant::igm {

struct CutMesh {
  /// Per tet: the rigid map G_t from the input chart into the working chart. Tets connected by
  /// identity faces share one G; the G of the resulting components are chosen along a spanning
  /// tree of components so that its faces become identity faces too (re-charting, brief A §5.2).
  std::vector<Transition> chart_map;
  /// Working-chart transitions of the remaining non-identity faces (side 0 -> side 1): the cut S.
  std::unordered_map<int, Transition> cut_transition;
  /// Cut pieces: faces of S joined across edges where exactly two faces of S meet with the same
  /// consistently oriented transition. One translation unknown per piece.
  std::vector<int> face_piece;               // per face, -1 if not in S
  std::vector<std::int8_t> face_source;      // per face in S: (h & 1) of the piece's source side
  std::vector<Transition> piece_transition;  // source -> destination, working charts
  std::vector<int> piece_size;               // number of faces per piece
  /// Vertex copies: corners joined across faces not in S that contain the vertex.
  std::vector<int> corner_region;  // 4 per tet
  std::vector<int> region_vertex;
  int n_regions() const { return static_cast<int>(region_vertex.size()); }
  int n_pieces() const { return static_cast<int>(piece_transition.size()); }
  int region(int t, int local) const {
    return corner_region[4 * static_cast<std::size_t>(t) + local];
  }
  /// Rotation from the input chart of tet t into its working chart.
  Rotation rotation(int t) const { return chart_map[t].rotation; }
  /// Working-chart parameter of corner (t, local) of the input map.
  Vec3Q working_param(const ParamMesh& pm, int t, int local) const {
    return chart_map[t].apply(pm.param(t, local));
  }
};

/// Builds the cut mesh of an exactly seamless map (pa.seamless() required).
CutMesh build_cut_mesh(const ParamMesh& pm, const ParamAnalysis& pa);

}  // namespace hexquant::igm
