// SPDX-License-Identifier: MIT
// Internal to src/mc: the builder's shared scratch state and its stages (build_*.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/mc.h"

namespace hexquant::mc_detail {

struct BuildContext {
  const ParamMesh& pm;
  const ParamAnalysis& pa;
  const McOptions& options;
  MotorcycleComplex& mc;

  std::vector<char> bb;                // per face: block boundary (wall or mesh boundary)
  std::vector<std::int8_t> hf_normal;  // per half-face with a tet: outward normal in block chart
  std::vector<std::int8_t> edge_bb;    // per edge: number of block-boundary faces (capped at 100)
  std::vector<char> arc_edge;          // per edge
  std::vector<int> edge_pos;           // per arc edge: index in its arc's halfedge list

  const TetMesh& mesh() const { return pm.mesh; }
};

/// Halfedge 2e + s starting at vertex `from` on edge e.
int halfedge_from(const TetMesh& m, int e, int from);
int halfedge_tail(const TetMesh& m, int he);
int halfedge_head(const TetMesh& m, int he);
/// The half-face of face f whose tet is t.
inline int halfface_facing(const TetMesh& m, int f, int t) {
  return m.halfface_tet(2 * f) == t ? 2 * f : 2 * f + 1;
}
/// Block-chart parameter of vertex v in tet t.
const Vec3Q& block_param_of(const MotorcycleComplex& mc, const TetMesh& m, int t, int v);
/// Direction of the difference b - a if exactly one coordinate differs, else kNoDir.
Dir difference_dir(const Vec3Q& a, const Vec3Q& b);

/// A maximal run of tets around an edge between two block-boundary faces.
struct Wedge {
  int k0 = 0, k1 = 0;  // first and last index into edge_tets (cyclic for interior edges)
  int h_start = -1;    // block-boundary half-face before tets[k0], facing it
  int h_end = -1;      // block-boundary half-face after tets[k1], facing it
};
/// The wedges around edge e in the order of edge_tets (counter-clockwise around a -> b).
std::vector<Wedge> edge_wedges(const TetMesh& m, const std::vector<char>& bb, int e);

std::string vertex_list(const TetMesh& m, int f);

Result<bool> build_blocks(BuildContext& c);   // blocks, block charts, boxes, wall normals
Result<bool> build_arcs(BuildContext& c);     // arc edges, nodes, arcs
Result<bool> build_patches(BuildContext& c);  // patches, boundary loops, sides
void build_incidences(BuildContext& c);       // wedges, block sides/edges/corners, sectors
void build_critical(BuildContext& c);         // singular links, boundary regions, critical

}  // namespace hexquant::mc_detail
