// SPDX-License-Identifier: MIT
// Immutable snapshots of the refined mesh, block discovery (mc.md §5.1-5.3) and the patch / arc /
// node bookkeeping used for counting and reduction (§5.5, §6). Internal to the trace stage.
#pragma once

#include <array>
#include <queue>
#include <string>
#include <vector>

#include "core/error.h"
#include "param/param.h"
#include "trace/refine_mesh.h"

namespace hexquant::trace {

/// Face transitions: id[f] indexes `table`, which stores pairs (T, T^-1) at (2j, 2j + 1); T maps
/// the chart of halfface_tet(2f) into the chart of halfface_tet(2f + 1).
struct FaceTransitions {
  std::vector<int> id;
  std::vector<Transition> table{Transition::identity(), Transition::identity()};
  const Transition& of_halfface(int h) const { return table[id[h >> 1] ^ (h & 1)]; }
  /// Builds it from an analysis of the same mesh.
  static FaceTransitions from_analysis(const ParamMesh& pm, const ParamAnalysis& pa);
};

/// The refined mesh rebuilt as a ParamMesh (walls = wall flags), plus what tracing knows that an
/// analysis would have to recompute.
struct Snapshot {
  ParamMesh pm;
  std::vector<int> refine_tet;     // per snapshot tet
  std::vector<int> refine_vertex;  // per snapshot vertex
  FaceTransitions transitions;
  std::vector<std::int8_t> special;  // per edge: quarter turns of a singular edge / crease, else 0
  std::vector<char> boundary_edge;   // per edge
};
/// Builds the snapshot. The exact charts are moved out of rm (no second copy of the largest
/// data); call restore_charts before refining rm further.
Result<Snapshot> make_snapshot(RefineMesh& rm, const ParamMesh& input);
void restore_charts(RefineMesh& rm, const Snapshot& snap);

/// Direction of a halfface normal as 2 * axis + (negative ? 1 : 0), in the chart of tet t, for
/// the face of t opposite local vertex i; -1 if the face is not on an iso-plane.
int normal_dir(const ParamMesh& pm, int t, int i);
/// Image of direction d (2 * axis + negative) under rotation r.
int rotate_dir(Rotation r, int d);

struct BlockInfo {
  std::vector<int> tets;
  bool toroidal = false;
  int torus_axis = -1;  // block frame axis of the holonomy translation
  bool cuboid = false;
  bool self_adjacent = false;
  std::vector<int> self_axes;  // candidate split axes (block frame)
  Vec3Q lo, hi;                // box in the block frame (valid if cuboid)
  std::string problem;         // why it is not a cuboid
};

struct Blocks {
  std::vector<int> block_of;          // per tet
  std::vector<int> frame_id;          // per tet: -1 (identity) or index into frames
  std::vector<Transition> frames;
  /// Transition of tet t's chart into its block's frame.
  const Transition& to_block(int t) const {
    static const Transition kIdentity;
    return frame_id[t] < 0 ? kIdentity : frames[frame_id[t]];
  }
  bool identity_frame(int t) const { return frame_id[t] < 0; }
  std::vector<BlockInfo> blocks;
  int toroidal() const;
  int self_adjacent() const;
  int non_cuboid() const;  // blocks that are neither toroidal nor cuboids
};

/// Flood fill across non-wall faces; makes each block transition-free (per-tet transition into
/// the frame of its first tet); detects holonomy (toroidal), checks the cuboid property exactly
/// (every wall face of the block on the bounding box, on the side its normal says, and the sum of
/// exact tet volumes equal to the box volume) and detects self-adjacency across faces, edges and
/// vertices. check_cuboids = false skips the cuboid check (BlockInfo::cuboid stays false, lo/hi
/// unset) for callers that only read the partition, toroidality and self-adjacency.
Blocks discover_blocks(const ParamMesh& pm, const std::vector<char>& wall,
                       const FaceTransitions& tr, bool check_cuboids = true);

/// Patch / arc / node structure of a wall configuration on an immutable mesh, with the
/// reduction of mc.md §6.
struct ReduceOptions {
  bool keep_singular_walls = false;
  bool avoid_self_adjacency = false;
};

class Complex {
 public:
  /// special: per edge quarter turns of singular edges and creases (0 otherwise); feature_edge
  /// per edge (may be empty).
  Complex(const ParamMesh& pm, const FaceTransitions& tr, std::vector<char> wall,
          std::vector<std::int8_t> special, const Blocks& blocks);

  /// Counts of the current configuration (blocks from the block union-find).
  Result<bool> count(int& patches, int& arcs, int& nodes) const;
  int n_blocks() const;
  /// Every patch (wall faces joined across non-arc edges) is a rectangle; returns the first
  /// offending face or -1.
  int non_rectangular_patch() const;
  /// Patches that reduce() could still remove (0 after reduce()).
  int count_removable(const ReduceOptions& options);
  /// Greedy reduction; returns the number of removed patches.
  int reduce(const ReduceOptions& options);

  const std::vector<char>& wall() const { return wall_; }
  /// Compact block ids (0..n_blocks-1) per tet.
  std::vector<int> block_ids() const;

 private:
  bool is_arc(int e) const;
  /// Going around edge e from its face at position j (in edge_faces) into the tets at positions
  /// j, j+1, ... (up) or j-1, j-2, ... (down): is the next wall face bent against face j?
  /// Returns 1 bent, 0 flat, -1 if no wall face follows (should not happen).
  int bent(int e, int j, bool up) const;
  int find_patch(int f) const;
  int find_block(int b) const;
  void unite_patches(int f, int g);
  bool removable(int root, const ReduceOptions& options);
  /// Would removing patch `root` (between blocks b1 and b2) merge patches into a non-rectangle?
  /// The builder derives patches from the walls alone, so every merge must give a rectangle.
  bool merges_into_rectangles(int root, int b1, int b2);
  void remove(int root);
  bool shares_more(int b1, int b2, int root) const;
  int local_face(int t, int f) const;
  /// Transition of tet t's chart into the frame of its (merged) block.
  Transition root_frame(int t) const;
  /// True if the faces of the patches `roots` together form one rectangle: exact areas in a
  /// common frame, each face read from its halfface in block b1 or b2 (frame of b2 mapped by
  /// b2_to_b1).
  bool union_is_rectangle(const std::vector<int>& roots, int b1, int b2, const Transition& b2_to_b1) const;
  /// Transition from the frame of block root `from` into that of `to` across a face of patch root.
  Transition frame_across(int root, int from, int to) const;

  const ParamMesh& pm_;
  const FaceTransitions& tr_;
  std::vector<char> wall_;
  std::vector<std::int8_t> special_;
  const Blocks& blocks_;
  std::vector<int> tet_block_;               // initial block per tet
  std::vector<Transition> block_to_root_;    // per initial block: its frame -> its root's frame
  std::vector<std::vector<int>> members_;    // per block root: the initial blocks in it
  mutable std::vector<int> patch_parent_;    // per face
  mutable std::vector<int> block_parent_;    // per initial block
  std::vector<std::vector<int>> patch_faces_;   // per patch root
  std::vector<double> patch_dist_;              // per patch root: min wall distance
  std::vector<std::vector<int>> block_tets_;    // per block root
  std::vector<char> feature_edge_, feature_face_;
  std::vector<int> singular_degree_;            // per vertex: special edges at it
  std::priority_queue<std::pair<double, int>> heap_;  // (patch min distance, patch root)
};

}  // namespace hexquant::trace
