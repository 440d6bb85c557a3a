// SPDX-License-Identifier: MIT
// Stage 2: the motorcycle complex (MC), a volume-T-mesh of the seamless map (paper Sec. 3.4,
// Fig. 4): blocks (parametric cuboids, regular inside), patches (axis-aligned rectangles), arcs
// (axis-aligned straight chains of tet edges) and nodes, with complete incidences, the embedding in
// the tet mesh, singular links (Def. 5), boundary regions (Def. 6) and critical entities.
//
// Requires: a ParamMesh with wall faces and its ParamAnalysis (param/param.h): an exactly seamless,
//   positively oriented map with aligned boundary and singularities; walls that are unions of tet
//   faces and cut the volume into cuboids (MC3D-samples files carry them).
// Produces: MotorcycleComplex, a plain value (no pointers into the mesh; ids are indices).
//   validate() re-checks every geometric claim exactly and independently of the builder.
//
// Conventions (all exact, all combinatorial decisions in rationals):
//  - Dir: signed axis, +U=0 -U=1 +V=2 -V=3 +W=4 -W=5 (axis = d >> 1, negative iff d & 1).
//  - Tet-mesh halfedge he = 2e + s: s = 0 runs edge_vertices(e)[0] -> [1], s = 1 the reverse.
//  - HalfArc 2a + 0 runs along Arc::halfedges (from -> to), 2a + 1 is the reverse.
//  - HalfPatch 2p + s is the side of patch p facing blocks[s]: its half-faces are the ones whose
//    tet is in blocks[s]. For a boundary patch, 2p + 1 is the outer (tet-less) side.
//  - Block chart: every block has ONE transition-free chart, the input chart of block.tets[0].
//    MotorcycleComplex::tet_transition[t] maps the input chart of tet t (ParamMesh::chart, kept
//    unchanged) into the chart of its block; block_chart holds the re-charted corners.
//  - Block box [lo, hi] in the block chart. Block edge index (0..11): 4 * a + 2 * hb + hc for the
//    edge running along axis a, where b < c are the other axes and hb/hc are 1 on the hi side.
//    Corner index (0..7): hu + 2 hv + 4 hw.
//  - Self-adjacency (a block meeting itself across a patch, arc or node) is represented natively:
//    a patch may have blocks[0] == blocks[1], and an arc or node may occur several times in one
//    block (one ArcWedge / NodeSector per occurrence, each with its own direction/position).
//    Queries keyed by (entity, block) return "ambiguous" values for such repeated occurrences.
//    Blocks with holonomy (toroidal) cannot have a chart and are rejected by the builder, naming
//    the block.
#pragma once

#include <array>
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/octahedral.h"
#include "core/rational.h"
#include "param/param.h"

namespace hexquant {

// ---------------------------------------------------------------------------------------------
// Handles

/// Typed index; invalid (-1) by default. Mixing node/arc/patch/block ids fails to compile.
template <class Tag>
struct McHandle {
  int idx = -1;
  constexpr McHandle() = default;
  constexpr explicit McHandle(int i) : idx(i) {}
  [[nodiscard]] constexpr bool is_valid() const { return idx >= 0; }
  auto operator<=>(const McHandle&) const = default;
};
using NodeId = McHandle<struct NodeTag>;
using ArcId = McHandle<struct ArcTag>;
using PatchId = McHandle<struct PatchTag>;
using BlockId = McHandle<struct BlockTag>;

/// Oriented arc: idx = 2 * arc + side.
struct HalfArcId {
  int idx = -1;
  constexpr HalfArcId() = default;
  constexpr explicit HalfArcId(int i) : idx(i) {}
  constexpr HalfArcId(ArcId a, int side) : idx(2 * a.idx + side) {}
  [[nodiscard]] constexpr bool is_valid() const { return idx >= 0; }
  constexpr ArcId arc() const { return ArcId(idx >> 1); }
  constexpr int side() const { return idx & 1; }
  constexpr HalfArcId opposite() const { return HalfArcId(idx ^ 1); }
  auto operator<=>(const HalfArcId&) const = default;
};

/// Oriented patch: idx = 2 * patch + side (side s faces Patch::blocks[s]).
struct HalfPatchId {
  int idx = -1;
  constexpr HalfPatchId() = default;
  constexpr explicit HalfPatchId(int i) : idx(i) {}
  constexpr HalfPatchId(PatchId p, int side) : idx(2 * p.idx + side) {}
  [[nodiscard]] constexpr bool is_valid() const { return idx >= 0; }
  constexpr PatchId patch() const { return PatchId(idx >> 1); }
  constexpr int side() const { return idx & 1; }
  constexpr HalfPatchId opposite() const { return HalfPatchId(idx ^ 1); }
  auto operator<=>(const HalfPatchId&) const = default;
};

// ---------------------------------------------------------------------------------------------
// Directions and box keys

using Dir = int;  // 0..5, or kNoDir
inline constexpr Dir kNoDir = -1;
constexpr int dir_axis(Dir d) {
  return d >> 1;
}
constexpr int dir_sign(Dir d) {
  return (d & 1) ? -1 : 1;
}
constexpr Dir make_dir(int axis, int sign) {
  return 2 * axis + (sign < 0 ? 1 : 0);
}
constexpr Dir negate_dir(Dir d) {
  return d ^ 1;
}
/// Image of direction d under rotation r.
Dir rotate_dir(Rotation r, Dir d);
/// n x d for perpendicular directions (the next direction counter-clockwise around n).
Dir cross_dir(Dir n, Dir d);
/// "+U", "-V", ...
const char* dir_name(Dir d);

/// Block edge index (0..11) of the edge between the sides with outward normals d1, d2 (different
/// axes), or -1.
int block_edge_index(Dir d1, Dir d2);
/// Axis the block edge runs along.
constexpr int block_edge_axis(int edge) {
  return edge >> 2;
}
/// The two sides (outward normals) meeting at a block edge.
std::array<Dir, 2> block_edge_sides(int edge);
/// Corners at the lo and hi end of a block edge (along its axis).
std::array<int, 2> block_edge_corners(int edge);
/// Corner index from three hi-flags.
constexpr int corner_index(bool hu, bool hv, bool hw) {
  return int(hu) + 2 * int(hv) + 4 * int(hw);
}

/// Where a point lies on a block box: dim 0 = corner (index 0..7), 1 = block edge (0..11),
/// 2 = side (Dir), 3 = strictly inside the box, -1 = outside the box / not determined.
struct BoxLocation {
  int dim = -1;
  int index = -1;
  bool operator==(const BoxLocation&) const = default;
};
/// Exact classification of p against the box [lo, hi].
BoxLocation locate_in_box(const Vec3Q& p, const Vec3Q& lo, const Vec3Q& hi);

// ---------------------------------------------------------------------------------------------
// Elements

/// The tets of one block around a node, connected through non-wall faces (one per occurrence).
struct NodeSector {
  BlockId block;
  int tet = -1;          // one tet of the sector
  Vec3Q position;        // the node in the block chart
  BoxLocation location;  // corner / block edge / side of the block box (dim 3 would be invalid)
};
/// Two sectors of a node separated by a patch. `halfpatch` faces sector `a` (it is the side of the
/// patch bounding a's block); sector b == -1 for the outside of a boundary patch.
struct NodeSectorLink {
  int a = -1, b = -1;
  HalfPatchId halfpatch;
};

struct Node {
  int vertex = -1;                  // tet-mesh vertex
  std::vector<HalfArcId> outgoing;  // halfarcs starting here (a loop arc contributes both sides)
  int n_singular_arcs = 0;          // incident singular arcs (a loop counts twice)
  int n_boundary_singular_arcs = 0;
  int n_feature_arcs = 0;
  bool singular = false;    // 1 or more than 2 incident singular arcs (paper Sec. 3.4)
  bool boundary = false;    // on the mesh boundary
  bool feature = false;     // feature vertex of the input
  bool t_junction = false;  // inside a block edge or side of at least one incident block
  bool artificial = false;  // inserted to cut a closed chain of arc edges (no natural endpoint)
  bool critical = false;    // see CriticalEntities
  std::vector<NodeSector> sectors;
  std::vector<NodeSectorLink> links;
};

/// One block sector around an arc (between two consecutive patches). `location` is the block edge
/// (dim 1; a 90 degree wedge) or the side (dim 2; a flat wedge) the arc lies on; dim -1 marks a
/// wedge that fits no box (concave or folded walls; validate() reports it).
struct ArcWedge {
  BlockId block;
  int tet = -1;      // a tet of the wedge at the arc's first edge
  Dir dir = kNoDir;  // direction of halfarc 0 in the block chart
  Vec3Q from;        // position of the arc's `from` node in the block chart (this occurrence)
  BoxLocation location;
  HalfPatchId first, last;  // halfpatches of `block` bounding the wedge, in radial order
};

struct Arc {
  NodeId from, to;
  std::vector<int> halfedges;  // tet-mesh halfedges 2e + s, ordered from -> to
  Rational length;             // exact parametric length ||phi(a)|| (sum of |edge extents|)
  double length_d = 0;
  bool singular = false;  // on singular edges (interior or boundary crease)
  int quarter_turns = 0;  // total dihedral angle of its edges (4 interior / 2 boundary: regular)
  bool boundary = false;  // on the mesh boundary
  bool feature = false;
  bool critical = false;
  /// Block sectors counter-clockwise around halfarc 0 (right-hand rule). Interior arcs: cyclic,
  /// wedge i ends at the patch where wedge i + 1 starts. Boundary arcs: the first wedge starts and
  /// the last ends at a boundary patch.
  std::vector<ArcWedge> wedges;
  std::vector<PatchId> patches;  // distinct patches having this arc on their boundary
  /// Direction of halfarc 0 in the chart of wedges[0].block (the arc's reference direction).
  Dir dir() const { return wedges.empty() ? kNoDir : wedges[0].dir; }
};

/// A maximal run of equally directed halfarcs on a patch boundary.
struct PatchSide {
  Dir dir = kNoDir;  // direction of the halfarcs in the chart of the halfpatch's block
  std::vector<HalfArcId> halfarcs;
};

struct Patch {
  std::vector<int> halffaces;     // halfpatch 0 (tets in blocks[0]); halfpatch 1 = opposites
  std::array<BlockId, 2> blocks;  // blocks[1] is invalid for a boundary patch
  std::array<Dir, 2> side{kNoDir, kNoDir};  // outward normal of blocks[s] at the patch, its chart
  Transition transition;  // chart of blocks[0] -> chart of blocks[1] (boundary: id)
  /// Boundary of halfpatch 0 as halfarc cycles, counter-clockwise around side[0]. A rectangle has
  /// exactly one loop; more than one means an annulus (rejected by validate()).
  std::vector<std::vector<HalfArcId>> loops;
  /// loops[0] grouped into direction runs (block[0] chart), starting at a direction change; a
  /// rectangle has 4 runs with directions d, n x d, -d, -(n x d) for n = side[0].
  std::vector<PatchSide> sides;
  std::array<NodeId, 4> corners;  // start nodes of the 4 runs (if there are 4)
  Vec3Q lo, hi;                   // bounding box in the chart of blocks[0]
  bool boundary = false;
  bool feature = false;  // all faces are feature faces
  bool critical = false;
  bool self_adjacent() const { return blocks[1].is_valid() && blocks[0] == blocks[1]; }
};

/// One occurrence of an arc on a block boundary.
struct BlockArc {
  ArcId arc;
  Dir dir = kNoDir;  // direction of halfarc 0 in the block chart
  Vec3Q from;        // position of the arc's `from` node
  BoxLocation location;
};
/// One occurrence of a node on a block.
struct BlockNode {
  NodeId node;
  Vec3Q position;
  BoxLocation location;
};

struct Block {
  std::vector<int> tets;                          // tets[0]'s input chart is the block chart
  Vec3Q lo, hi;                                   // the cuboid in the block chart
  std::array<std::vector<HalfPatchId>, 6> sides;  // by outward normal Dir
  /// Block edges (see block_edge_index), each an arc sequence ordered from lo to hi along the
  /// edge's axis; every halfarc points in +axis direction in the block chart. More than one
  /// halfarc = T-junction nodes inside the edge.
  std::array<std::vector<HalfArcId>, 12> edges;
  std::array<NodeId, 8> corners;
  std::vector<BlockArc> arcs;    // every arc occurrence (edges and inner side arcs)
  std::vector<BlockNode> nodes;  // every node occurrence
  bool self_adjacent = false;
};

/// Def. 5: maximal chain of singular arcs through regular nodes (exactly 2 singular arcs).
struct SingularLink {
  std::vector<HalfArcId> halfarcs;  // in order
  std::vector<NodeId> nodes;        // halfarcs.size() + 1; first == last if cyclic
  bool cyclic = false;              // a cycle through regular nodes only
  bool boundary = false;            // all its arcs are on the mesh boundary
};

/// Def. 6: maximal set of boundary patches connected via regular (non-singular) boundary arcs.
struct BoundaryRegion {
  std::vector<PatchId> patches;
  /// Region boundary (singular arcs) as closed halfarc loops, oriented like the loops of the
  /// patches' halfpatch 0 (counter-clockwise seen from outside the volume). Empty for a closed
  /// region.
  std::vector<std::vector<HalfArcId>> loops;
  std::vector<NodeId> nodes;  // all nodes on its patches
  bool annular = false;       // more than one boundary loop
};

/// Entities that must not collapse (paper Sec. 5.1, C = L u R, plus features).
struct CriticalEntities {
  std::vector<NodeId> nodes;        // singular nodes, feature nodes, boundary-crease branchings
  std::vector<int> links;           // indices into singular_links (all of them)
  std::vector<int> regions;         // indices into boundary_regions (all of them)
  std::vector<ArcId> feature_arcs;  // with McOptions::features
  std::vector<PatchId> feature_patches;
};

struct MotorcycleComplex {
  std::vector<Node> nodes;
  std::vector<Arc> arcs;
  std::vector<Patch> patches;
  std::vector<Block> blocks;
  std::vector<SingularLink> singular_links;
  std::vector<BoundaryRegion> boundary_regions;
  CriticalEntities critical;

  // Embedding in the tet mesh (ParamMesh it was built from).
  std::vector<BlockId> tet_block;               // per tet
  std::vector<Transition> tet_transition;       // per tet: input chart -> block chart
  std::vector<Vec3Q> block_chart;               // 4 per tet: corners in the block chart
  std::vector<HalfPatchId> halfface_halfpatch;  // per half-face; invalid inside blocks
  std::vector<ArcId> edge_arc;                  // per edge; invalid off arcs
  std::vector<NodeId> vertex_node;              // per vertex; invalid off nodes

  /// Wall-clock seconds per build stage, in order.
  std::vector<std::pair<std::string, double>> timings;

  const Node& node(NodeId n) const { return nodes[n.idx]; }
  const Arc& arc(ArcId a) const { return arcs[a.idx]; }
  const Patch& patch(PatchId p) const { return patches[p.idx]; }
  const Block& block(BlockId b) const { return blocks[b.idx]; }
  int n_nodes() const { return static_cast<int>(nodes.size()); }
  int n_arcs() const { return static_cast<int>(arcs.size()); }
  int n_patches() const { return static_cast<int>(patches.size()); }
  int n_blocks() const { return static_cast<int>(blocks.size()); }
  const Vec3Q& block_param(int tet, int local) const { return block_chart[4 * tet + local]; }
};

// ---------------------------------------------------------------------------------------------
// Queries (mc.md §5.6 / §8.2)

NodeId halfarc_from(const MotorcycleComplex& mc, HalfArcId ha);
NodeId halfarc_to(const MotorcycleComplex& mc, HalfArcId ha);
/// Direction of ha in the chart of block b; kNoDir if the arc does not touch b or touches it in
/// several occurrences with different directions (self-adjacency: use Block::arcs instead).
Dir halfarc_direction(const MotorcycleComplex& mc, HalfArcId ha, BlockId b);
/// Block behind a halfpatch (invalid for the outside of a boundary patch).
BlockId halfpatch_block(const MotorcycleComplex& mc, HalfPatchId hp);
/// Outward normal of halfpatch_block(hp) at the patch, in that block's chart. For the outside of a
/// boundary patch: the normal pointing into the volume, in the chart of the inner block.
Dir halfpatch_normal(const MotorcycleComplex& mc, HalfPatchId hp);
/// Maps the chart of halfpatch_block(hp) into the chart of the block on the other side
/// (identity for boundary patches).
Transition halfpatch_transition(const MotorcycleComplex& mc, HalfPatchId hp);
/// Boundary runs of hp (exactly 4 for a valid patch), counter-clockwise around
/// halfpatch_normal(hp), directions in the chart of halfpatch_block(hp) (the inner block for the
/// outside of a boundary patch). Eq. (7): sum of lengths over the run d == over the run -d.
std::vector<PatchSide> halfpatch_sides(const MotorcycleComplex& mc, HalfPatchId hp);
/// The four corner nodes of hp in the order of halfpatch_sides (start node of each run).
std::array<NodeId, 4> patch_corners(const MotorcycleComplex& mc, HalfPatchId hp);
/// Position of node n in the chart of block b (nullopt if n is not on b or is on it several times
/// at different positions).
std::optional<Vec3Q> node_position(const MotorcycleComplex& mc, NodeId n, BlockId b);
/// True if arc a lies inside a side of block b (not on a block edge) in every occurrence. The
/// block's "side arcs" of mc.md §5.6 are its Block::arcs with location.dim == 2, its "edge nodes"
/// (T-junctions inside block edges) its Block::nodes with location.dim == 1.
bool is_flat_in_block(const MotorcycleComplex& mc, ArcId a, BlockId b);
/// True if arc a is flat in every block around it (no block has it on a block edge).
bool is_flat_arc(const MotorcycleComplex& mc, ArcId a);

/// A block around a node or arc together with the map from a reference chart into its chart.
struct BlockInChart {
  BlockId block;
  int occurrence = -1;        // index into Node::sectors or Arc::wedges
  Transition from_reference;  // chart of the first sector/wedge's block -> chart of `block`
};
/// All sectors around node n, flooded across the patches at n from sectors[0]; every sector once.
std::vector<BlockInChart> blocks_around_node(const MotorcycleComplex& mc, NodeId n);
/// All wedges around arc a in radial order, transitions composed from wedges[0].
std::vector<BlockInChart> blocks_around_arc(const MotorcycleComplex& mc, ArcId a);

/// Euler characteristic N - A + P - B of the complex.
long euler_characteristic(const MotorcycleComplex& mc);
/// Euler characteristic V - E + F - T of the tet mesh (unused vertices not counted).
long euler_characteristic(const TetMesh& m);

// ---------------------------------------------------------------------------------------------
// Construction

struct McOptions {
  /// Use the feature marks of the input: feature edges become arc edges, feature vertices nodes,
  /// and features are critical. Default on.
  bool features = true;
  Logger logger;  // progress lines (silent by default)
};

/// Builds the MC from the walls of pm (ParamMesh::wall_face; boundary faces always count as
/// walls). O(n log n) in the number of tets. Fails with InvalidInput, naming the element, if the
/// map is not exactly seamless or inverted, a wall face is not axis-aligned, a block has holonomy
/// (toroidal or a singular edge inside it) or a patch is non-orientable. Defects that still give a
/// complex (non-cuboid blocks, holes in walls, stray wall faces, non-rectangular patches) are left
/// to validate().
Result<MotorcycleComplex> build_motorcycle_complex(const ParamMesh& pm, const ParamAnalysis& pa,
                                                   const McOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Validation

struct McValidateOptions {
  int max_messages = 20;  // failures beyond this are counted, not listed
};

struct McValidation {
  std::vector<std::string> failures;  // one line each, naming the entity and why
  int n_failures = 0;
  bool ok() const { return n_failures == 0; }
};

/// Independent exact check of mc against the tet mesh (it recomputes block charts, boxes and patch
/// geometry from pm and the public data of mc): every block's tets map into one cuboid (exact
/// volume sum == box volume) and it has no singular edge inside; every patch is an axis-aligned
/// rectangle on its block sides with a uniform transition, and eq. (7) holds for the input
/// lengths; every arc is an axis-aligned straight chain of its stored length; every singular edge
/// lies on a singular arc; the boundary is covered by boundary patches; the incidences are
/// consistent; links/regions match Def. 5/6; chi(MC) == chi(tet mesh).
McValidation validate(const MotorcycleComplex& mc, const ParamMesh& pm, const ParamAnalysis& pa,
                      const McValidateOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Output

/// Writes arcs (lines) and patches (triangles) as VTK legacy polydata, atomically. Cell data:
/// "kind" (lines: 0 regular, 1 boundary, 2 singular; triangles: 3 interior patch, 4 boundary
/// patch), "id" (arc or patch id), "block" (blocks[0] of the patch, -1 for arcs).
Result<bool> write_mc_vtk(const std::string& path, const MotorcycleComplex& mc,
                          const ParamMesh& pm);

}  // namespace hexquant
