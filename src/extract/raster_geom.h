// SPDX-License-Identifier: MIT
// Internal to the extract stage: the exact geometry of one tet's chart used by the rasterizing
// extractor (raster.cpp, raster_cells.cpp). The chart is scaled to integers, P_i = D (u_i - o)
// (D the lcm of the denominators, o an integer offset), and the four inward face normals n_i are
// computed once, so every predicate on a grid point q is the sign of a linear form
// f_i(q) = n_i . (D (q - o) - P_a(i)) (degree 3 in the coordinates), and every predicate on a
// direction the sign of n_i . x (degree 2). Two instantiations: __int128, exact when the scaled
// coordinates are below 2^kRasterBits (bounds below), and GMP integers for everything else.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>

#include "extract/exact_grid.h"
#include "extract/grid_transition.h"
#include "param/param.h"

namespace hexquant::extract_detail {

/// Every point the rasterizer or a trace evaluates lies within kRasterMargin units of the tet's
/// parametric bounding box. With |D (q - o)| and |P_i| below 2^B, differences are below 2^(B+1),
/// normal components below 2^(2B+3) and f_i below 3 * 2^(3B+4) < 2^(3B+6): B = 40 keeps every
/// value below 2^126, so __int128 never overflows.
inline constexpr int kRasterBits = 40;
inline constexpr int kRasterMargin = 3;

/// A small integer transition x -> R x + t (a signed permutation and an integer translation),
/// inlined for the inner loops.
struct FastTransition {
  std::array<std::int8_t, 3> axis{0, 1, 2}, sign{1, 1, 1};
  Vec3i t{0, 0, 0};
  static FastTransition from(const GridTransition& g) {
    FastTransition f;
    for (int i = 0; i < 3; ++i) {
      f.axis[i] = static_cast<std::int8_t>(g.r.axis(i));
      f.sign[i] = static_cast<std::int8_t>(g.r.sign(i));
    }
    f.t = g.t;
    return f;
  }
  Vec3i rotate(const Vec3i& x) const {
    return {sign[0] * x[axis[0]], sign[1] * x[axis[1]], sign[2] * x[axis[2]]};
  }
  Vec3i apply(const Vec3i& x) const { return rotate(x) + t; }
  /// first.then(second) = second(first(x)).
  FastTransition then(const FastTransition& s) const {
    FastTransition r;
    for (int i = 0; i < 3; ++i) {
      r.axis[i] = axis[s.axis[i]];
      r.sign[i] = static_cast<std::int8_t>(s.sign[i] * sign[s.axis[i]]);
    }
    r.t = s.apply(t);
    return r;
  }
  FastTransition inverse() const {
    FastTransition r;
    for (int i = 0; i < 3; ++i) {
      r.axis[axis[i]] = static_cast<std::int8_t>(i);
      r.sign[axis[i]] = sign[i];
    }
    r.t = -r.rotate(t);
    return r;
  }
  bool operator==(const FastTransition&) const = default;
};

/// Exact geometry of one positively oriented tet (see the file comment).
template <class Int>
struct TetGeom {
  ScaledTet<Int> st;
  std::array<IVec<Int>, 4> n;  // inward normals: n_i . (P_i - P_a(i)) = det > 0
  Int det;

  /// Local scaled coordinates of the chart point q: D (q - o).
  IVec<Int> scaled(const Vec3i& q) const {
    return {Int(st.d * Int(q[0] - st.offset[0])), Int(st.d * Int(q[1] - st.offset[1])),
            Int(st.d * Int(q[2] - st.offset[2]))};
  }
  /// f_i at the chart grid point q (f_i / det is q's barycentric coordinate for vertex i).
  Int f(int i, const Vec3i& q) const { return dot(n[i], sub(scaled(q), st.p[kTetFace[i][0]])); }
  int sign_f(int i, const Vec3i& q) const { return sign_of(f(i, q)); }
  /// Sign of n_i . x for a direction x with small integer components.
  int sign_dir(int i, const Vec3i& x) const {
    const IVec<Int> xi{Int(x[0]), Int(x[1]), Int(x[2])};
    return sign_of(dot(n[i], xi));
  }
  /// Sign of det(e, y, x) for the tet edge e = P_b - P_a, y = D q - P_a and a small direction x.
  int sign_edge(int a, int b, const Vec3i& q, const Vec3i& x) const {
    const IVec<Int> e = sub(st.p[b], st.p[a]);
    const IVec<Int> y = sub(scaled(q), st.p[a]);
    const IVec<Int> xi{Int(x[0]), Int(x[1]), Int(x[2])};
    return sign_of(dot(cross(e, y), xi));
  }
  /// Sign of det(e, w, x) for small directions w and x.
  int sign_edge_dir(int a, int b, const Vec3i& w, const Vec3i& x) const {
    const IVec<Int> e = sub(st.p[b], st.p[a]);
    const IVec<Int> wi{Int(w[0]), Int(w[1]), Int(w[2])};
    const IVec<Int> xi{Int(x[0]), Int(x[1]), Int(x[2])};
    return sign_of(dot(cross(e, wi), xi));
  }
};

template <class Int>
void finish_geom(TetGeom<Int>& g) {
  for (int i = 0; i < 4; ++i) {
    const IVec<Int>& a = g.st.p[kTetFace[i][0]];
    const IVec<Int>& b = g.st.p[kTetFace[i][1]];
    const IVec<Int>& c = g.st.p[kTetFace[i][2]];
    g.n[i] = cross(sub(c, a), sub(b, a));  // inward: kTetFace is outward
  }
  g.det = dot(g.n[0], sub(g.st.p[0], g.st.p[kTetFace[0][0]]));
}

/// Both instantiations of one tet; `big` says which one is set.
struct AnyGeom {
  int tet = -1;
  bool big = false;
  TetGeom<Int128> small;
  TetGeom<mpz_class> large;
  template <class F>
  decltype(auto) visit(F&& f) const {
    if (big) return f(large);
    return f(small);
  }
};

/// Per-tet inputs of the fast path: whether the chart's doubles are its exact values.
struct RasterInput {
  const ParamMesh& pm;
  std::vector<char> double_exact;  // per tet
  explicit RasterInput(const ParamMesh& p);
};

/// Builds the geometry of tet t: from the exact doubles with shifts when possible (no GMP),
/// else from the rationals; chooses __int128 when the bound of kRasterBits holds.
void build_geom(const RasterInput& in, int t, AnyGeom& g);

/// trunc(a / b) as a double (rounding towards zero, as mpq_get_d), for 0 <= a <= b, b > 0.
double ratio_to_double(const Int128& a, const Int128& b);
double ratio_to_double(const mpz_class& a, const mpz_class& b);

}  // namespace hexquant::extract_detail
