// SPDX-License-Identifier: MIT
// Centres of the 24-tet split. A hex with positive corner Jacobians can still have a split tet
// that is not positive when its quads are strongly non-planar: the corner averages then lie on
// the wrong side of a triangle. The induced map (paper Sec. 1.1) only fixes the parameters of the
// centres, so their 3D positions may move into the kernel of the triangles around them; this
// keeps the parametrization exact and changes the tet mesh's geometry only inside such hexes
// (and, for a boundary quad, its triangulation by less than the quad's own non-planarity).
#include "hexmesh/centres.h"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/predicates.h"

namespace hexquant {
namespace {

struct Split {
  const HexMesh& m;
  const HexTopology& t;
  SplitCentres& c;

  const Vec3d& corner(int h, int f, int i) const {
    return m.vertices[m.hexes[h][kHexFace[f][i % 4]]];
  }
  bool positive(int h, int f, int i) const {
    return orient3d(corner(h, f, i), corner(h, f, i + 1), c.cell[h], c.face[t.hex_quad[h][f]]) ==
           Sign::Positive;
  }
  int bad_in_hex(int h) const {
    int n = 0;
    for (int f = 0; f < 6; ++f)
      for (int i = 0; i < 4; ++i) n += positive(h, f, i) ? 0 : 1;
    return n;
  }
  int bad_at_quad(int q) const {
    int n = 0;
    for (int hq : t.quad_hex[q]) {
      if (hq < 0) continue;
      for (int i = 0; i < 4; ++i) n += positive(hq / 6, hq % 6, i) ? 0 : 1;
    }
    return n;
  }
};

/// One half-space n.x >= n.a of the LP, n of unit length.
struct HalfSpace {
  Vec3d n;
  double rhs;
};

void add_half_space(std::vector<HalfSpace>& hs, const Vec3d& n, const Vec3d& a) {
  const double len = norm(n);
  if (!(len > 0) || !std::isfinite(len)) return;  // degenerate triangle: no point helps
  const Vec3d u = (1.0 / len) * n;
  hs.push_back({u, dot(u, a)});
}

/// The point of the box [lo, hi] maximizing the smallest signed distance to the half-spaces
/// (Clp, doubles; callers decide with exact predicates). False if Clp gives no solution.
bool deepest_point(const std::vector<HalfSpace>& hs, const Vec3d& lo, const Vec3d& hi, Vec3d& x) {
  CoinPackedMatrix a(false, 0, 0);
  a.setDimensions(0, 4);  // x, y, z, then the margin t
  std::vector<double> rlo, rhi;
  const int idx[4] = {0, 1, 2, 3};
  for (const HalfSpace& h : hs) {
    const double val[4] = {h.n[0], h.n[1], h.n[2], -1.0};
    a.appendRow(4, idx, val);
    rlo.push_back(h.rhs);
    rhi.push_back(COIN_DBL_MAX);
  }
  const double clo[4] = {lo[0], lo[1], lo[2], -COIN_DBL_MAX};
  const double chi[4] = {hi[0], hi[1], hi[2], COIN_DBL_MAX};
  const double obj[4] = {0, 0, 0, -1.0};
  ClpSimplex lp;
  lp.setLogLevel(0);
  lp.loadProblem(a, clo, chi, obj, rlo.data(), rhi.data());
  lp.primal();
  if (lp.status() != 0) return false;
  const double* s = lp.primalColumnSolution();
  x = {s[0], s[1], s[2]};
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

/// Moves `point` to the LP's deepest point if that strictly lowers the exact count `bad()` of
/// the non-positive tets it touches; otherwise leaves it.
template <class Count>
bool move_if_fewer(Vec3d& point, const std::vector<HalfSpace>& hs, const Vec3d& lo, const Vec3d& hi,
                   Count&& bad) {
  Vec3d x;
  if (!deepest_point(hs, lo, hi, x)) return false;
  const int before = bad();
  const Vec3d old = point;
  point = x;
  if (bad() < before) return true;
  point = old;
  return false;
}

void grow_box(Vec3d& lo, Vec3d& hi, const Vec3d& p) {
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::min(lo[k], p[k]);
    hi[k] = std::max(hi[k], p[k]);
  }
}

// orient3d(a, b, x, d) = (x - a) . ((d - a) x (b - a)): affine in the cell centre x.
bool move_cell_centre(const Split& s, int h) {
  std::vector<HalfSpace> hs;
  Vec3d lo = s.m.vertices[s.m.hexes[h][0]], hi = lo;
  for (int v : s.m.hexes[h]) grow_box(lo, hi, s.m.vertices[v]);
  for (int f = 0; f < 6; ++f) {
    const Vec3d& d = s.c.face[s.t.hex_quad[h][f]];
    for (int i = 0; i < 4; ++i) {
      const Vec3d& a = s.corner(h, f, i);
      add_half_space(hs, cross(d - a, s.corner(h, f, i + 1) - a), a);
    }
  }
  return move_if_fewer(s.c.cell[h], hs, lo, hi, [&] { return s.bad_in_hex(h); });
}

// orient3d(a, b, c, x) = (x - a) . ((b - a) x (c - a)): affine in the face centre x, with the
// cell centres c of both hexes at the quad fixed.
bool move_face_centre(const Split& s, int q) {
  std::vector<HalfSpace> hs;
  Vec3d lo = s.m.vertices[s.t.quad_vertices[q][0]], hi = lo;
  for (int v : s.t.quad_vertices[q]) grow_box(lo, hi, s.m.vertices[v]);
  for (int hq : s.t.quad_hex[q]) {
    if (hq < 0) continue;
    const int h = hq / 6, f = hq % 6;
    for (int i = 0; i < 4; ++i) {
      const Vec3d& a = s.corner(h, f, i);
      add_half_space(hs, cross(s.corner(h, f, i + 1) - a, s.c.cell[h] - a), a);
    }
  }
  return move_if_fewer(s.c.face[q], hs, lo, hi, [&] { return s.bad_at_quad(q); });
}

}  // namespace

SplitCentres place_split_centres(const HexMesh& m, const HexTopology& t) {
  SplitCentres c;
  c.face.reserve(t.quad_vertices.size());
  for (const auto& q : t.quad_vertices) {
    Vec3d p{0, 0, 0};
    for (int v : q) p += m.vertices[v];
    c.face.push_back(0.25 * p);
  }
  c.cell.reserve(m.hexes.size());
  for (const auto& h : m.hexes) {
    Vec3d p{0, 0, 0};
    for (int v : h) p += m.vertices[v];
    c.cell.push_back(0.125 * p);
  }
  const Split s{m, t, c};
  std::vector<int> bad;
  for (int h = 0; h < m.n_hexes(); ++h)
    if (s.bad_in_hex(h) > 0) bad.push_back(h);
  std::vector<char> cell_moved(m.hexes.size(), 0), face_moved(t.quad_vertices.size(), 0);
  // Cell centres first (they touch one hex only); then the quads of the hexes still not
  // positive, whose centres are shared with the neighbour; a few rounds, since each move changes
  // the other's kernel. Bounded: each round costs O(bad hexes) LPs of at most 24 rows.
  for (int round = 0; round < 4 && !bad.empty(); ++round) {
    for (int h : bad)
      if (move_cell_centre(s, h)) cell_moved[h] = 1;
    for (int h : bad)
      for (int f = 0; f < 6 && s.bad_in_hex(h) > 0; ++f)
        if (move_face_centre(s, t.hex_quad[h][f])) face_moved[t.hex_quad[h][f]] = 1;
    // A cell centre touches its own 24 tets only and a quad centre the 8 tets at its quad, each
    // counted before and after, so no move spoils another hex: the bad set only shrinks.
    std::vector<int> still;
    for (int h : bad)
      if (s.bad_in_hex(h) > 0) still.push_back(h);
    bad = std::move(still);
  }
  c.moved_cells = static_cast<int>(std::count(cell_moved.begin(), cell_moved.end(), 1));
  c.moved_faces = static_cast<int>(std::count(face_moved.begin(), face_moved.end(), 1));
  return c;
}

}  // namespace hexquant
