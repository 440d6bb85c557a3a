// SPDX-License-Identifier: MIT
// Stage: motorcycle tracing (Brückler et al. 2022, "The 3D Motorcycle Complex"; mc.md §3-§6).
// Computes the walls of the motorcycle complex from a truly seamless map: walls start at interior
// singular edges, concave boundary edges and features, grow as iso-surfaces x_k = c in a brush
// fire ordered by exact parametric distance, and stop at walls, singular edges and the boundary.
// The tet mesh is refined exactly (edge/face/tet splits with rational parameters) so that every
// wall is a union of tet faces. Toroidal blocks (and optionally self-adjacent blocks) are split by
// extra walls, and walls whose removal keeps every block a cuboid are removed (reduction).
//
// Requires: a ParamMesh that is exactly seamless, positively oriented in parameter space, with
//           axis-aligned boundary and singular edges (as `hexquant info --check` accepts).
// Produces: a refined ParamMesh with has_walls = true and wall_face / wall_distance set (boundary
//           faces and feature faces count as walls, as in the MC3D-samples files), the input tet
//           of every refined tet, and the block of every refined tet. This is exactly the input the
//           motorcycle-complex builder (src/mc) consumes; motorcycle_complex_for() runs both and
//           is the one entry every command uses to obtain the MC.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "mc/mc.h"
#include "param/param.h"

namespace hexquant {

struct TraceOptions {
  /// Remove walls whose removal keeps every block a cuboid (mc.md §6). Default on.
  bool reduce = true;
  /// During reduction keep every wall patch that touches a singular arc or node (interior
  /// singular edges and boundary creases). Default off.
  bool keep_singular_walls = false;
  /// Split toroidal blocks (holonomy inside a block) by extra walls. Always needed for a valid
  /// complex; default on.
  bool split_tori = true;
  /// Split blocks that touch themselves across a patch, arc or node by extra walls, and never let
  /// the reduction create such blocks. Default off.
  bool split_self_adjacent = false;
  /// The plane of a splitting wall is free: one through a vertex layer is used only if no other
  /// vertex of the block lies within split_clearance x (median longest edge of the block's tets)
  /// of it, else a plane midway between two layers is tried first (float-born maps have vertices
  /// near every layer, and the exact embedding would cut a needle at each). 0: first seed edge.
  double split_clearance = 1e-2;
  /// Upper bound on splitting rounds (each adds one wall seed), a safety net against loops.
  int max_split_rounds = 10000;
  Logger logger;
};

/// Patch / arc / node / block counts of a wall configuration (mc.md §5.5).
struct ComplexCounts {
  int blocks = 0, patches = 0, arcs = 0, nodes = 0;
  int toroidal_blocks = 0, self_adjacent_blocks = 0;
};

struct TraceStats {
  int tets_in = 0, tets = 0;
  int walls = 0;            // wall faces in the result, boundary and feature faces included
  int interior_walls = 0;   // wall faces that are not boundary faces
  int motorcycles = 0;      // fronts traced (popped and not stale)
  int edge_splits = 0, face_splits = 0, tet_splits = 0;
  /// Smallest parametric volume of a refined tet relative to the input tet it lies in (1 if
  /// nothing was split; a measurement in doubles): how thin the embedding cut its needles.
  double min_volume_ratio = 1;
  ComplexCounts before_reduction, after_reduction;
  int toroidal_found = 0, self_adjacent_found = 0;  // blocks found (over all splitting rounds)
  int torus_splits = 0, self_adjacent_splits = 0;   // seeds spawned to split them
  int removed_patches = 0;
  int removable_left = 0;   // patches the reduction could still remove (always 0 after it ran)
  double seconds_spawn = 0, seconds_trace = 0, seconds_blocks = 0, seconds_split = 0,
         seconds_reduce = 0, seconds_output = 0;
};

struct TraceResult {
  ParamMesh mesh;              // refined mesh with walls
  std::vector<int> input_tet;     // per refined tet: the input tet it lies in
  std::vector<int> input_vertex;  // per refined vertex: the input vertex, or -1 if new
  std::vector<int> block;      // per refined tet: block id (0..blocks-1) after reduction
  TraceStats stats;
};

/// Traces the motorcycle complex. Fails with InvalidInput if the map is not valid (see Requires)
/// and with StageFailed if tracing runs into a degenerate configuration (a tet flat in a wall
/// plane, a front that cannot continue) or a block is not a cuboid.
Result<TraceResult> trace_motorcycle_complex(const ParamMesh& input, const TraceOptions& options = {});

/// Independent check of a trace result against its input: exact volume conservation per input
/// tet, every refined tet inside its input tet, seamlessness and positive orientation, every wall
/// face on an iso-plane of its tets' charts, no edge with exactly one wall face, every block
/// transition-free and a cuboid (box volume == sum of exact tet volumes, every wall face on the
/// box), and (unless allow_self_adjacent) no block meeting itself across a wall face.
/// Returns CheckFailed naming the first violation.
Result<bool> validate_trace(const ParamMesh& input, const TraceResult& result,
                            bool allow_self_adjacent = true);

/// Exact local refinement for later stages (the integer-grid map frees over-constrained elements
/// with it, issue 13): splits the given faces at their centroids, then the given edges at their
/// midpoints, in every tet around them, with the tracer's exact chart, transition and feature
/// inheritance. Faces and edges are given by input vertices (duplicates are ignored). The result
/// has no walls (has_walls = false); every refined tet lies in one input tet.
struct LocalRefinement {
  ParamMesh mesh;
  std::vector<int> input_tet;         // per refined tet: the input tet it lies in
  std::vector<int> vertex_of_input;   // per input vertex: its index in mesh (-1 if unused)
  int faces_split = 0, edges_split = 0;
};
Result<LocalRefinement> refine_locally(const ParamMesh& input, const ParamAnalysis& pa,
                                       const std::vector<std::array<int, 3>>& faces,
                                       const std::vector<std::array<int, 2>>& edges);

/// Counts blocks, patches, arcs and nodes of the walls stored in `pm` (which must have walls),
/// and how many blocks are toroidal or self-adjacent. Used to compare with stored complexes.
Result<ComplexCounts> count_complex(const ParamMesh& pm);

// ---------------------------------------------------------------------------------------------
// The motorcycle complex of an input: traced (default) or from the walls stored in the file.

/// Where the MC comes from. The defaults are the ones QGP3D uses for the paper's pipeline
/// (mc.md §8.1: traceMC(splitTori, splitSelfAdjacent) then reduceMC(preserveSingularWalls,
/// avoidSelfAdjacency, preserveFeatures)): trace, split toroidal and self-adjacent blocks,
/// reduce while keeping the walls at singularities. Feature walls are always preserved by the
/// reduction, and McOptions::features makes features critical.
struct ComplexSource {
  /// Use ParamMesh::wall_face of the input instead of tracing (an input without walls is then
  /// an InvalidInput error). Default off: trace from scratch, ignoring any stored walls.
  bool walls_from_input = false;
  /// TraceOptions::reduce. Default on.
  bool reduce = true;
  /// TraceOptions::keep_singular_walls. Default on (QGP3D: preserveSingularWalls = 1).
  bool keep_singular_walls = true;
  /// TraceOptions::split_self_adjacent. Default on (QGP3D: splitSelfAdjacent = 1).
  bool split_self_adjacent = true;
  /// Run validate_trace() on the trace result before building the MC. Default on.
  bool check_trace = true;
  McOptions mc;  // options of build_motorcycle_complex (features on); its logger is replaced
  Logger logger;  // progress of tracing and of the MC build
};

/// TraceOptions as a ComplexSource asks for them.
TraceOptions trace_options(const ComplexSource& source);

/// The MC together with the mesh it lives on.
struct TracedComplex {
  ParamMesh mesh;           // the input (walls from input) or the refined traced mesh
  ParamAnalysis analysis;   // analyze(mesh)
  MotorcycleComplex mc;     // build_motorcycle_complex(mesh, analysis); not yet validated
  bool traced = false;
  TraceStats trace;         // all zero unless traced
  std::vector<int> input_tet;  // per tet of `mesh`: its input tet (identity if not traced)
  /// Wall-clock seconds per stage in order: "trace", "trace_check" (if traced), "analyze",
  /// then the MC build stages prefixed "build_".
  std::vector<std::pair<std::string, double>> seconds;
};

/// Obtains the MC of `input` as `source` says: traces (trace_motorcycle_complex, checked by
/// validate_trace) and builds the MC on the refined mesh, or builds it from the stored walls.
/// Errors are those of the stages (InvalidInput for an invalid map or missing walls,
/// StageFailed/CheckFailed if tracing fails). The caller validates the MC (validate()).
Result<TracedComplex> motorcycle_complex_for(const ParamMesh& input, const ComplexSource& source = {});

}  // namespace hexquant
