// SPDX-License-Identifier: MIT
// Synthetic inputs with known answers: parametrized tet meshes whose singular structure (and,
// with walls, whose motorcycle complex) is known from the construction, and exact 1->8
// refinement for scaling studies.
//
// Requires: nothing (generate) / a ParamMesh (refine).
// Produces: a ParamMesh (exact rational charts, every tet positive in parameter space and in 3D,
//           boundary aligned, seamless) plus its ExpectedStructure computed from the construction,
//           never by running analyze(); refine() returns a new ParamMesh.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/rational.h"
#include "param/param.h"

namespace hexquant {

enum class ShapeKind { Box, Polycube, Prism, Ring };

/// Axis-aligned box [lo, hi) of the integer grid (polycube building block); lo < hi per axis.
struct IntBox {
  std::array<int, 3> lo{}, hi{};
  bool operator==(const IntBox&) const = default;
};

struct GenerateOptions {
  ShapeKind shape = ShapeKind::Box;
  /// prism-k: valence k of the central singular edge (3, 5, 6, 7 or 8).
  int prism_valence = 3;
  /// box: real extents, kept exact (decimal strings are parsed exactly by the CLI).
  std::array<Rational, 3> extents{Rational(1), Rational(1), Rational(1)};
  /// polycube: the boxes of the union; if empty, `random_boxes` boxes are drawn from `seed`.
  std::vector<IntBox> boxes;
  int random_boxes = 0;
  /// ring: number of trapezoidal prisms around the axis (>= 3).
  int ring_segments = 8;
  /// Cells per unit parameter length along every axis (box: an axis of extent L gets
  /// max(1, ceil(L * resolution)) cells). Every cell is split into the 6 Kuhn tets.
  int resolution = 1;
  /// Seed of every random choice (random polycube, jitter).
  std::uint64_t seed = 1;
  /// Re-express every tet in a random chart (rotation of Oct + small rational translation).
  bool scramble = false;
  std::uint64_t scramble_seed = 0;
  /// Move interior vertices in 3D by up to `jitter` times their shortest incident edge length
  /// (0 <= jitter <= 0.5); a move that would make a tet non-positive in 3D is halved up to four
  /// times, then skipped. The parametrization is untouched.
  double jitter = 0;
  /// Also mark wall faces whose motorcycle complex is known (see ExpectedStructure).
  bool walls = false;
  Logger logger;
};

/// What the construction guarantees, computed from the construction itself.
struct ExpectedStructure {
  /// Tet-mesh singular edge counts keyed by quarter turns (paper: valence).
  std::map<int, int> interior_singular_edges_by_quarter_turns;
  std::map<int, int> boundary_singular_edges_by_quarter_turns;
  int singular_nodes = 0;
  int singular_links = 0;
  /// Motorcycle complex defined by the walls (-1 if no walls or not applicable, e.g. the ring's
  /// toroidal block).
  int mc_blocks = -1, mc_patches = -1, mc_arcs = -1, mc_nodes = -1;
  /// Number of wall faces of the tet mesh (0 without walls).
  int wall_faces = 0;
  /// Paper Def. 6: boundary patches connected via regular boundary arcs.
  int boundary_regions = 0;
  Rational parametric_volume_exact;
  double parametric_volume = 0;
  int singular_edges() const;
};

struct GeneratedShape {
  ParamMesh mesh;
  ExpectedStructure expected;
  std::string name;           // "box", "polycube", "prism-3", "ring"
  std::vector<IntBox> boxes;  // polycube: the boxes actually used (drawn ones for --random)
  int jittered_vertices = 0;  // vertices actually moved by the jitter
};

/// "box", "polycube", "prism-K", "ring" -> kind (and K). Fails with ErrorCode::Usage.
Result<ShapeKind> parse_shape(std::string_view name, int& prism_valence);
/// "x0,y0,z0,x1,y1,z1;..." -> boxes. Fails with ErrorCode::Usage naming the bad entry.
Result<std::vector<IntBox>> parse_boxes(std::string_view text);
std::string format_boxes(const std::vector<IntBox>& boxes);

/// Checks the options (ranges, shape-specific options, size limits). ErrorCode::Usage.
Result<bool> validate(const GenerateOptions& options);

/// Builds the shape. The result is checked before it is returned: every tet positive in
/// parameter space and in 3D (exact orient3d), the mesh manifold. Fails with ErrorCode::Usage for
/// bad options (e.g. a non-manifold polycube) and StageFailed if a check fails.
Result<GeneratedShape> generate(const GenerateOptions& options);

struct RefineStats {
  int tets_in = 0;
  int levels = 0;
  /// Children that are not positive in 3D although their parent was (double rounding of the
  /// midpoints on near-flat tets); 0 in practice. Children of parents that are non-positive in
  /// 3D inherit that.
  int children_non_positive_3d = 0;
};

/// Exact 1->8 subdivision, `levels` times: edge midpoints (parameters exact per tet corner,
/// positions in doubles), 4 corner tets and 4 tets around the shortest octahedron diagonal that
/// keeps them positive in 3D. Transitions, singular structure and parametric volume are unchanged;
/// singular edges double per level. Wall faces become their 4 children, feature faces 4, feature
/// edges 2; feature vertices are kept. Children inherit the parametric orientation of their parent
/// exactly (the chart is affine per tet), so a valid map stays valid. Fails with StageFailed if the
/// refined mesh would exceed 2^31 - 1 entities.
Result<ParamMesh> refine(const ParamMesh& pm, int levels, RefineStats* stats = nullptr);

/// The generator's --jitter on any map: interior vertices moved in 3D by up to `amount` (0..0.5)
/// times their shortest incident edge, a move that would make a tet non-positive in 3D halved up
/// to four times, then skipped. The map (charts), walls and features are unchanged, so J_in
/// changes but not the map's structure. `moved` receives the number of vertices moved.
Result<ParamMesh> jitter_positions(const ParamMesh& pm, double amount, std::uint64_t seed,
                                   int* moved = nullptr);

/// The generator's --scramble on any map: every tet re-expressed in a random chart (rotation of
/// Oct + small rational translation), exactly. The transitions change, the integer-grid structure
/// the map defines does not.
ParamMesh scramble_charts(const ParamMesh& pm, std::uint64_t seed);

}  // namespace hexquant
