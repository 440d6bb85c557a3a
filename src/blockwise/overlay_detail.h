// SPDX-License-Identifier: MIT
// Internal to the blockwise overlay (overlay.cpp, selective.cpp): vertex naming and the pieces of
// a clipped tet.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "blockwise/clip.h"
#include "blockwise/overlay.h"

namespace hexquant::blockwise::detail {

/// A new vertex is named by where it lies, so every tet that meets it finds the same vertex:
/// inside a patch by (patch, exact position in the chart of patch.blocks[0]) - the same from both
/// sides -, inside a block by (block, exact position in the block chart).
struct VertexKey {
  int kind = 0;    // 1: inside a patch, 2: inside a block
  int entity = 0;  // patch or block id
  Vec3Q x;
  bool operator==(const VertexKey& o) const {
    return kind == o.kind && entity == o.entity && x == o.x;
  }
};

struct KeyHash {
  std::size_t operator()(const VertexKey& k) const;
};

/// Output vertices: the input vertices with their ids, then new ones by key.
class Registry {
 public:
  Registry(const ParamMesh& pm, OverlayMesh& out);
  int find_or_add(VertexKey key, const std::function<Vec3d()>& position);
  /// The canonical order: input vertices by id, then patch vertices, then block vertices, each
  /// by entity and exact position. Every fan and cone is taken from the smallest vertex.
  bool less(int a, int b) const;
  bool is_input(int v) const { return v < nv_; }
  const VertexKey& key(int v) const { return keys_[v - nv_]; }

 private:
  int nv_;
  OverlayMesh& out_;
  std::unordered_map<VertexKey, int, KeyHash> map_;
  std::vector<VertexKey> keys_;
};

/// Where points of a patch are named: the patch and the map from the chart of the block on one
/// of its sides into the chart of patch.blocks[0].
struct PatchSide {
  int patch = -1;
  Transition to_canonical;
};

/// What a tet knows about its corners and faces.
struct TetContext {
  int tet = -1, block = -1;
  std::array<Vec3Q, 4> s;  // corners in the block chart
  std::array<int, 4> vid{};
  std::array<int, 4> face{};      // mesh face ids, per local face
  std::array<PatchSide, 4> side;  // per local face (patch -1 inside the block)
};

struct Naming {
  const ParamMesh& pm;
  const MotorcycleComplex& mc;
  std::vector<int> edge_patch;  // per mesh edge: its one patch, -1 none, -2 an arc edge
};

Naming make_naming(const ParamMesh& pm, const MotorcycleComplex& mc);
TetContext tet_context(const Naming& nm, int t);
/// The side of the patch through edge e that tet t sees.
PatchSide patch_side_at_edge(const Naming& nm, int e, int t);

/// The output vertex for point x (block chart of c) on the element of tet c given by its face
/// bits (3 bits: a corner; 2: an edge; 1: a face; 0: inside). New vertices on arc edges are an
/// error (the cone faces meet arcs only at nodes).
Result<int> name_point(const Naming& nm, const TetContext& c, const Vec3Q& x, const Vec3d& xd,
                       unsigned face_bits, Registry& reg);
/// The position of new vertex v in the block chart of c, from its name (v must lie in the closure
/// of c).
Vec3Q chart_position(const Naming& nm, const TetContext& c, const Registry& reg, int v);

/// The cone map of block cone at block-chart point x (exact; x must lie in the block box).
Result<Vec3Q> cone_value(const BlockCone& cone, const Vec3Q& x, const Vec3d& xd);

/// The pieces of a tet clipped by the cells of its block's cone (the cell index per piece).
struct Pieces {
  std::vector<Polytope> pieces;
  std::vector<int> cell;
};
Pieces clip_tet(const TetContext& c, const BlockCone& cone);

}  // namespace hexquant::blockwise::detail
