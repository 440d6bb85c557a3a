// SPDX-License-Identifier: MIT
// Internal to the extract stage: step 1 of the extraction, the (tet, unit cube) pieces of the
// positively oriented tets with their face crossings and named corners, and the grid points that
// degenerate tets collapse onto each other (see extract.cpp for the whole algorithm).
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "extract/extract.h"
#include "extract/grid_transition.h"

namespace hexquant::extract_detail {

enum class SimplexKind : std::int8_t { Vertex = 0, Edge = 1, Face = 2, Cell = 3 };

/// A grid point, named by the tet-mesh simplex containing it in its relative interior and its
/// integer parameter in that simplex's canonical chart (tet-mesh vertices need no parameter).
struct VertexKey {
  std::int64_t x = 0, y = 0, z = 0;
  std::int32_t id = 0;
  SimplexKind kind = SimplexKind::Vertex;
  bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.id) * 0x9E3779B97F4A7C15ull +
                      static_cast<std::uint64_t>(k.kind);
    for (std::int64_t v : {k.x, k.y, k.z}) {
      h ^= static_cast<std::uint64_t>(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

struct Piece {
  int tet = -1;
  Vec3i k;                      // cube [k, k+1]^3 in the tet's chart
  std::uint8_t face_mask = 0;   // local faces whose open triangle meets the open cube
  bool tainted = false;         // closed cube touches a simplex of an inverted tet
  bool bad_corner = false;      // a corner could not be named (non-integer transition)
  int corner_begin = 0, corner_end = 0;
};
struct CornerRec {
  std::uint8_t bits = 0;  // corner k + (bit0, bit1, bit2) of the piece's cube
  int node = -1;
};

/// Grid-point nodes with union-find (merges across degenerate tets).
struct NodeTable {
  std::unordered_map<VertexKey, int, VertexKeyHash> index;
  std::vector<Vec3d> pos;
  std::vector<char> has_pos, boundary;
  std::vector<int> parent;
  int get(const VertexKey& key) {
    auto [it, inserted] = index.try_emplace(key, static_cast<int>(parent.size()));
    if (inserted) {
      pos.push_back({0, 0, 0});
      has_pos.push_back(0);
      boundary.push_back(0);
      parent.push_back(it->second);
    }
    return it->second;
  }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (b < a) std::swap(a, b);
    parent[b] = a;
    return true;
  }
};

struct Context {
  const ParamMesh& pm;
  const ParamAnalysis& pa;
  const ExtractOptions& opt;
  const TetMesh& m;
  std::vector<GridTransition> face_tr;     // per face, side 0 -> side 1
  std::vector<GridTransition> edge_canon;  // per (tet, local edge): chart -> edge's canonical
  std::vector<char> vertex_near_inverted, edge_near_inverted, face_near_inverted;
  std::vector<char> tet_skipped;           // inverted or oversized: no pieces, taints
  Context(const ParamMesh& p, const ParamAnalysis& a, const ExtractOptions& o)
      : pm(p), pa(a), opt(o), m(p.mesh) {}

  int kind(int t) const { return pa.param_sign[t]; }
  GridTransition halfface_tr(int h) const {
    const GridTransition& f = face_tr[h >> 1];
    return (h & 1) ? f.inverse() : f;
  }
};


struct Pieces {
  std::vector<Piece> list;
  std::vector<CornerRec> corners;
  std::vector<int> tet_begin;  // pieces of tet t: [tet_begin[t], tet_begin[t + 1])
  NodeTable nodes;
};

/// Per-face and per-tet-edge grid transitions, tet kinds and counts.
void prepare(Context& cx, ExtractStats& stats);
/// Marks the vertices, edges and faces of skipped (inverted or oversized) tets.
void mark_near_skipped(Context& cx);
/// True if the tet's parametric bounding box spans more than max_cubes unit cubes.
bool tet_too_large(const ParamMesh& pm, int t, std::int64_t max_cubes);
/// Step 1 for tet t: its pieces (positive tets) or its merges (degenerate tets). Returns true if
/// the GMP integer path was needed.
bool collect_tet(const Context& cx, int t, Pieces& out, ExtractStats& stats);
/// True if the open triangle of local face i of tet t meets the open unit cube k of t's chart
/// (false for a degenerate triangle).
bool open_face_meets(const ParamMesh& pm, int t, int i, const Vec3i& k);

}  // namespace hexquant::extract_detail
