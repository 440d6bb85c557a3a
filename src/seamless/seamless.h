// SPDX-License-Identifier: MIT
// Stage 1b, sanitization: decide whether a seamless map is *truly* seamless (every relation holds
// exactly), and make a floating-point map truly seamless with exact rational charts
// (../shared/docs/sanitize.md, the TrulySeamless3D approach).
//
// Requires: a ParamMesh (param/param.h) whose tets are all positively oriented in parameter space
//           and whose transitions, boundary faces, feature faces and feature edges are nearly
//           seamless / aligned (see SanitizeOptions for the snapping criterion).
// Produces: a ParamMesh with the same mesh, walls and features and exact charts on which the
//           invariants (T), (B), (S), (E), (O) of check_truly_seamless() hold; a SanitizeReport.
//
// Method (sanitize.cpp, system.cpp). Rotations are snapped to Oct and alignment axes chosen per
// face; an interior face whose snapped rotation is the identity and whose translation is at the
// residual level is continuous (identity transition), every other interior face is a cut face.
// The copies of a vertex split into sectors (its tets connected through continuous faces). Cut
// faces group into cut sheets (one transition (R, t) each), boundary/feature faces into aligned
// sheets (one plane value each). The unknowns are the sector values, sheet translations and plane
// values, tied by integer equations with coefficients in {-1, 0, 1}: x_B = R x_A + t per cut
// face and vertex (T), x_A[axis] = plane (B), and equal coordinates along feature edges (E).
// A spanning forest of these equations fills almost every sector by exact propagation from a
// root; the equations off the forest are the consistency conditions at *nodes* (vertices where
// independently chosen copies meet: singular and feature curves, sheet crossings). They form the
// small integer system over node-sector unknowns, sheet translations and plane values, solved by
// exact rational elimination with the free variables kept at their input values. Singular-edge
// alignment (S) follows from (T) (both endpoints are fixed points of the holonomy) and from (B)
// at boundary creases; feature edges and boundary folds (full turns) get explicit (E)
// equations, and a singular edge that the equations leave unaligned (identity holonomy with a
// non-flat angle) is aligned explicitly in a second solve.
// Every result is re-verified exactly; one that fails is an error, never a success.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "param/param.h"

namespace hexquant {

/// Outcome of the exact check of the invariants of a truly seamless map. Each list names the
/// offending elements (ids); all lists empty <=> ok().
struct SeamlessCheck {
  /// (T) interior faces without one Oct rotation + one translation for all three vertices.
  std::vector<int> non_seamless_faces;
  /// (B) boundary faces and feature faces (either side) without exactly one constant coordinate;
  /// with `walls`, also interior wall faces.
  std::vector<int> unaligned_faces;
  /// (S) singular edges not constant in exactly two coordinates in every incident chart.
  std::vector<int> unaligned_singular_edges;
  /// (S) edges whose singularity cannot be decided (e.g. third-turn holonomy); only listed when
  /// (T) and (O) hold, since otherwise they are a consequence of those failures.
  std::vector<int> undecided_edges;
  /// (E) feature edges not constant in exactly two coordinates in every incident chart.
  std::vector<int> unaligned_feature_edges;
  /// (O) tets with negative resp. zero parametric volume (exact orient3d).
  std::vector<int> inverted_tets, degenerate_tets;

  bool ok() const {
    return non_seamless_faces.empty() && unaligned_faces.empty() &&
           unaligned_singular_edges.empty() && undecided_edges.empty() &&
           unaligned_feature_edges.empty() && inverted_tets.empty() && degenerate_tets.empty();
  }
  /// "truly seamless", or one clause per failed invariant naming the count and the first
  /// elements, e.g. "(T) 3 non-seamless interior faces (face 17, 230, 231)".
  std::string message() const;
};

/// Exact check of (T), (B), (S), (E), (O). `pa` must be analyze(pm) with singularities.
/// With `walls` (and pm.has_walls), (B) also covers the wall faces of the file on both sides,
/// as the motorcycle complex built from them requires. Linear in the mesh size; exact.
SeamlessCheck check_truly_seamless(const ParamMesh& pm, const ParamAnalysis& pa,
                                   bool walls = false);

struct SanitizeOptions {
  /// Sanitize even if the input passes the exact check (TS3D's --force-sanitization).
  bool force = false;
  /// Re-chart along a breadth-first spanning tree of the tets first (TS3D §5.2): every tree face
  /// becomes continuous, so only a cut graph keeps non-identity transitions (fewer cut sheets when
  /// the input uses many small charts). The output is in the new charts; displacements are
  /// measured in each tet's own input chart (re-charting is a rigid change of chart).
  bool recharts = false;
  /// Also align the wall faces of the file (ParamMesh::wall_face), like feature faces: each is
  /// snapped to one axis and lies exactly on its plane on both sides, and the check includes
  /// them (check_truly_seamless(..., walls = true)). For callers that build the motorcycle
  /// complex from the file's walls; walls that are not nearly axis-aligned then fail snapping.
  bool align_walls = false;
  /// Snapping criterion, per face, in units of the face's longest parametric edge L (both
  /// sides): the best of the 24 rotations must have residual rho1 <= snap_tolerance * L
  /// (residual = Euclidean norm of the mismatch of the three rotated edge vectors), and the second
  /// best rho2 >= snap_margin * rho1. Boundary and feature faces: the coordinate of least
  /// variation (max - min over the three vertices) must vary by <= snap_tolerance * L and the
  /// second least by >= snap_margin times that. Feature edges: the off-axis extent must be
  /// <= snap_tolerance times the edge length. Violations fail with "not nearly seamless".
  /// Exception for needle faces (within tolerance but below the margin: two candidates fit
  /// nearly equally): an interior face takes the candidate rotation under which most of its
  /// interior edges close with identity holonomy, a boundary face the axis of a decided
  /// neighbour on the same plane. Clusters of such faces (noise as large as the faces) take the
  /// rotation the decided faces transport around them (two rings of tets, used only if their
  /// cycles close), and a tet enclosed by undecided faces the chart of its neighbours when every
  /// fitting chart keeps its boundary axes (then the choice is a gauge); only faces that none of
  /// these decides fail.
  double snap_tolerance = 0.05;
  double snap_margin = 10.0;
  /// Absolute floor of the snapping and identity tolerances, relative to the diagonal of the
  /// parametric bounding box: floating-point noise is absolute, so on a finer mesh of the same map
  /// (or on needle faces) the per-element criteria alone would call faces too far whose best
  /// rotation still wins by the margin. With it, a finer mesh is never harder to sanitize.
  double snap_absolute = 2e-5;
  /// An interior face with identity rotation is continuous when every vertex moves by at most
  /// identity_tolerance * L (max norm) across it; otherwise it is a cut face with a
  /// translation-only transition (both choices give a valid map, this keeps the system small).
  double identity_tolerance = 0.05;
  /// Round the free values onto one dyadic grid (spacing 2^(e-48) with 2^e >= max |parameter|)
  /// so that the sanitized values are exactly representable as doubles (moves values by at most
  /// 2^-49 of the largest parameter). Vertices untouched by any equation keep their input values.
  bool double_grid = true;
  /// Snapping to the structure (structure.cpp, issue 16): every vertex within
  /// structure_tolerance x (longest parametric edge of the tet) of a plane the motorcycle walls can
  /// follow (planes through interior singular edges, concave boundary creases, features, carried
  /// through the whole map) is tied to it exactly, and two such planes that close together become
  /// one, as equations of the exact system; vertices whose ties would flip a tet are released and
  /// the system is solved again. The tracer then meets these vertices instead of cutting needles.
  /// A map that is already truly seamless is sanitized only if it has such near misses and was
  /// not written with exact rationals (ParamMesh::rational_tokens: taken as exact intent). 0: off.
  double structure_tolerance = 1e-2;
  bool structure_merges = true;
  /// Also tie the cluster of gaps at the measured noise of the input (absolute: the largest
  /// snapping residual per coordinate), up to structure_tolerance x the local edge length. Noise
  /// is absolute, so relative to small tets it reaches the gaps the map's own geometry has and
  /// the relative tolerance alone (an empty decade above the noise) finds nothing to separate.
  bool structure_noise = true;
  Logger logger;
};

/// What the snapping to the structure did (SanitizeOptions::structure_tolerance).
struct StructureReport {
  double tolerance = 0;  ///< relative to the longest parametric edge of the tet
  /// Absolute tolerance (parametric units) chosen from the measured noise of the input (the end
  /// of the cluster of gaps at that level; capped at structure_tolerance x local edge length):
  /// a vertex is tied when within either tolerance. 0: none (exact input or no such cluster).
  double tolerance_absolute = 0;
  double noise = 0;         ///< measured noise: largest snapping residual per coordinate (absolute)
  int planes = 0;           ///< distinct planes carried by the flood
  std::int64_t visits = 0;  ///< (tet, plane) pairs of the flood
  bool truncated = false;   ///< the flood hit its safety cap
  int near_misses = 0;      ///< vertex copies within tolerance of a plane but not on it (input)
  int vertex_rows = 0;      ///< vertex-on-plane equations
  int merge_rows = 0;       ///< plane-on-plane equations
  int released_vertices = 0;  ///< vertices untied because a tie flipped a tet
  int released_merges = 0;    ///< plane merges undone because they flattened tets
  bool merges_dropped = false, dropped = false;  ///< fallbacks after flips
};

struct SanitizeReport {
  bool ran = false;               ///< false: the input passed the check and was returned as is
  bool already_seamless = false;  ///< the input passed the exact check
  bool recharted = false;
  /// Max over tet corners of the Euclidean distance between input and sanitized parameter,
  /// measured in the tet's own input chart; and the same divided by the diagonal of the
  /// parametric bounding box of the input (all corners of all charts).
  double max_displacement = 0, max_displacement_relative = 0, bbox_diagonal = 0;
  int cut_sheets = 0, boundary_sheets = 0, feature_sheets = 0;  ///< feature: incl. wall sheets
  int sheets() const { return cut_sheets + boundary_sheets + feature_sheets; }
  int cut_faces = 0;     ///< interior faces with a non-identity transition (after re-charting)
  int branch_edges = 0;  ///< singular, feature and non-manifold sheet-crossing edges
  int branches = 0;      ///< chains of branch edges between vertices with != 2 branch edges
  int nodes = 0;         ///< vertices whose sector values enter the node system
  int node_sectors = 0;  ///< sectors of those vertices
  int sectors = 0;       ///< sectors of all vertices touching a sheet
  int equations = 0;     ///< non-trivial consistency equations of the node system
  int unknowns = 0;      ///< unknowns of the node system
  int rank = 0;          ///< rank of the node system (free variables = unknowns - rank)
  int extra_edge_constraints = 0;  ///< edges aligned in a second round (see sanitize.cpp)
  /// Tets that the solve flipped (slivers thinner than the noise) made positive again by moving
  /// repaired_vertices within the coordinates no equation fixes (repair.cpp); the result is
  /// checked like every other.
  int repaired_tets = 0, repaired_vertices = 0;
  bool double_exact = false;  ///< every sanitized value is exactly a double
  StructureReport structure;
  double seconds = 0;          ///< of the whole call (check included)
  SeamlessCheck verification;  ///< exact re-verification of the result (ok() on success)
};

struct SanitizeResult {
  ParamMesh mesh;
  ParamAnalysis analysis;  ///< analyze(mesh), exact
  SanitizeReport report;
};

/// Returns a truly seamless copy of `pm` (or `pm` itself, ran == false, when it already passes
/// the check and options.force is off). Errors:
///  - "input has N flipped/degenerate tets in parameter space: ..." (never repaired; this one is
///    ErrorCode::InvalidInput, CLI exit 3, as in every stage; all others SanitizeFailed, exit 4);
///  - "input is not nearly seamless: rotation snapping at face F is ambiguous/too far ..."
///    (also for boundary/feature faces and feature edges that are not nearly aligned);
///  - "sanitized map has N flipped/degenerate tets: ..." (snapping moved a vertex of a sliver and
///    no move within the coordinates the equations leave free makes its star positive);
///  - "sanitized map fails the exact check: ..." (e.g. a singular edge whose holonomy is not a
///    rotation about a coordinate axis).
/// A sheet can never lack anchors here: sheet translations and plane values are unknowns of the
/// system (kept at their input estimates when free), not derived from node pairs as in TS3D.
Result<SanitizeResult> sanitize(const ParamMesh& pm, const SanitizeOptions& options = {});

/// What another command needs to print about the automatic sanitization.
struct SanitizeSummary {
  bool ran = false;
  double max_displacement = 0, max_displacement_relative = 0, seconds = 0;
  StructureReport structure;
  /// "sanitize: ran, max displacement 3.2e-09 (1.1e-10 of bbox), 0.21 s" or
  /// "sanitize: skipped (already truly seamless), 0.05 s".
  std::string line() const;
};

/// Runs the check and, if it fails, sanitizes `pm` in place. On success `analysis` (if given)
/// receives analyze() of the final map, so callers need not recompute it. On error `pm` is
/// unchanged.
Result<SanitizeSummary> ensure_truly_seamless(ParamMesh& pm, const SanitizeOptions& options = {},
                                              ParamAnalysis* analysis = nullptr);

/// True iff every chart value is exactly representable as a double.
bool is_double_exact(const ParamMesh& pm);

}  // namespace hexquant
