// SPDX-License-Identifier: MIT
// Mutable tet mesh for embedding walls exactly (mc.md §4.4): edge, face and tet splits with exact
// chart inheritance, transition inheritance, child maps and tombstones. Internal to the trace
// stage; the result is rebuilt into an immutable ParamMesh at the end.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/octahedral.h"
#include "core/rational.h"
#include "param/param.h"

namespace hexquant::trace {

/// Key of an undirected edge (a, b).
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

/// Per tet-face flags.
enum FaceFlag : std::uint8_t { kWall = 1, kFeature = 2 };

/// Tet mesh with per-tet charts. Faces are not stored: a face is (tet, local index i) = the face
/// opposite local vertex i, and its twin is found through adj(). Transitions are stored per
/// tet-face as ids into a table where id ^ 1 is the inverse of id (ids 0 and 1 are the identity).
/// Deleted tets stay as tombstones with their children listed, so handles never dangle.
class RefineMesh {
 public:
  /// Copies the mesh, charts and transitions of `pm` (pa = analyze(pm)); boundary faces and the
  /// input's feature faces become walls; singular edges and boundary creases are recorded with
  /// their quarter turns.
  RefineMesh(const ParamMesh& pm, const ParamAnalysis& pa);

  int n_tets() const { return static_cast<int>(tv_.size()); }
  int n_vertices() const { return static_cast<int>(pos_.size()); }
  int n_alive_tets() const { return n_alive_; }
  bool alive(int t) const { return alive_[t] != 0; }
  const std::array<int, 4>& tet(int t) const { return tv_[t]; }
  int local(int t, int v) const {
    for (int i = 0; i < 4; ++i)
      if (tv_[t][i] == v) return i;
    return -1;
  }
  bool contains(int t, int v) const { return local(t, v) >= 0; }
  /// Chart value of local vertex i of tet t (exact) and its double copy.
  const Vec3Q& param(int t, int i) const { return chart_[4 * static_cast<std::size_t>(slot_[t]) + i]; }
  const Vec3d& param_d(int t, int i) const { return chart_d_[4 * static_cast<std::size_t>(slot_[t]) + i]; }
  const Vec3d& position(int v) const { return pos_[v]; }
  /// Moves the exact chart of alive tet t out (for a snapshot; restore_param puts it back).
  Vec3Q take_param(int t, int i) { return std::move(chart_[4 * static_cast<std::size_t>(slot_[t]) + i]); }
  void restore_param(int t, int i, const Vec3Q& q) { chart_[4 * static_cast<std::size_t>(slot_[t]) + i] = q; }
  /// Input tet this tet was refined from.
  int origin(int t) const { return origin_[t]; }

  /// Neighbour across the face opposite local vertex i, or -1 on the boundary.
  int adj(int t, int i) const { return adj_[t][i]; }
  /// Local index, in adj(t, i), of the face shared with t.
  int twin_local(int t, int i) const;
  /// Transition of face (t, i): maps t's chart into adj(t, i)'s chart.
  const Transition& transition(int t, int i) const { return transitions_[tr_[t][i]]; }
  bool identity_transition(int t, int i) const { return tr_[t][i] < 2; }

  std::uint8_t face_flags(int t, int i) const { return flags_[t][i]; }
  bool is_wall(int t, int i) const { return (flags_[t][i] & kWall) != 0; }
  double wall_distance(int t, int i) const { return wdist_[t][i]; }
  /// Marks face (t, i) and its twin as a wall with the given distance.
  void set_wall(int t, int i, double distance);
  void clear_wall(int t, int i);

  /// Quarter turns of a special edge (interior singular: != 4; boundary crease: != 2), or 0.
  int special_edge(int a, int b) const {
    const auto it = special_.find(edge_key(a, b));
    return it == special_.end() ? 0 : it->second;
  }
  bool is_feature_edge(int a, int b) const { return feature_edges_.count(edge_key(a, b)) != 0; }
  bool is_feature_vertex(int v) const { return feature_vertex_[v] != 0; }

  /// The tets around edge (a, b), starting at t (which must contain it) and leaving t through its
  /// face (a, b, first_out) (first_out a vertex of t other than a, b; -1: any). For a boundary
  /// edge the walk goes to the boundary and, if it did not start there, continues from t the
  /// other way (so the list is not cyclic then). Returns true if the edge is on the boundary.
  bool ring(int t, int a, int b, std::vector<int>& out, int first_out = -1) const;

  /// Splits edge (a, b) at N = (1 - s) a + s b, 0 < s < 1 exact, in every tet around it (t is one
  /// of them). Returns N. Every child gets its parent's chart with the lost corner replaced by N's
  /// exact value in that chart; faces inherit transitions and flags; new inner faces get the
  /// identity and no flags.
  int split_edge(int t, int a, int b, const Rational& s);
  /// Splits face (t, i) at the point with barycentric weights w (positive, sum 1) of its corners
  /// in the order of the face's local vertices (i+1, i+2, i+3 mod 4). Returns the new vertex.
  int split_face(int t, int i, const std::array<Rational, 3>& w);
  /// Splits tet t at the point with barycentric weights w (positive, sum 1). Returns the vertex.
  int split_tet(int t, const std::array<Rational, 4>& w);

  /// k-th child of a split tet (children are created consecutively).
  int child(int t, int k) const { return child_begin_[t] + k; }
  int n_children(int t) const { return child_count_[t]; }
  const std::vector<Transition>& transition_table() const { return transitions_; }
  int transition_id(int t, int i) const { return tr_[t][i]; }

  /// Leaf descendants of tet t (t itself if alive), in creation order.
  void leaves(int t, std::vector<int>& out) const;
  /// Leaf sub-edges of edge (a, b) after splits.
  void leaf_edges(int a, int b, std::vector<std::array<int, 2>>& out) const;

  /// Sum of exact parametric volumes (times 6) of the alive tets, per input tet.
  std::vector<Rational> volume6_per_origin(int n_input_tets) const;

 private:
  int new_vertex(const Vec3d& p);
  int new_tet(const std::array<int, 4>& v, int origin);
  void set_back(int nb, int old_tet, int new_tet);
  void kill(int t, int first_child, int n_children);
  void inherit_edge(int a, int b, int n);

  std::vector<Vec3d> pos_;
  std::vector<char> feature_vertex_;
  std::vector<std::array<int, 4>> tv_, adj_, tr_;
  std::vector<std::array<std::uint8_t, 4>> flags_;
  std::vector<std::array<double, 4>> wdist_;
  void set_param(int t, int i, const Vec3Q& q, const Vec3d& d) {
    chart_[4 * static_cast<std::size_t>(slot_[t]) + i] = q;
    chart_d_[4 * static_cast<std::size_t>(slot_[t]) + i] = d;
  }
  // Charts live in slots of 4 corners; a dead tet's slot is recycled (its chart is never read
  // again: children carry the same frame), so memory follows the alive tets.
  std::vector<Vec3Q> chart_;
  std::vector<Vec3d> chart_d_;
  std::vector<int> slot_, free_slots_;
  std::vector<char> alive_;
  std::vector<int> origin_, child_begin_, child_count_;
  std::vector<Transition> transitions_;
  std::unordered_map<std::uint64_t, int> special_;
  std::unordered_set<std::uint64_t> feature_edges_;
  std::unordered_map<std::uint64_t, int> split_at_;  // edge -> vertex it was split at
  int n_alive_ = 0;
};

}  // namespace hexquant::trace
