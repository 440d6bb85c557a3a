// SPDX-License-Identifier: MIT
// Internal to the extract stage: exact predicates between one tet's parametric image and integer
// unit cubes. The tet's chart is scaled to integers (P_i = D u_i with D the lcm of all
// denominators), so every predicate is an integer polynomial of degree <= 3 in the coordinates.
// Two instantiations: a 128-bit path, exact when all scaled coordinates and D are below 2^38
// (bounds in the comments below), and a GMP integer path for everything else.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <span>

#include "core/rational.h"

namespace hexquant::extract_detail {

__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

/// Scaled coordinates below this bound use Int128. Differences of points or box corners are then
/// below 2^40, cross products of two differences below 2^81, and the dot product of such a
/// normal with a difference below 3 * 2^121 < 2^127: no intermediate overflows.
inline constexpr std::int64_t kSmallBound = std::int64_t{1} << 38;

template <class Int>
using IVec = std::array<Int, 3>;

inline int sign_of(const Int128& x) { return (x > 0) - (x < 0); }
inline int sign_of(const mpz_class& x) { return sgn(x); }
mpz_class to_mpz(Int128 x);
inline mpz_class to_mpz(const mpz_class& x) { return x; }

/// floor(a / b) for b > 0.
inline Int128 floor_div(const Int128& a, const Int128& b) {
  Int128 q = a / b;
  if ((a % b != 0) && (a < 0)) --q;
  return q;
}
inline mpz_class floor_div(const mpz_class& a, const mpz_class& b) {
  mpz_class q;
  mpz_fdiv_q(q.get_mpz_t(), a.get_mpz_t(), b.get_mpz_t());
  return q;
}
inline std::int64_t to_int64(const Int128& x) { return static_cast<std::int64_t>(x); }
inline std::int64_t to_int64(const mpz_class& x) { return x.get_si(); }
inline bool fits_int64(const Int128& x) {
  return x >= INT64_MIN / 4 && x <= INT64_MAX / 4;
}
inline bool fits_int64(const mpz_class& x) {
  return mpz_sizeinbase(x.get_mpz_t(), 2) < 61;
}

template <class Int>
IVec<Int> sub(const IVec<Int>& a, const IVec<Int>& b) {
  return {Int(a[0] - b[0]), Int(a[1] - b[1]), Int(a[2] - b[2])};
}
template <class Int>
IVec<Int> cross(const IVec<Int>& a, const IVec<Int>& b) {
  return {Int(a[1] * b[2] - a[2] * b[1]), Int(a[2] * b[0] - a[0] * b[2]),
          Int(a[0] * b[1] - a[1] * b[0])};
}
template <class Int>
Int dot(const IVec<Int>& a, const IVec<Int>& b) {
  Int r = a[0] * b[0];
  r += a[1] * b[1];
  r += a[2] * b[2];
  return r;
}
template <class Int>
bool is_zero(const IVec<Int>& a) {
  return sign_of(a[0]) == 0 && sign_of(a[1]) == 0 && sign_of(a[2]) == 0;
}

/// One tet's chart in scaled integer coordinates: p[i] = d * u_i, d > 0.
template <class Int>
struct ScaledTet {
  std::array<IVec<Int>, 4> p;
  Int d;
  IVec<Int> grid(const Vec3i& c) const {
    return {Int(d * Int(c[0])), Int(d * Int(c[1])), Int(d * Int(c[2]))};
  }
};

/// How a point set and a unit cube are compared: Open = relative interior of the point set's
/// convex hull against the open cube; Closed = closed hull against the closed cube.
enum class Contact { Open, Closed };

/// Separating-axis test of conv(pts) (1 to 4 points) against the unit cube [k, k+1]^3 scaled by
/// d. The candidate axes are the coordinate axes, the normals of all point triples and the cross
/// products of all point differences with the coordinate axes: the facet normals of the
/// Minkowski difference, so the test is complete. Open contact: disjoint iff some axis separates
/// weakly (the projections of an open set are open intervals, or a point along a flat set's
/// normal); Closed: iff some axis separates strictly.
template <class Int>
bool meets_cube(std::span<const IVec<Int>> pts, const Int& d, const Vec3i& k, Contact contact) {
  const int n = static_cast<int>(pts.size());
  const IVec<Int> lo{Int(d * Int(k[0])), Int(d * Int(k[1])), Int(d * Int(k[2]))};
  auto separated = [&](const Int& pmin, const Int& pmax, const Int& blo, const Int& bhi) {
    return contact == Contact::Open ? (pmax <= blo || pmin >= bhi) : (pmax < blo || pmin > bhi);
  };
  auto separates = [&](const IVec<Int>& m) {
    if (is_zero(m)) return false;
    Int pmin = dot(m, pts[0]), pmax = pmin;
    for (int i = 1; i < n; ++i) {
      const Int v = dot(m, pts[i]);
      if (v < pmin) pmin = v;
      if (v > pmax) pmax = v;
    }
    Int blo = dot(m, lo), bhi = blo;
    for (int j = 0; j < 3; ++j) {
      if (sign_of(m[j]) < 0) {
        blo += m[j] * d;
      } else {
        bhi += m[j] * d;
      }
    }
    return separated(pmin, pmax, blo, bhi);
  };
  for (int j = 0; j < 3; ++j) {
    Int pmin = pts[0][j], pmax = pmin;
    for (int i = 1; i < n; ++i) {
      if (pts[i][j] < pmin) pmin = pts[i][j];
      if (pts[i][j] > pmax) pmax = pts[i][j];
    }
    if (separated(pmin, pmax, lo[j], Int(lo[j] + d))) return false;
  }
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const IVec<Int> e = sub(pts[b], pts[a]);
      const Int zero(0);
      if (separates(IVec<Int>{zero, e[2], Int(-e[1])})) return false;  // e x e_u
      if (separates(IVec<Int>{Int(-e[2]), zero, e[0]})) return false;  // e x e_v
      if (separates(IVec<Int>{e[1], Int(-e[0]), zero})) return false;  // e x e_w
      for (int c = b + 1; c < n; ++c) {
        if (separates(cross(e, sub(pts[c], pts[a])))) return false;
      }
    }
  }
  return true;
}

/// Affine functions f_i(x) = n_i . (x - a_i) of a tet, one per local face i (opposite vertex i,
/// kTetFace orientation), with f_i(p_i) = det(p1 - p0, p2 - p0, p3 - p0) and sum_i f_i = det:
/// f_i(x) / det is the barycentric coordinate of x for vertex i.
template <class Int>
struct TetPlanes {
  std::array<IVec<Int>, 4> n, a;
  Int det;
  Int eval(int i, const IVec<Int>& x) const { return dot(n[i], sub(x, a[i])); }
};

}  // namespace hexquant::extract_detail
