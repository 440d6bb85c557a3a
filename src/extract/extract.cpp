// SPDX-License-Identifier: MIT
// Hex extraction as the pre-image of the integer grid.
//
// A hex of an integer-grid map is a connected component of the pre-image of an open unit cube
// (k, k+1)^3 (hexex.md §1: the hex cells are bounded by the pre-images of the integer planes).
// Instead of HexEx's darts we build these components directly:
//  1. pieces: for every positively oriented tet t and every unit cube c of its chart whose open
//     interior meets the open tet (exact separating-axis test), one piece (t, c); its closure is
//     closed(t) ∩ closed(c).
//  2. cells: two pieces are joined when the open triangle of their common face meets the open
//     cube; the cube is carried across the face by the face transition. A breadth-first search
//     carries each piece's transition into the chart of the cell's first piece, so a cell that
//     wraps around (multi-sheeted, a holonomy inside the cube) is detected exactly.
//  3. corners: every cube corner lying in the closed tet of one of the cell's pieces is located
//     in the relative interior of exactly one tet-mesh simplex (zero pattern of its exact
//     barycentric coordinates) and named by that simplex and its integer parameter in the
//     simplex's canonical chart (hexex.md §3: every grid point is found once, chart-free).
//  4. a cell with 8 consistent, distinct corners is emitted as one hex, in the local frame of its
//     first piece's (positively oriented) chart, i.e. right-handed, in VTK order.
// Defects: inverted tets contribute no pieces, and every cell whose closure touches an inverted
// tet is skipped (no HexEx cancellation, see README); degenerate tets contribute no pieces, face
// crossings into them are bridged to the positive tets on the other side, and grid points that
// collapse onto each other inside them are merged (hexex.md §7, "degenerate cells").
#include <algorithm>

#include "core/predicates.h"
#include "extract/extract.h"
#include "extract/pieces.h"
#include "extract/raster.h"

namespace hexquant {

using namespace extract_detail;

namespace {

constexpr int kBitsToVtk[8] = {0, 1, 3, 2, 4, 5, 7, 6};  // local corner bits (u, v, w) -> VTK

int find_piece(const Pieces& p, int t, const Vec3i& k) {
  auto less = [](const Vec3i& a, const Vec3i& b) {
    return std::lexicographical_compare(a.c.begin(), a.c.end(), b.c.begin(), b.c.end());
  };
  const auto first = p.list.begin() + p.tet_begin[t];
  const auto last = p.list.begin() + p.tet_begin[t + 1];
  const auto it = std::lower_bound(
      first, last, k, [&](const Piece& pc, const Vec3i& key) { return less(pc.k, key); });
  if (it == last || !(it->k == k)) return -1;
  return static_cast<int>(it - p.list.begin());
}

struct CellFlags {
  bool near_inverted = false, open = false, inconsistent = false;
};

/// A piece reached across a face: the piece, and the transition from its chart into the chart
/// of the piece the crossing started from.
struct Crossing {
  int piece;
  GridTransition to_start;
};

/// Pieces on the far side of local face i of piece p; routes through clusters of degenerate tets.
void cross_face(const Context& cx, const Pieces& pcs, int p, int i, std::vector<Crossing>& out,
                CellFlags& flags, ExtractStats& stats) {
  const TetMesh& m = cx.m;
  const Piece& pc = pcs.list[p];
  struct State {
    int tet;
    Vec3i k;
    GridTransition to_start;  // chart of tet -> chart of pc.tet
  };
  std::vector<State> stack;
  std::vector<std::pair<int, Vec3i>> visited;
  auto step = [&](int h, const Vec3i& k, const GridTransition& to_start) {
    const int t2 = m.halfface_tet(h ^ 1);
    if (t2 < 0) {
      flags.open = true;  // an open cube crosses the boundary: boundary not on integer planes
      return;
    }
    const GridTransition tr = cx.halfface_tr(h);
    if (!tr.valid) {
      flags.open = true;
      return;
    }
    const Vec3i k2 = tr.cube(k);
    const GridTransition back = tr.inverse().then(to_start);
    if (cx.kind(t2) < 0 || cx.tet_skipped[t2]) {
      flags.near_inverted = true;
      return;
    }
    if (cx.kind(t2) == 0) {
      for (const auto& [vt, vk] : visited)
        if (vt == t2 && vk == k2) return;
      if (static_cast<int>(visited.size()) >= cx.opt.max_bridge_tets) {
        flags.open = true;
        return;
      }
      visited.push_back({t2, k2});
      stack.push_back({t2, k2, back});
      ++stats.bridged_degenerate_faces;
      return;
    }
    const int q = find_piece(pcs, t2, k2);
    if (q < 0) {
      flags.inconsistent = true;
      return;
    }
    out.push_back({q, back});
  };
  step(m.tet_halfface(pc.tet, i), pc.k, GridTransition{});
  while (!stack.empty()) {
    const State s = stack.back();
    stack.pop_back();
    for (int g = 0; g < 4; ++g) {
      if (!open_face_meets(cx.pm, s.tet, g, s.k)) continue;
      step(m.tet_halfface(s.tet, g), s.k, s.to_start);
    }
  }
}

}  // namespace

Rational parametric_volume(const ParamMesh& pm) {
  Rational sum = 0;
  for (int t = 0; t < pm.mesh.n_tets(); ++t)
    sum += det3(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
  sum /= 6;
  sum.canonicalize();
  return sum;
}

const char* to_string(ExtractMethod m) {
  switch (m) {
    case ExtractMethod::Raster:
      return "raster";
    case ExtractMethod::Pieces:
      return "pieces";
    default:
      return "auto";
  }
}

namespace {

/// The rasterizing extractor (raster.h); false with a reason if the map is outside its contract.
bool extract_by_raster(const ParamMesh& igm, const ParamAnalysis& pa, ExtractResult& res,
                       std::string& reason) {
  RasterMap rm(igm);
  if (!rasterize(pa, rm, reason)) return false;
  std::vector<std::array<int, 8>> hexes;
  if (!assemble_hexes(rm, hexes, reason)) return false;
  ExtractStats& stats = res.stats;
  stats.proper_tets = stats.tets;
  stats.exact_fallback_tets = rm.big_tets;
  stats.grid_points = static_cast<std::int64_t>(rm.recs.size());
  stats.trace_steps = rm.trace_steps;
  stats.cells = static_cast<int>(hexes.size());
  res.mesh.vertices = std::move(rm.positions);
  res.mesh.hexes = std::move(hexes);
  return true;
}

void extract_by_pieces(const ParamMesh& igm, const ParamAnalysis& pa, const ExtractOptions& options,
                       ExtractResult& res) {
  ExtractStats& stats = res.stats;
  const TetMesh& m = igm.mesh;
  Context cx(igm, pa, options);
  prepare(cx, stats);

  // Step 1: pieces (positive tets) and merges (degenerate tets).
  Pieces pcs;
  pcs.tet_begin.assign(m.n_tets() + 1, 0);
  // Oversized tets are skipped like inverted ones; decide them first so that taint is complete.
  for (int t = 0; t < m.n_tets(); ++t)
    if (cx.kind(t) > 0 && tet_too_large(igm, t, options.max_cubes_per_tet)) cx.tet_skipped[t] = 1;
  mark_near_skipped(cx);
  for (int t = 0; t < m.n_tets(); ++t) {
    pcs.tet_begin[t] = static_cast<int>(pcs.list.size());
    const int s = cx.kind(t);
    if (s < 0) continue;
    if (cx.tet_skipped[t]) {
      ++stats.oversized_tets;
      continue;
    }
    stats.exact_fallback_tets += collect_tet(cx, t, pcs, stats) ? 1 : 0;
  }
  pcs.tet_begin[m.n_tets()] = static_cast<int>(pcs.list.size());
  stats.pieces = static_cast<std::int64_t>(pcs.list.size());
  options.logger.verbose("extract: " + std::to_string(stats.pieces) + " tet/cube pieces, " +
                         std::to_string(pcs.nodes.parent.size()) + " grid points");

  // Step 2: cells by breadth-first search over face crossings.
  const int np = static_cast<int>(pcs.list.size());
  std::vector<int> cell_of(np, -1);
  std::vector<GridTransition> to_root(np);
  std::vector<int> order;
  order.reserve(np);
  std::vector<Crossing> crossings;
  std::vector<std::array<int, 8>> hex_nodes;
  for (int start = 0; start < np; ++start) {
    if (cell_of[start] >= 0) continue;
    const int cell = stats.cells++;
    CellFlags flags;
    const std::size_t first = order.size();
    cell_of[start] = cell;
    to_root[start] = GridTransition{};
    order.push_back(start);
    for (std::size_t qi = first; qi < order.size(); ++qi) {
      const int p = order[qi];
      const Piece& pc = pcs.list[p];
      flags.near_inverted = flags.near_inverted || pc.tainted;
      flags.inconsistent = flags.inconsistent || pc.bad_corner;
      for (int i = 0; i < 4; ++i) {
        if (!(pc.face_mask & (1u << i))) continue;
        crossings.clear();
        cross_face(cx, pcs, p, i, crossings, flags, stats);
        for (const Crossing& c : crossings) {
          const GridTransition tr = c.to_start.then(to_root[p]);
          if (cell_of[c.piece] < 0) {
            cell_of[c.piece] = cell;
            to_root[c.piece] = tr;
            order.push_back(c.piece);
          } else if (cell_of[c.piece] != cell || !(to_root[c.piece] == tr)) {
            flags.inconsistent = true;  // multi-sheeted: the cube wraps around a holonomy
          }
        }
      }
    }
    if (flags.near_inverted) {
      ++stats.skipped_cells_near_inverted;
      continue;
    }
    if (flags.open) {
      ++stats.skipped_cells_open;
      continue;
    }
    // Step 3: corners in the root chart's local frame.
    const Vec3i k0 = pcs.list[start].k;
    std::array<int, 8> slot;
    slot.fill(-1);
    bool ok = !flags.inconsistent;
    for (std::size_t qi = first; qi < order.size() && ok; ++qi) {
      const Piece& pc = pcs.list[order[qi]];
      for (int ci = pc.corner_begin; ci < pc.corner_end && ok; ++ci) {
        const CornerRec& cr = pcs.corners[ci];
        const Vec3i c{pc.k[0] + (cr.bits & 1), pc.k[1] + ((cr.bits >> 1) & 1),
                      pc.k[2] + ((cr.bits >> 2) & 1)};
        const Vec3i r = to_root[order[qi]].apply(c) - k0;
        int bits = 0;
        for (int j = 0; j < 3; ++j) {
          if (r[j] < 0 || r[j] > 1) ok = false;
          bits |= static_cast<int>(r[j] & 1) << j;
        }
        if (!ok) break;
        const int node = pcs.nodes.find(cr.node);
        if (slot[bits] >= 0 && slot[bits] != node) ok = false;
        slot[bits] = node;
      }
    }
    for (int s : slot) ok = ok && s >= 0;
    if (!ok) {
      ++stats.skipped_cells_inconsistent;
      continue;
    }
    std::array<int, 8> sorted = slot;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      ++stats.skipped_cells_repeated_vertex;
      continue;
    }
    std::array<int, 8> hex;
    for (int bits = 0; bits < 8; ++bits) hex[kBitsToVtk[bits]] = slot[bits];
    hex_nodes.push_back(hex);
  }

  // Step 4: output vertices, one per used node class; merged classes take the centroid of their
  // members on the boundary if any, else of all members (hexex.md §9).
  NodeTable& nodes = pcs.nodes;
  const int nn = static_cast<int>(nodes.parent.size());
  std::vector<int> out_id(nn, -1);
  for (auto& hex : hex_nodes) {
    for (int& v : hex) {
      if (out_id[v] < 0) {
        out_id[v] = res.mesh.n_vertices();
        res.mesh.vertices.push_back({0, 0, 0});
      }
      v = out_id[v];
    }
  }
  res.mesh.hexes = std::move(hex_nodes);
  std::vector<Vec3d> sum_all(res.mesh.vertices.size(), {0, 0, 0});
  std::vector<Vec3d> sum_bnd(res.mesh.vertices.size(), {0, 0, 0});
  std::vector<int> n_all(res.mesh.vertices.size(), 0), n_bnd(res.mesh.vertices.size(), 0);
  for (int a = 0; a < nn; ++a) {
    const int o = out_id[nodes.find(a)];
    if (o < 0 || !nodes.has_pos[a]) continue;
    sum_all[o] += nodes.pos[a];
    ++n_all[o];
    if (nodes.boundary[a]) {
      sum_bnd[o] += nodes.pos[a];
      ++n_bnd[o];
    }
  }
  for (int o = 0; o < res.mesh.n_vertices(); ++o) {
    if (n_bnd[o] > 0) {
      res.mesh.vertices[o] = n_bnd[o] == 1 ? sum_bnd[o] : (1.0 / n_bnd[o]) * sum_bnd[o];
    } else if (n_all[o] > 0) {
      res.mesh.vertices[o] = n_all[o] == 1 ? sum_all[o] : (1.0 / n_all[o]) * sum_all[o];
    }
  }
}

}  // namespace

Result<ExtractResult> extract_hex_mesh(const ParamMesh& igm, const ParamAnalysis& pa,
                                       const ExtractOptions& options) {
  Stopwatch clock;
  ExtractResult res;
  ExtractStats& stats = res.stats;
  const TetMesh& m = igm.mesh;
  stats.tets = m.n_tets();
  if (static_cast<int>(pa.param_sign.size()) != m.n_tets() ||
      static_cast<int>(pa.face_rotation.size()) != m.n_faces())
    return make_error(ErrorCode::StageFailed, "extract: the analysis does not belong to this map");
  IgmCheckOptions check_options;
  check_options.check_features = false;  // Def. 3 does not require features on the grid
  stats.igm = check_integer_grid_map(igm, pa, check_options);
  if (!stats.igm.grid_ok() && !options.force) {
    return make_error(ErrorCode::InvalidInput,
                      (igm.source.empty() ? std::string("input") : igm.source) +
                          ": not an integer-grid map: " + stats.igm.grid_reason);
  }
  const bool injective =
      std::all_of(pa.param_sign.begin(), pa.param_sign.end(), [](std::int8_t s) { return s > 0; });
  bool done = false;
  if (options.method != ExtractMethod::Pieces && injective && stats.igm.grid_ok()) {
    std::string reason;
    done = extract_by_raster(igm, pa, res, reason);
    if (!done) {
      if (options.method == ExtractMethod::Raster)
        return make_error(ErrorCode::StageFailed, "extract (raster): " + reason);
      const IgmCheck igm_check = std::move(stats.igm);
      res = ExtractResult{};
      stats.tets = m.n_tets();
      stats.igm = igm_check;
      stats.raster_fallback = reason;
      options.logger.info("extract: raster extraction failed (" + reason +
                          "); using the piece extractor");
    } else {
      stats.method = "raster";
    }
  } else if (options.method == ExtractMethod::Raster) {
    return make_error(ErrorCode::InvalidInput,
                      "extract (raster): the map has inverted or degenerate tets or is not an "
                      "integer-grid map");
  }
  if (!done) {
    extract_by_pieces(igm, pa, options, res);
    stats.method = "pieces";
  }
  stats.hexes = res.mesh.n_hexes();
  stats.seconds = clock.seconds();
  options.logger.info("extract: " + std::to_string(stats.hexes) + " hexes, " +
                      std::to_string(res.mesh.n_vertices()) + " vertices" +
                      (stats.skipped_cells() > 0
                           ? ", " + std::to_string(stats.skipped_cells()) + " cells skipped"
                           : std::string()) +
                      " in " + std::to_string(stats.seconds) + " s");
  return res;
}

}  // namespace hexquant
