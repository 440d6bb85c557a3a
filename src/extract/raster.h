// SPDX-License-Identifier: MIT
// Internal to the extract stage: the rasterizing extractor for locally injective integer-grid
// maps (every tet positively oriented), in the spirit of HexHex (Kohler et al. 2025,
// ../shared/docs/blockwise.md §6), with exact predicates throughout.
//
//  1. grid points (raster.cpp): per tet, the integer points of its closed parametric image,
//     scanline by scanline; each scanline's exact x-span comes from four integer divisions and
//     the zero pattern of the barycentric coordinates changes only at the span ends. A point is
//     a hex vertex of the simplex containing it in its relative interior (its generator); only
//     that simplex's owner tet numbers it and computes its pre-image, so no hashing is needed.
//  2. corners (raster.cpp): a hex corner is an octant germ {q + e s} at a grid point. It is held
//     by the tet whose closed cone at q contains the octant's diagonal s; if the diagonal runs
//     along a tet face or edge, by the smallest-index tet around it (chart independent).
//  3. hexes (raster_cells.cpp): from one corner, the seven others follow by tracing, inside the
//     open cube, the cube edges' parallels at an infinitesimal offset (symbolic perturbation
//     e s + e^2 v + e^3 u with s, v, u a basis, so the path never meets a tet edge and every
//     exit face is decided by exact signs). Every corner must be claimed by exactly one hex
//     (8 hexes = held corners), else the extraction reports failure and the caller falls back to
//     the defect-tolerant piece extractor.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "extract/extract.h"
#include "extract/raster_geom.h"

namespace hexquant::extract_detail {

/// One grid point of one tet's closed image (every tet containing the point has a record).
struct RasterRecord {
  std::int32_t x = 0, y = 0, z = 0;  // chart coordinates in the record's tet
  std::uint8_t zero = 0;             // local faces i with f_i(q) = 0
  std::uint8_t held = 0;             // octant codes (bit j: s_j = +1) of the corners held here
  std::uint8_t owned = 0;            // this tet owns the point's generator
  std::int32_t vertex = -1;          // hex vertex id (resolved through the generator's owner)
};

struct RasterMap {
  const ParamMesh& pm;
  const TetMesh& m;
  RasterInput in;
  std::vector<FastTransition> face_tr;     // per face: chart of side 0 -> chart of side 1
  std::vector<FastTransition> edge_canon;  // per (tet, local edge): chart -> edge's canonical
  std::vector<int> edge_min_tet;           // corner tie rule along edges
  std::vector<std::int64_t> rec_begin;     // records of tet t: [rec_begin[t], rec_begin[t + 1])
  std::vector<RasterRecord> recs;
  std::vector<Vec3d> positions;  // per hex vertex
  int big_tets = 0;              // tets evaluated with GMP integers
  std::int64_t trace_steps = 0;  // face crossings of the corner traces
  explicit RasterMap(const ParamMesh& p) : pm(p), m(p.mesh), in(p) {}

  FastTransition halfface_tr(int h) const {
    return (h & 1) ? face_tr[h >> 1].inverse() : face_tr[h >> 1];
  }
  /// Record of the chart point q in tet t, or -1.
  std::int64_t find(int t, const Vec3i& q) const;
};

/// Steps 1 and 2. Returns false (with a reason) if the map is outside the fast path's contract
/// (a transition that is not a small grid transition, a coordinate beyond 2^30, a generator
/// whose owner misses the point).
bool rasterize(const ParamAnalysis& pa, RasterMap& rm, std::string& reason);
/// Step 3: the hexes in VTK order; false (with a reason) if tracing or the corner count fails.
bool assemble_hexes(RasterMap& rm, std::vector<std::array<int, 8>>& hexes, std::string& reason);

}  // namespace hexquant::extract_detail
