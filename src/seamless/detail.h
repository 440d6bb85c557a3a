// SPDX-License-Identifier: MIT
// Internals of the sanitization stage (not part of the public API; see seamless.h).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/octahedral.h"
#include "core/rational.h"
#include "param/param.h"
#include "seamless/seamless.h"

namespace hexquant::seamless_detail {

/// A face (or edge) where snapping is not unambiguous.
struct SnapIssue {
  enum class Kind { Rotation, Alignment, FeatureEdge };
  Kind kind = Kind::Rotation;
  int element = -1;  // face id (Rotation, Alignment) or edge id (FeatureEdge)
  double best = 0, second = 0, scale = 0;
  double floor = 0;  // the absolute tolerance (Working::floor)
};
/// "rotation snapping is ambiguous at face 17 (best residual ..., second best ..., ...)".
std::string describe(const SnapIssue& issue, const SanitizeOptions& o);

/// The working parametrization: per-corner values (exact and double) in the working charts,
/// and the snapped combinatorial data in those charts.
struct Working {
  std::vector<Vec3Q> value;           // 4 per tet
  std::vector<Vec3d> value_d;         // double copy (for snapping decisions only)
  std::vector<std::int8_t> rotation;  // per face: maps chart of tet(2f) into chart of tet(2f+1)
  std::vector<std::int8_t> axis;      // per face: aligned axis in the chart of tet(2f), or -1
  bool recharted = false;
  /// Absolute floor of every per-element tolerance: SanitizeOptions::snap_absolute times the
  /// diagonal of the parametric bounding box (noise does not shrink with the elements).
  double floor = 0;
  /// Measured noise of the input (absolute, parametric units): the largest coordinate of the
  /// mismatch of a face's edge vectors under its snapped rotation, or of the variation of an
  /// aligned face's constant coordinate. 0 for an exactly seamless input. Noise in a map from a
  /// floating-point solver is absolute (it does not shrink with the elements), so the snapping
  /// to the structure ties the cluster of gaps at this level whatever the local edge length.
  double noise = 0;
  double tolerance(double relative, double scale) const {
    return std::max(relative * scale, floor);
  }
};

/// Snaps the rotation of every interior face and the axis of every boundary and feature face
/// (criterion: SanitizeOptions). Fills w.rotation and w.axis; returns the faces that fail.
std::vector<SnapIssue> snap_faces(const ParamMesh& pm, Working& w, const SanitizeOptions& o);

/// Interior faces that two or more rotations fit nearly equally (needles) take the candidate
/// under which the most of their interior edges have identity holonomy (with the rotations of the
/// other faces, decided first), repeatedly; what remains by the chart consistency of the two
/// rings of tets around the face (edges.cpp); a face nothing decides stays undecided. `candidates`
/// lists each face's rotations within the snapping tolerance, best first. Returns the undecided
/// faces.
std::vector<SnapIssue> resolve_rotations(const ParamMesh& pm, Working& w,
                                         const std::vector<SnapIssue>& pending,
                                         const std::vector<std::vector<int>>& candidates);

/// Faces that must lie on one axis plane: boundary faces, feature faces and (with
/// SanitizeOptions::align_walls) the file's wall faces.
inline bool is_aligned_face(const ParamMesh& pm, int f, const SanitizeOptions& o) {
  return pm.mesh.is_boundary_face(f) || (pm.has_features && pm.feature_face[f]) ||
         (o.align_walls && pm.has_walls && pm.wall_face[f]);
}

/// Aligned faces whose two least varying coordinates are both nearly constant (needles) take
/// the axis of an already decided neighbour on the same plane, repeatedly: a boundary face that
/// of its boundary neighbour with the same transported axis and outward normal across their
/// common edge; an interior (feature/wall) face that of the other aligned face at an edge with
/// exactly two aligned faces and identity holonomy (where the sheet continues without a
/// crossing). `var` holds each face's variation per axis. Returns the faces that no neighbour
/// decides.
std::vector<SnapIssue> resolve_alignments(const ParamMesh& pm, Working& w,
                                          const std::vector<SnapIssue>& pending,
                                          const std::vector<std::array<double, 3>>& var,
                                          const SanitizeOptions& o);

/// Re-charts every tet along a breadth-first spanning tree of the dual graph, so that tree faces
/// become continuous (sanitize.md §5.2); a rigid change of chart per tet, exact. Steps across
/// faces that are continuous by the identity_tolerance criterion are exactly the identity.
void recharts(const ParamMesh& pm, Working& w, double identity_tolerance);

/// Explicit alignment of an edge: in the chart of `tet`, both endpoints agree in the two
/// coordinates other than `axis`.
struct EdgeAlignment {
  int edge = -1, tet = -1, axis = -1;
};

/// Per-edge structure of the snapped map.
struct EdgeStructure {
  std::vector<char> singular;              // holonomy != id, or a boundary crease/fold
  std::vector<EdgeAlignment> constraints;  // feature edges and boundary folds (360 degrees)
  std::vector<SnapIssue> issues;           // such edges that are not nearly axis-aligned
};
EdgeStructure classify_edges(const ParamMesh& pm, const Working& w, const SanitizeOptions& o);

/// Explicit alignment for edge e along its dominant parametric direction in its first tet;
/// false (and `issue`) if the edge is not nearly axis-aligned.
bool edge_alignment(const ParamMesh& pm, const Working& w, int e, const SanitizeOptions& o,
                    EdgeAlignment& out, SnapIssue& issue);

/// Integer linear form over system variables, sorted by variable.
using Lin = std::vector<std::pair<int, std::int64_t>>;
/// a * sa + b * sb + (extra >= 0 ? ec * x_extra : 0)
Lin combine(const Lin& a, int sa, const Lin& b, int sb, int extra, int ec);

/// A scalar of the equation graph as the spanning forest expresses it:
/// sign * value(root) + sum_j c_j t_j over sheet translation coordinates t_j.
struct Expr {
  int root = -1;
  int sign = 1;
  Lin lin;
  bool operator==(const Expr&) const = default;
};

struct SystemOptions {
  double identity_tolerance = 0.05;
  double floor = 0;  // Working::floor
  bool double_grid = true;
  bool keep_untouched = true;  // isolated sectors with identical copies keep their exact value
  /// Snapping to the structure (structure.cpp): 0 disables it.
  double structure_tolerance = 0;
  bool structure_merges = true;    // also merge nearly coincident planes
  bool structure_adaptive = true;  // choose the tolerance <= structure_tolerance from the gaps
  /// Absolute tolerance of the ties (in addition to structure_tolerance x local edge length, and
  /// never above structure_limit x local edge length): chosen from the noise when adaptive.
  double structure_absolute = 0;
  double structure_limit = 1e-2;
  bool structure_noise = true;                      // SanitizeOptions::structure_noise
  const std::vector<char>* singular = nullptr;      // per edge, EdgeStructure::singular
  std::vector<char> excluded_vertex;                // vertices never tied to a plane (after a flip)
  std::unordered_set<std::string> excluded_merges;  // merge_key of plane pairs kept apart
  int max_planes_per_tet = 64;
};

/// What the snapping to the structure did inside the system.
struct StructureStats {
  int planes = 0;           // distinct planes (forms) the flood carried
  std::int64_t visits = 0;  // (tet, plane) pairs
  bool truncated = false;
  int vertex_rows = 0;             // vertex-on-plane equations
  int merge_rows = 0;              // plane-equals-plane equations
  int near_misses = 0;             // vertex copies within tolerance but not on the plane (input)
  double tolerance = 0;            // the tolerance used (chosen from the gaps when adaptive)
  double tolerance_absolute = 0;   // the absolute tolerance chosen from the noise (0: none)
  double noise = 0;                // Working::noise
  std::vector<double> vertex_gap;  // per vertex: largest gap of its ties (0: none)
};

/// The state of solve_system that the snapping to the structure reads (structure.cpp).
struct StructureContext {
  const ParamMesh& pm;
  const Working& w;
  const std::vector<int>& sector;        // per tet corner
  const std::vector<char>& cut;          // per face
  const std::vector<int>& sheet_id;      // per face: cut sheet or -1
  const std::vector<char>& orientation;  // per face: 1 if its `from` side is tet(2f+1)
  const std::vector<Rotation>& sheet_rotation;
  const std::vector<double>& t_est;          // 3 per sheet: translation estimates
  const std::vector<Expr>& expr;             // per graph node (root < 0: not in the forest)
  const std::vector<char>& excluded_vertex;  // per vertex (may be all 0)
};

/// Equations a == b tying vertices to planes (row_vertex = the vertex) and planes to planes
/// (row_vertex = -1).
struct StructureRows {
  std::vector<std::pair<Expr, Expr>> rows;
  std::vector<int> row_vertex;
  std::vector<double> row_gap;  // distance of the vertex (or the two planes) in the input
  StructureStats stats;
};
StructureRows structure_rows(const StructureContext& cx, const SystemOptions& o);
/// The largest tolerance tau <= largest (half-decade steps) such that no gap lies in
/// (tau, 10 tau]: floating-point noise leaves a cluster of tiny gaps, separated by an empty decade
/// from the distances the map's geometry has; tau sits in that decade. 0 if there is none.
double choose_tolerance(std::vector<double> gaps, double largest);
/// The end of the noise cluster in absolute gaps: scanning the sorted gaps upwards from
/// noise / 10 (inside the dense part of the cluster: the measured noise bounds the typical gap),
/// the first gap followed by a jump of at least a half decade; the tolerance sits at the
/// geometric middle of the jump. 0 if noise is 0 or there is no such jump below 10 x noise
/// (the cluster of the noise cannot reach further: a continuum of gaps is the map's geometry).
double choose_absolute_tolerance(std::vector<double> gaps, double noise);
/// Stable identities of forms (the forest does not depend on the structure rows, so a form means
/// the same plane in every round of solve_system).
std::string form_key(const Expr& e);
std::string merge_key(const Expr& a, const Expr& b);

/// On an exactly seamless map: the number of vertex copies within `tolerance` (relative to the
/// longest edge of the tet) of a wall plane but not on it, plus the pairs of distinct wall planes
/// that close in one tet (the same flood as structure_rows, exact, on the map's own transitions).
/// 0 means tracing meets every vertex it comes near.
int structure_near_misses(const ParamMesh& pm, const ParamAnalysis& pa, double tolerance,
                          int max_planes_per_tet);

/// The sheets, sectors, equations and exact solution (system.cpp).
struct SystemSolution {
  std::vector<Vec3Q> value;         // 4 per tet, exact, in the working charts
  std::vector<int> face_cut_sheet;  // per face: cut sheet id or -1
  std::vector<int> face_plane;      // per face: aligned sheet id or -1
  int cut_faces = 0, cut_sheets = 0, boundary_sheets = 0, feature_sheets = 0;
  int sectors = 0, nodes = 0, node_sectors = 0;
  int equations = 0, unknowns = 0, rank = 0;
  StructureStats structure;
  StructureRows structure_rows;  // the rows of the structure, for releasing ties after a flip
  /// The freedom left by the equations, for repair_orientation: per tet corner its sector; per
  /// sector coordinate (3 s + c) the forest root it follows with `free_sign` (node =
  /// free_sign * root + constants) when that root is in no row of the node system and every node
  /// of its tree is a copy of the same vertex, else -1. Shifting such a root moves that vertex
  /// (all its copies consistently) and keeps every equation exact.
  std::vector<int> sector, free_root;
  std::vector<std::int8_t> free_sign;
  int grid_exponent = 0;  // of the dyadic grid of the free values (SystemOptions::double_grid)
  bool double_grid = false;
};
SystemSolution solve_system(const ParamMesh& pm, const Working& w,
                            const std::vector<EdgeAlignment>& edge_constraints,
                            const SystemOptions& o);

/// What repair_orientation did.
struct OrientationRepair {
  int bad_before = 0, bad_after = 0;  // flipped + degenerate tets
  int moved_vertices = 0;
  double max_move = 0;  // largest shift of a free coordinate (parametric units)
};
/// Moves vertices of flipped or degenerate tets of `value` (corner values of `s`) within the
/// freedom the equations leave (SystemSolution::free_root), each to a point of its star's kernel
/// found by a small linear program in doubles (the largest ball inside the kernel, within the
/// local edge length), then back along the segment to the first point where every star tet has
/// at least min(noise, radius / 2) of height: a move of the order of the noise, never one that
/// flips a tet of the star (each move is accepted only if its whole star is exactly positive).
/// Equations stay exact: a free root moves every copy of its vertex consistently.
OrientationRepair repair_orientation(const TetMesh& m, const SystemSolution& s, double noise,
                                     std::vector<Vec3Q>& value);

/// Branch edges (singular, feature, non-manifold sheet crossings) and their chains.
void count_branches(const ParamMesh& pm, const SystemSolution& s, const EdgeStructure& es,
                    int& branch_edges, int& branches);

/// Sparse homogeneous integer system sum_j a_ij x_j = 0, solved exactly: the pivot columns are
/// chosen greedily (fewest non-zeros, then fewest occurrences, then higher priority), the free
/// variables keep their estimates and the pivots follow by exact back-substitution.
class ExactSystem {
 public:
  /// Returns the variable index.
  int add_variable(Rational estimate, int priority);
  /// Adds a row (column, coefficient); duplicate columns are summed, zero rows dropped.
  void add_row(std::vector<std::pair<int, std::int64_t>> row);
  int n_variables() const { return static_cast<int>(estimate_.size()); }
  int n_rows() const { return static_cast<int>(rows_.size()); }
  /// Solves; returns the rank and writes the exact value of every variable.
  int solve(std::vector<Rational>& values);
  /// Sets used[j] = 1 for every variable that occurs in a row.
  void mark_used(std::vector<char>& used) const;

 private:
  std::vector<Rational> estimate_;
  std::vector<int> priority_;
  std::vector<std::vector<std::pair<int, Rational>>> rows_;
};

/// Rounds q to the nearest multiple of 2^exponent (ties away from zero), exactly.
Rational round_to_grid(const Rational& q, int exponent);

}  // namespace hexquant::seamless_detail
