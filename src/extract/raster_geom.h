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
#include <cmath>
#include <cstdint>

#include "extract/exact_grid.h"
#include "extract/grid_transition.h"
#include "param/param.h"

namespace hexquant::extract_detail {

/// Every grid point the rasterizer or a trace evaluates in a tet lies within one unit of the tet's
/// parametric bounding box (a trace's start and end are one unit apart and its path meets the
/// tet), so |q - o| <= extent + 2 with o = floor(u_0). With |D (q - o)| and |P_i| below 2^B,
/// differences are below 2^(B+1), normal components below 2^(2B+3) and f_i below
/// 3 * 2^(3B+4) < 2^(3B+6). With B = 60, coordinates and differences fit int64, normals and
/// every degree-2 predicate __int128, and f_i the 192-bit Wide below (TetGeom64).
inline constexpr int kRasterBits = 60;

/// A 192-bit signed integer hi * 2^64 + lo with 0 <= lo < 2^64: the value of f_i in TetGeom64.
struct Wide {
  Int128 hi = 0;
  std::uint64_t lo = 0;
};
inline int sign_of(const Wide& w) {
  return w.hi > 0 ? 1 : w.hi < 0 ? -1 : (w.lo != 0 ? 1 : 0);
}
/// n . x exactly, for |n_c| < 2^123 and |x_c| < 2^61 (no intermediate exceeds 2^126).
inline Wide wide_dot(const std::array<Int128, 3>& n, const std::array<std::int64_t, 3>& x) {
  Int128 hi = 0, lo = 0;
  for (int c = 0; c < 3; ++c) {
    const auto nh = static_cast<std::int64_t>(n[c] >> 64);  // n = nh 2^64 + nl, 0 <= nl < 2^64
    const auto nl = static_cast<std::uint64_t>(static_cast<UInt128>(n[c]));
    hi += Int128(nh) * x[c];
    lo += Int128(nl) * x[c];
  }
  hi += lo >> 64;  // arithmetic shift: floor(lo / 2^64)
  return {hi, static_cast<std::uint64_t>(static_cast<UInt128>(lo))};
}
inline long double approx(const Wide& w) {
  return static_cast<long double>(w.hi) * 18446744073709551616.0L + static_cast<long double>(w.lo);
}
inline long double approx(const mpz_class& x) {
  return x.get_d();
}
mpz_class to_mpz(const Wide& w);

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

/// The tet with 64-bit scaled coordinates (|P|, |D (q - o)| < 2^60; see kRasterBits): normals
/// and degree-2 predicates in __int128, f_i in Wide. The same interface as TetGeom<mpz_class>.
struct TetGeom64 {
  using I3 = std::array<std::int64_t, 3>;
  std::array<I3, 4> p;
  std::int64_t d = 1;
  Vec3i offset{0, 0, 0};
  std::array<std::array<Int128, 3>, 4> n;
  Wide det;

  I3 scaled(const Vec3i& q) const {
    return {d * (q[0] - offset[0]), d * (q[1] - offset[1]), d * (q[2] - offset[2])};
  }
  static I3 minus(const I3& a, const I3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
  Wide f(int i, const Vec3i& q) const {
    return wide_dot(n[i], minus(scaled(q), p[kTetFace[i][0]]));
  }
  int sign_f(int i, const Vec3i& q) const { return sign_of(f(i, q)); }
  int sign_dir(int i, const Vec3i& x) const {
    return sign_of(n[i][0] * x[0] + n[i][1] * x[1] + n[i][2] * x[2]);
  }
  static int sign_triple(const I3& e, const I3& y, const Vec3i& x) {
    const Int128 c0 = Int128(e[1]) * y[2] - Int128(e[2]) * y[1];
    const Int128 c1 = Int128(e[2]) * y[0] - Int128(e[0]) * y[2];
    const Int128 c2 = Int128(e[0]) * y[1] - Int128(e[1]) * y[0];
    return sign_of(c0 * x[0] + c1 * x[1] + c2 * x[2]);
  }
  int sign_edge(int a, int b, const Vec3i& q, const Vec3i& x) const {
    return sign_triple(minus(p[b], p[a]), minus(scaled(q), p[a]), x);
  }
  int sign_edge_dir(int a, int b, const Vec3i& w, const Vec3i& x) const {
    return sign_triple(minus(p[b], p[a]), I3{w[0], w[1], w[2]}, x);
  }
  /// x-slope of f_i per unit step of the chart's x (D n_ix), approximately, and its exact sign.
  long double slope(int i) const { return static_cast<long double>(n[i][0]) * d; }
  int slope_sign(int i) const { return sign_of(n[i][0]); }
  /// Grid-point bounding box of the closed tet, in chart coordinates.
  void bbox(Vec3i& lo, Vec3i& hi) const;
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

/// x-slope and bounding box of TetGeom<mpz_class> (the interface of TetGeom64).
inline long double slope_of(const TetGeom<mpz_class>& g, int i) {
  return static_cast<long double>(mpz_class(g.st.d * g.n[i][0]).get_d());
}
inline long double slope_of(const TetGeom64& g, int i) {
  return g.slope(i);
}
inline int slope_sign_of(const TetGeom<mpz_class>& g, int i) {
  return sgn(g.n[i][0]);
}
inline int slope_sign_of(const TetGeom64& g, int i) {
  return g.slope_sign(i);
}
void bbox_of(const TetGeom<mpz_class>& g, Vec3i& lo, Vec3i& hi);
inline void bbox_of(const TetGeom64& g, Vec3i& lo, Vec3i& hi) {
  g.bbox(lo, hi);
}

/// Both instantiations of one tet; `big` says which one is set.
struct AnyGeom {
  int tet = -1;
  bool big = false;
  TetGeom64 small;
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
/// else from the rationals; chooses TetGeom64 when the bound of kRasterBits holds.
void build_geom(const RasterInput& in, int t, AnyGeom& g);

/// trunc(a / b) as a double (rounding towards zero, as mpq_get_d), for 0 <= a <= b, b > 0.
double ratio_to_double(const Wide& a, const Wide& b);
double ratio_to_double(const mpz_class& a, const mpz_class& b);

}  // namespace hexquant::extract_detail
