// SPDX-License-Identifier: MIT
// Internal to the optimize stage: one optimization problem over a set of free vertices (the
// affine reduction of hexopt.md §4: interior vertices free in 3D, surface vertices in their
// tangent plane, feature vertices along their curve), flip-free snapping back onto the surface
// and the revert closure that enforces "no hex loses its status".
#pragma once

#include <cstdint>
#include <vector>

#include "optimize/detail.h"
#include "untangle/untangle.h"

namespace hexquant::optimize_detail {

/// Everything the phases share.
struct Workspace {
  HexMesh mesh;  // current positions
  const HexTopology& topo;
  const SurfaceProjector& proj;
  const std::vector<VertexClass>& cls;
  const OptimizeOptions& options;
  OptimizeReport& report;
  std::vector<std::int8_t> status;  // current per-hex status (hex_status_of)
  std::vector<char> use58;          // hexes whose 58 tets enter the energy
  CpuStopwatch clock;               // the stage's budget (options.time_limit_seconds) is CPU time
  std::vector<char> pinned;         // held where they are for now (boundary recovery); empty: none
  // Scratch per vertex / per hex (-1 / 0 between uses, sized on first use) so that one round
  // costs in proportion to its free vertices, not to the mesh (issue 14: linear in hexes).
  std::vector<int> vertex_slot, hex_slot;
  std::vector<char> hex_mark;
  bool movable(int v) const {
    if (!pinned.empty() && pinned[v]) return false;
    return cls[v].kind == VertexKind::Interior || cls[v].kind == VertexKind::Surface ||
           cls[v].kind == VertexKind::Feature;
  }
  double time_left() const { return options.time_limit_seconds - clock.seconds(); }
};

/// Volume of all hexes of `m`, and of the hexes around vertex v of the workspace's mesh
/// (trilinear volumes, hex_volume): the volume guards of smoothing and boundary recovery.
double total_hex_volume(const HexMesh& m);
double hex_volume_around(const Workspace& ws, int v);

/// Vertices within `rings` hex rings of the seed hexes that may move.
std::vector<int> free_vertices_around(const Workspace& ws, const std::vector<int>& seed_hexes,
                                      int rings);
/// Hexes with at least one vertex in `free`.
std::vector<int> hexes_touching(const Workspace& ws, const std::vector<int>& free);

/// How hard one round tries: keep improving once untangled (smoothing), eps-continuation rounds,
/// rounds without progress before giving up.
struct RoundBudget {
  bool improve = false;
  int max_outer = 60;
  int stall_rounds = 10;
};

/// One untangle/smooth round over the free vertices: builds the affine map and simplex set,
/// calls untangle(), snaps the moved boundary vertices back (flip-free) and restores vertices
/// until no hex's status is below its status at the start of the round. Returns the untangler's
/// report; ws.mesh and ws.status are updated.
UntangleReport optimize_round(Workspace& ws, const std::vector<int>& free,
                              const RoundBudget& budget);

/// Splits the free vertices of one round into parts of at most `max_part` vertices solved one
/// after the other (block Gauss-Seidel; each part sees the parts before it moved): connected
/// components of the free set (vertices sharing a hex), a component larger than `max_part` cut
/// into breadth-first balls grown from its seed hexes. One untangle() on the whole free set would
/// factor a 3D sparse system whose cost grows like its size squared.
std::vector<std::vector<int>> split_free_set(Workspace& ws, const std::vector<int>& free,
                                             const std::vector<int>& seed_hexes, int max_part);

/// Restores vertices of `cur` from `prev` until every hex in `hexes` (and every hex touching a
/// restored vertex) has status >= floor[h]. Returns the number of restored vertices.
int revert_closure(Workspace& ws, const HexMesh& prev, const std::vector<std::int8_t>& floor,
                   std::vector<int> hexes);

/// Projects every constrained vertex onto its patch or curve, flip-free: x(a) = snap((1-a) x_old
/// + a x_new) for a = 1, 1/2, ..., 2^-10; the first a that keeps every incident hex that was
/// corner-positive before corner-positive (exact) wins; otherwise x_old is kept.
/// `before[i]` is the position of verts[i] before the move.
void snap_vertices(Workspace& ws, const std::vector<int>& verts, const std::vector<Vec3d>& before);

/// Local pass raising the minimum scaled Jacobian: for the worst hexes, moves each of their
/// vertices along the gradient of a soft minimum of the corner scaled Jacobians of its hexes,
/// accepting a move only if that local minimum rises, no hex loses its status and, for a
/// boundary vertex, neither the chord of its quads (against `input`) nor the volume error grows
/// past its budget (BoundaryGuard in geometry.cpp).
int improve_minimum(Workspace& ws, const HexMesh& input, int passes);

/// Moves boundary vertices back towards their `original` positions (on the surface) where that
/// lowers their chord distance, keeps every hex's status and keeps the hexes at the vertex above
/// the current global minimum scaled Jacobian: untangling frees whole neighbourhoods, and the
/// boundary part of that freedom costs Hausdorff distance and volume. Returns accepted moves.
int pull_back(Workspace& ws, const HexMesh& original);

/// Scaled Jacobian (8-corner) of hex h at the current positions.
double hex_sj(const Workspace& ws, int h);

}  // namespace hexquant::optimize_detail
