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

/// A tet uses Int128 when its scaled coordinates are below 2^kSmallCoordBits and its scale d
/// below 2^kSmallScaleBits. Every grid point or cube corner the extraction evaluates lies within
/// two units of the tet's bounding box, so its scaled coordinates are below 2^37 + 2^37 = 2^38;
/// differences are below 2^39, cross products of two differences below 2^79, d times such an
/// axis below 2^115, and every dot product of three such terms (or of an axis with a grid point)
/// below 3 * 2^119 < 2^127: no intermediate overflows.
inline constexpr int kSmallCoordBits = 37;
inline constexpr int kSmallScaleBits = 36;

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

/// One tet's chart, shifted by an integer offset (a grid translation, so cubes stay cubes and
/// magnitudes depend only on the tet's size) and scaled to integers: p[i] = d * (u_i - offset),
/// d > 0. Grid coordinates passed to the predicates are local (chart coordinate - offset).
template <class Int>
struct ScaledTet {
  std::array<IVec<Int>, 4> p;
  Int d;
  Vec3i offset{0, 0, 0};
  IVec<Int> grid(const Vec3i& c) const {
    return {Int(d * Int(c[0])), Int(d * Int(c[1])), Int(d * Int(c[2]))};
  }
};

/// How a point set and a unit cube are compared: Open = relative interior of the point set's
/// convex hull against the open cube; Closed = closed hull against the closed cube.
enum class Contact { Open, Closed };

/// Separating-axis test of conv(pts) (1 to 4 points) against unit cubes [k, k+1]^3 of the chart
/// scaled by d. The candidate axes are the coordinate axes, the normals of all point triples and
/// the cross products of all point differences with the coordinate axes: the facet normals of
/// the Minkowski difference, so the test is complete. Open contact: disjoint iff some axis
/// separates weakly (projections of the open sets are open intervals, or a point along a flat
/// set's normal); Closed: iff some axis separates strictly. The hull's projections are computed
/// once, so testing one more cube costs one dot product per axis.
template <class Int>
class CubeSat {
 public:
  CubeSat(std::span<const IVec<Int>> pts, const Int& d) : d_(d) {
    const int n = static_cast<int>(pts.size());
    for (int j = 0; j < 3; ++j) {
      cmin_[j] = pts[0][j];
      cmax_[j] = pts[0][j];
      for (int i = 1; i < n; ++i) {
        if (pts[i][j] < cmin_[j]) cmin_[j] = pts[i][j];
        if (pts[i][j] > cmax_[j]) cmax_[j] = pts[i][j];
      }
    }
    const Int zero(0);
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        const IVec<Int> e = sub(pts[b], pts[a]);
        add(pts, IVec<Int>{zero, e[2], Int(-e[1])});  // e x e_u
        add(pts, IVec<Int>{Int(-e[2]), zero, e[0]});  // e x e_v
        add(pts, IVec<Int>{e[1], Int(-e[0]), zero});  // e x e_w
        for (int c = b + 1; c < n; ++c) add(pts, cross(e, sub(pts[c], pts[a])));
      }
    }
  }

  bool meets(const Vec3i& k, Contact contact) const {
    auto separated = [&](const Int& pmin, const Int& pmax, const Int& blo, const Int& bhi) {
      return contact == Contact::Open ? (pmax <= blo || pmin >= bhi)
                                      : (pmax < blo || pmin > bhi);
    };
    for (int j = 0; j < 3; ++j) {
      const Int lo = d_ * k[j];
      if (separated(cmin_[j], cmax_[j], lo, Int(lo + d_))) return false;
    }
    Int mk;
    for (int i = 0; i < n_axes_; ++i) {
      const Axis& ax = axes_[i];
      mk = ax.md[0] * k[0];
      mk += ax.md[1] * k[1];
      mk += ax.md[2] * k[2];
      if (separated(ax.pmin, ax.pmax, Int(mk + ax.lo_off), Int(mk + ax.hi_off))) return false;
    }
    return true;
  }

 private:
  struct Axis {
    IVec<Int> md;        // d * m
    Int lo_off, hi_off;  // box projection on m: [md . k + lo_off, md . k + hi_off]
    Int pmin, pmax;      // hull projection on m
  };
  void add(std::span<const IVec<Int>> pts, const IVec<Int>& m) {
    if (is_zero(m)) return;
    Axis& ax = axes_[n_axes_++];
    ax.pmin = dot(m, pts[0]);
    ax.pmax = ax.pmin;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const Int v = dot(m, pts[i]);
      if (v < ax.pmin) ax.pmin = v;
      if (v > ax.pmax) ax.pmax = v;
    }
    ax.lo_off = 0;
    ax.hi_off = 0;
    for (int j = 0; j < 3; ++j) {
      ax.md[j] = d_ * m[j];
      if (sign_of(m[j]) < 0) {
        ax.lo_off += ax.md[j];
      } else {
        ax.hi_off += ax.md[j];
      }
    }
  }
  Int d_;
  IVec<Int> cmin_, cmax_;
  std::array<Axis, 22> axes_;  // at most 6 edges x 3 + 4 triples
  int n_axes_ = 0;
};

template <class Int>
bool meets_cube(std::span<const IVec<Int>> pts, const Int& d, const Vec3i& k, Contact contact) {
  return CubeSat<Int>(pts, d).meets(k, contact);
}

/// Affine functions f_i(x) = n_i . (x - a_i) of a tet, one per local face i (opposite vertex i,
/// kTetFace orientation), with f_i(p_i) = det(p1 - p0, p2 - p0, p3 - p0) and sum_i f_i = det:
/// f_i(x) / det is the barycentric coordinate of x for vertex i.
/// For grid points, f_i(d c) = nd_i . c - o_i with nd_i = d n_i and o_i = n_i . a_i.
template <class Int>
struct TetPlanes {
  std::array<IVec<Int>, 4> n, a, nd;
  std::array<Int, 4> o;
  Int det;
  Int eval(int i, const IVec<Int>& x) const { return dot(n[i], sub(x, a[i])); }
  void eval_grid(const Vec3i& c, std::array<Int, 4>& f) const {
    for (int i = 0; i < 4; ++i) {
      f[i] = nd[i][0] * c[0];
      f[i] += nd[i][1] * c[1];
      f[i] += nd[i][2] * c[2];
      f[i] -= o[i];
    }
  }
};

}  // namespace hexquant::extract_detail
