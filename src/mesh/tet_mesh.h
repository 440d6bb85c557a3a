// SPDX-License-Identifier: MIT
// Compact, immutable tetrahedral mesh topology with O(1) adjacency queries.
//
// Conventions (used by every stage):
//  - tet t = (v0, v1, v2, v3); local face i is opposite local vertex i, with the outward
//    orientation kTetFace[i]; local edge j joins kTetEdge[j].
//  - faces are numbered 0..n_faces-1; half-face h = 2f + s. Side 0 always has a tet; on a boundary
//    face side 1 has none (halfface_tet == -1). opposite(h) = h ^ 1.
//  - an edge e = (a, b) is stored with a < b. edge_tets(e) lists its tets counter-clockwise around
//    a -> b (right-hand rule w.r.t. the tets' orientation); edge_faces(e) lists the faces such that
//    edge_tets[k] lies between edge_faces[k] and edge_faces[k + 1] (cyclically for interior edges;
//    a boundary edge has one more face than tets, first and last on the boundary).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/rational.h"

namespace hexquant {

inline constexpr int kTetEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
inline constexpr int kTetFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

using Tet = std::array<int, 4>;

class TetMesh {
 public:
  TetMesh() = default;

  /// Builds the topology. Fails with ErrorCode::InvalidInput, naming the elements, when a face has
  /// more than two tets, two tets induce the same orientation on a shared face, a tet has a
  /// repeated vertex or an index out of range, or an edge or vertex is non-manifold.
  /// O(n log n) in the number of tets.
  static Result<TetMesh> build(std::vector<Vec3d> positions, std::vector<Tet> tets);

  int n_vertices() const { return static_cast<int>(positions_.size()); }
  int n_tets() const { return static_cast<int>(tets_.size()); }
  int n_faces() const { return static_cast<int>(face_vertices_.size()); }
  int n_halffaces() const { return 2 * n_faces(); }
  int n_edges() const { return static_cast<int>(edge_vertices_.size()); }
  int n_boundary_faces() const { return n_boundary_faces_; }
  /// Vertices that no tet uses.
  int n_unused_vertices() const { return n_unused_vertices_; }

  const Vec3d& position(int v) const { return positions_[v]; }
  const std::vector<Vec3d>& positions() const { return positions_; }
  const Tet& tet(int t) const { return tets_[t]; }
  const std::vector<Tet>& tets() const { return tets_; }

  /// Half-face of tet t opposite its local vertex i (the half-face seen from t).
  int tet_halfface(int t, int i) const { return tet_halffaces_[4 * t + i]; }
  int tet_face(int t, int i) const { return tet_halfface(t, i) >> 1; }
  int tet_edge(int t, int j) const { return tet_edges_[6 * t + j]; }
  /// Local index (0..3) of vertex v in tet t, or -1.
  int local_vertex(int t, int v) const;

  static int face_of(int h) { return h >> 1; }
  static int opposite(int h) { return h ^ 1; }
  /// Tet behind half-face h, or -1 for the outer side of a boundary face.
  int halfface_tet(int h) const { return halfface_tet_[h]; }
  /// Local index in halfface_tet(h) of the vertex opposite h (undefined for a tet-less side).
  int halfface_local(int h) const { return halfface_local_[h]; }
  /// Vertices of h, oriented with the normal pointing out of h's tet (for the tet-less side of a
  /// boundary face: the reversed orientation of its opposite, pointing into the mesh).
  std::array<int, 3> halfface_vertices(int h) const;
  const std::array<int, 3>& face_vertices(int f) const { return face_vertices_[f]; }
  bool is_boundary_face(int f) const { return halfface_tet_[2 * f + 1] < 0; }

  const std::array<int, 2>& edge_vertices(int e) const { return edge_vertices_[e]; }
  std::span<const int> edge_tets(int e) const {
    return {edge_tets_.data() + edge_tet_offset_[e], edge_tets_.data() + edge_tet_offset_[e + 1]};
  }
  std::span<const int> edge_faces(int e) const {
    return {edge_faces_.data() + edge_face_offset_[e],
            edge_faces_.data() + edge_face_offset_[e + 1]};
  }
  bool is_boundary_edge(int e) const {
    return edge_face_offset_[e + 1] - edge_face_offset_[e] >
           edge_tet_offset_[e + 1] - edge_tet_offset_[e];
  }

  std::span<const int> vertex_tets(int v) const {
    return {vertex_tets_.data() + vertex_tet_offset_[v],
            vertex_tets_.data() + vertex_tet_offset_[v + 1]};
  }
  bool is_boundary_vertex(int v) const { return vertex_boundary_[v] != 0; }

  /// Face with these three vertices (any order), or -1. O(log n).
  int find_face(int a, int b, int c) const;
  /// Edge with these two vertices (any order), or -1. O(log n).
  int find_edge(int a, int b) const;

 private:
  std::vector<Vec3d> positions_;
  std::vector<Tet> tets_;
  std::vector<int> tet_halffaces_;  // 4 per tet
  std::vector<int> tet_edges_;      // 6 per tet
  std::vector<int> halfface_tet_, halfface_local_;
  std::vector<std::array<int, 3>> face_vertices_;  // oriented as halfface 2f
  std::vector<std::array<int, 3>> face_keys_;      // sorted triples, ascending (for find_face)
  std::vector<std::array<int, 2>> edge_vertices_;  // ascending (for find_edge)
  std::vector<int> edge_tet_offset_, edge_tets_, edge_face_offset_, edge_faces_;
  std::vector<int> vertex_tet_offset_, vertex_tets_;
  std::vector<char> vertex_boundary_;
  int n_boundary_faces_ = 0;
  int n_unused_vertices_ = 0;
};

}  // namespace hexquant
