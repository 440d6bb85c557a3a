// SPDX-License-Identifier: MIT
// Generated seamless maps with known integer-grid maps, and hand-made path constraints for them.
#pragma once

#include <functional>
#include <vector>

#include "param/param.h"
#include "quantize/path_constraint.h"

namespace hexquant::test {

/// Box [0,a]x[0,b]x[0,c] of nx*ny*nz cubes, 6 Kuhn tets each, with the map u = scale * x (exact
/// rationals: a, b, c, scale are given as rationals). Vertex (i,j,k) has index i + (nx+1)(j +
/// (ny+1)k).
struct BoxSpec {
  int nx = 3, ny = 2, nz = 2;
  Rational a{3, 2}, b{1}, c{6, 5};
  Rational scale{1};
};
ParamMesh make_box(const BoxSpec& spec);
int box_vertex(const BoxSpec& spec, int i, int j, int k);

/// Re-expresses every tet's chart by a pseudo-random Oct rotation and rational translation.
/// Returns the rotations (per tet) so constraints can be transformed.
ParamMesh scramble_charts(const ParamMesh& pm, unsigned seed,
                          std::vector<Rotation>* rotations = nullptr,
                          bool integer_translations = false);

/// k wedges around the z axis; wedge i is an n x n x m grid whose chart is the quadrant
/// [0,P]^2 x [0,H]; the transition between consecutive wedges is a quarter turn about w, so the
/// axis is an interior singular edge of valence k.
struct PrismSpec {
  int k = 3, n = 2, m = 2;
  Rational side{7, 5}, height{9, 10};  // P and H of the chart
};
struct Prism {
  ParamMesh pm;
  std::vector<int> wedge_of_tet;
  int axis_bottom = -1, axis_top = -1;
  std::vector<int> outer_corner;  // per wedge: the bottom outer corner (p = q = n, l = 0)
};
Prism make_prism(const PrismSpec& spec);

/// A thick ring: the box [0,a]x[0,b]x[0,c] bent around the z axis so that x = 0 and x = a are
/// identified; the charts are unwrapped per cell, so the seam faces carry the translation -a.
struct Ring {
  ParamMesh pm;
  int nx = 0;
  std::vector<int> cell_x_of_tet;
  int vertex(int i, int j, int k) const;  // i taken modulo nx
  int ny = 0, nz = 0;
};
Ring make_ring(int nx, int ny, int nz, const Rational& a, const Rational& b, const Rational& c);

/// Shortest tet path (half-faces crossed) from t_from to t_to in the dual graph, not crossing
/// faces for which `blocked` returns true.
std::vector<int> tet_path(const TetMesh& m, int t_from, int t_to,
                          const std::function<bool(int face)>& blocked = {});
/// Some tet containing vertex v that satisfies `pred` (or any tet if pred is empty); -1 if none.
int tet_with_vertex(const TetMesh& m, int v, const std::function<bool(int tet)>& pred = {});

/// A constraint from (v_from in t_from) to (v_to in t_to) along the shortest dual path.
PathConstraint make_constraint(const TetMesh& m, int v_from, int t_from, int v_to, int t_to,
                               Vec3i offset, std::array<bool, 3> constrained = {true, true, true},
                               const std::function<bool(int face)>& blocked = {});

/// Path constraints that pin every integer quantity of an existing integer-grid map `igm`
/// (boundary and feature planes, singular and feature lines, feature points, every transition
/// translation) relative to the root, along a BFS tree of tets: a stand-in for a quantizer on real
/// data. Offsets are read from `igm`, so a map built from them must reproduce its integers.
PathConstraintSet constraints_from_igm(const ParamMesh& igm, const ParamAnalysis& pa,
                                       int root_vertex, int root_tet);

}  // namespace hexquant::test
