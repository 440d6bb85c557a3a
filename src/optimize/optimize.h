// SPDX-License-Identifier: MIT
// Stage: hex-mesh geometry. Moves the vertices of a hex mesh (connectivity fixed) so that every
// trilinear hex is positive, while boundary vertices stay on the input boundary surface, feature
// vertices on the input feature curves and feature corners where they are (hexopt.md §3-§5);
// then improves the scaled Jacobian without ever inverting a positive hex. Also the exact
// validity test of a trilinear hex (hexopt.md §2.3).
//
// Requires: a HexMesh (any tool's; VTK corner order) and the SurfaceReference of the tet mesh it
//   must stay on (surface_reference(): boundary triangles, interior feature faces, patches,
//   feature curves, corners).
// Produces: the optimized HexMesh (same vertices, same hexes, new positions) and an
//   OptimizeReport: before/after quality, exact validity counts, volume, Hausdorff distance,
//   iterations, eps schedule, seconds, and every hex left non-positive with the reason.
// Guarantees (checked exactly by code that does not share the optimizer's logic, at the end):
//   no hex whose 8 corner tets were positive becomes non-positive, no certified-valid hex loses
//   its certificate, every boundary vertex is within 1e-9 x bbox diagonal of its footpoint
//   triangle (feature vertices: of their curve), corners are bit-for-bit unchanged. A vertex
//   that cannot meet this is left where it was and named in the report.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/rational.h"
#include "extract/extract.h"
#include "param/param.h"

namespace hexquant {

// ---------------------------------------------------------------------------------------------
// Exact validity of a trilinear hex (hexopt.md §2.3). Corners in HexMesh (VTK) order.

/// The 58 four-subsets of the cube's corners that are not coplanar, each ordered so that it is
/// positively oriented in the reference cube (orient3d > 0). The first 8 are the corner tets
/// (apex; u-, v-, w-neighbour), Verdict's A_0..A_7.
const std::vector<std::array<int, 4>>& hex_tets58();
/// Edge matrix of tet hex_tets58()[i] in the unit cube (columns x1-x0, x2-x0, x3-x0,
/// column-major), determinant 1 or 2.
std::array<double, 9> hex_tet_reference(int i);

/// The 27 Bernstein coefficients b_pqr (index 9p + 3q + r) of det dX, which is tri-quadratic:
/// det dX(u,v,w) = sum b_pqr B_p(u) B_q(v) B_r(w), B_0 = (1-t)^2, B_1 = 2t(1-t), B_2 = t^2.
std::array<double, 27> bernstein_coefficients(const std::array<Vec3d, 8>& x);
std::array<Rational, 27> bernstein_coefficients(const std::array<Vec3Q, 8>& x);
/// Exact det dX at local coordinates (u, v, w).
Rational jacobian_det(const std::array<Vec3Q, 8>& x, const Rational& u, const Rational& v,
                      const Rational& w);
/// Exact volume of the trilinear hex: the mean of the 27 coefficients (each B integrates to 1/3).
Rational exact_hex_volume(const std::array<Vec3Q, 8>& x);

enum class HexValidity : std::int8_t {
  Invalid = -1,   // det dX <= 0 somewhere (witness given)
  Undecided = 0,  // the subdivision reached its depth cap (det dX touches 0, or nearly)
  Valid = 1,      // det dX > 0 on the whole closed cube
};
const char* to_string(HexValidity v);

struct HexCertificate {
  HexValidity status = HexValidity::Undecided;
  /// How it was decided: "corner" (a corner tet is not positive), "tets58" (all 58 positive),
  /// "bernstein" (all 27 coefficients positive), "subdivision" (positive after subdividing, or a
  /// negative sub-box corner found), "depth" (undecided).
  const char* method = "";
  int depth = 0;                    // subdivision depth used
  std::array<Rational, 3> witness;  // Invalid: local coordinates with det dX(witness) <= 0
  Rational witness_det;             // its exact value
};
/// Exact decision (GMP rationals; every double is a dyadic rational, and so is every
/// subdivision point): corners, the 58-tet test, the Bernstein coefficients with a proven
/// floating-point filter, then de Casteljau subdivision to max_depth.
HexCertificate certify_hex(const std::array<Vec3d, 8>& x, int max_depth = 8);
HexCertificate certify_hex(const std::array<Vec3Q, 8>& x, int max_depth = 8);
/// True iff the 8 corner tets are positive (exact orient3d): the 8-corner scaled Jacobian > 0.
bool corners_positive(const std::array<Vec3d, 8>& x);
/// True iff all 58 tets are positive (exact orient3d); implies HexValidity::Valid.
bool tets58_positive(const std::array<Vec3d, 8>& x);

// ---------------------------------------------------------------------------------------------
// The surface a hex mesh must stay on

/// The input's boundary (and interior feature faces), split into patches by the feature curves.
struct SurfaceReference {
  std::vector<Vec3d> points;
  std::vector<std::array<int, 3>> triangles;    // boundary faces (outward), then interior features
  std::vector<int> triangle_patch;              // patch id per triangle
  std::vector<char> triangle_interior;          // 1 for interior feature faces
  std::vector<std::array<int, 2>> curve_edges;  // feature-curve edges (point indices)
  std::vector<int> edge_curve;                  // curve id per curve edge
  std::vector<int> corners;                     // feature corners (point indices, sorted)
  int n_patches = 0, n_curves = 0;
  double volume = 0;  // signed volume enclosed (the tet mesh's volume)
  Vec3d lo, hi;       // bounding box of the boundary
  double diagonal() const { return norm(hi - lo); }
};

/// From a tet mesh with its analysis. Curves: the file's feature edges, boundary edges where the
/// parametrization creases (boundary singular edges, quarter turns != 2) and the borders of
/// interior feature faces; corners: the file's feature vertices and curve-graph vertices of
/// degree != 2 or where a convex and a concave crease meet. Patches: triangles connected across
/// non-curve edges.
SurfaceReference surface_reference(const ParamMesh& pm, const ParamAnalysis& pa);
/// A hex mesh's own boundary as the reference (quads split into triangles; curves = boundary
/// edges with != 2 hexes). For meshes that come without their input surface.
SurfaceReference surface_reference_of(const HexMesh& m);

// ---------------------------------------------------------------------------------------------
// The stage

struct OptimizeOptions {
  /// Vertex rings around non-positive hexes that are freed for untangling (grown on stalls).
  int rings = 2;
  int max_rounds = 12;  // untangle -> snap rounds
  /// Largest free set one untangle() call solves; larger ones are split into parts solved in
  /// turn (block Gauss-Seidel). A 3D sparse Cholesky costs about its size squared, so bounded
  /// parts keep the stage linear in hexes; meshes of N = 1000 are rarely split.
  int max_part_vertices = 1000;
  /// Untangle hexes that pass the corner test but fail the exact certificate with their 58 tets.
  bool certify = true;
  /// Global smoothing of the foldover-free energy after untangling (mean quality); kept only if
  /// neither the minimum nor the mean scaled Jacobian got worse.
  bool smooth = false;
  /// Local pass raising the minimum scaled Jacobian (worst hexes first); boundary vertices move
  /// only if the chord distance of their quads to the surface does not grow.
  bool improve_min = true;
  int min_passes = 6;
  /// Boundary recovery after the other phases (OptimizeReport::hausdorff_budget): pull moved
  /// boundary vertices back, or hold them and untangle again, until no moved quad is farther
  /// from the surface than the input's Hausdorff distance and the volume error has not grown.
  bool recover_boundary = true;
  int certificate_depth = 8;  // subdivision depth cap of certify_hex
  /// Relative accuracy of the reported Hausdorff distance (upper bound - lower bound <= this x
  /// the lower bound, or <= hausdorff_floor x bbox diagonal).
  double hausdorff_accuracy = 0.01;
  double hausdorff_floor = 1e-4;
  /// Measure the Hausdorff distance before and after (off: left 0, e.g. when the caller's own
  /// check measures it).
  bool hausdorff = true;
  /// Snap/verification tolerance for boundary vertices, relative to the bbox diagonal.
  double surface_tolerance = 1e-9;
  /// Budget of the whole stage in process CPU seconds (CpuStopwatch: all threads; the result
  /// does not depend on how loaded the machine is). Each untangle() call gets what is left, at
  /// most 60 CPU s and at least 1. Phases check it between their steps, so the stage may
  /// overrun it by one step.
  double time_limit_seconds = 120;
  Logger logger;
};

/// Quality and validity of one state of the mesh.
struct GeometryStats {
  QualityStats quality;     // scaled Jacobians (8-corner and with centre), histogram
  int corner_negative = 0;  // hexes with a non-positive corner tet (exact)
  int certified = 0, invalid = 0, undecided = 0;  // certify_hex
  int certified_by_tets58 = 0;
  double volume = 0, volume_ratio = 0;        // hex volume, / reference volume
  double hausdorff = 0, hausdorff_upper = 0;  // one-sided, hex boundary -> surface: a realized
                                              // distance and a proven upper bound
  double hausdorff_relative = 0;              // lower value / bbox diagonal
  double max_surface_distance = 0;  // boundary vertices to their patch / curve, / diagonal
};

struct UnfixedHex {
  int hex = -1;
  std::string reason;  // flat_angle, doublet, fixed_corners, stalled, not_certified
  double sj = 0;
};

struct OptimizeReport {
  GeometryStats before, after;
  int vertices = 0, boundary_vertices = 0, feature_vertices = 0, corner_vertices = 0;
  int moved_vertices = 0;
  int rounds = 0, untangle_calls = 0, newton_iterations = 0;
  std::vector<double> eps_schedule;
  int snaps_backtracked = 0, snaps_refused = 0;  // flip-free snapping (hexopt.md §4)
  int reverted_vertices = 0;                     // restored to guarantee the invariants
  int off_surface_vertices = 0;  // boundary vertices that could not be put on the surface
  /// Boundary recovery (after untangling and smoothing): no boundary quad whose corners moved may
  /// end farther from the input surface than the input's Hausdorff distance (`hausdorff_budget`,
  /// a distance realized on the input's boundary), and the volume error |V - V_tet| may not grow.
  /// Moved boundary vertices are pulled back towards their input positions (on the surface) and,
  /// where positivity needs them moved, held at their input position while interior and other
  /// vertices untangle again. What is left over budget is what positivity requires: the quads
  /// and the vertices whose input position would make a hex non-positive are listed.
  double hausdorff_budget = 0;
  int recovered_vertices = 0;
  int quads_over_budget = 0;
  std::vector<int> positivity_limited_vertices;
  bool volume_error_grew = false;
  std::vector<UnfixedHex> unfixed;
  std::vector<std::pair<std::string, double>> seconds;  // per phase
  double total_seconds = 0;                             // wall clock
  double total_cpu_seconds = 0;  // process CPU time (what time_limit_seconds limits)
  std::string stop_reason;
};

struct OptimizeResult {
  HexMesh mesh;
  OptimizeReport report;
};

/// Optimizes the geometry of `mesh` against `ref`. Fails (StageFailed) only if the input is
/// unusable (no hexes, indices out of range); a mesh that cannot be made positive is returned
/// improved as far as possible with the unfixed hexes listed.
Result<OptimizeResult> optimize_hex_mesh(const HexMesh& mesh, const SurfaceReference& ref,
                                         const OptimizeOptions& options = {});

/// Measures one state (quality, exact validity, volume, accurate Hausdorff) against `ref`.
GeometryStats measure_geometry(const HexMesh& mesh, const SurfaceReference& ref,
                               const OptimizeOptions& options = {});

}  // namespace hexquant
