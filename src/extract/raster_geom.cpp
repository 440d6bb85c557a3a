// SPDX-License-Identifier: MIT
// Exact per-tet geometry of the rasterizing extractor (see raster_geom.h).
#include "extract/raster_geom.h"

#include <tbb/parallel_for.h>

#include <bit>
#include <cfloat>
#include <cmath>

namespace hexquant::extract_detail {
namespace {

/// True if the canonical rational q is exactly a double (a dyadic with at most 53 significant
/// bits in the normal range); then mpq_get_d returns it unchanged.
bool exact_in_double(const Rational& q) {
  const mpz_srcptr num = q.get_num_mpz_t(), den = q.get_den_mpz_t();
  if (mpz_sgn(num) == 0) return true;
  const std::size_t den_bits = mpz_sizeinbase(den, 2);
  if (mpz_scan1(den, 0) != den_bits - 1) return false;  // not a power of two
  const std::size_t num_bits = mpz_sizeinbase(num, 2);
  if (num_bits - mpz_scan1(num, 0) > 53) return false;
  const long exponent = static_cast<long>(num_bits) - static_cast<long>(den_bits);
  return exponent > -1000 && exponent < 1000;
}

/// x = m * 2^e with m odd (or x = 0: m = 0, e = 0); exact for every finite double.
void decompose(double x, std::int64_t& m, int& e) {
  if (x == 0) {
    m = 0;
    e = 0;
    return;
  }
  int ex = 0;
  const double f = std::frexp(x, &ex);
  m = static_cast<std::int64_t>(std::ldexp(f, 53));
  e = ex - 53;
  const int tz = std::countr_zero(static_cast<std::uint64_t>(m < 0 ? -m : m));
  m >>= tz;
  e += tz;
}

int bits_of(const Int128& x) {
  const UInt128 u = x < 0 ? static_cast<UInt128>(-x) : static_cast<UInt128>(x);
  const auto hi = static_cast<std::uint64_t>(u >> 64), lo = static_cast<std::uint64_t>(u);
  return hi ? 128 - std::countl_zero(hi) : 64 - std::countl_zero(lo);
}

/// True if (max P - min P) + 4 D < 2^kRasterBits on every axis: it bounds D (extent + 2), with
/// extent = ceil(max u) - floor(min u), and every |P_i| (raster_geom.h).
template <class Int>
bool within_bound(const ScaledTet<Int>& st) {
  for (int c = 0; c < 3; ++c) {
    Int mn = st.p[0][c], mx = mn;
    for (int i = 1; i < 4; ++i) {
      if (st.p[i][c] < mn) mn = st.p[i][c];
      if (st.p[i][c] > mx) mx = st.p[i][c];
    }
    const Int span = Int(mx - mn + st.d * Int(4));
    if constexpr (std::is_same_v<Int, Int128>) {
      if (bits_of(span) >= kRasterBits) return false;
    } else {
      if (mpz_sizeinbase(span.get_mpz_t(), 2) >= kRasterBits) return false;
    }
  }
  return true;
}

/// The scaled tet from exact doubles, without GMP. False if a shift would not fit.
bool scaled_from_doubles(const ParamMesh& pm, int t, ScaledTet<Int128>& st) {
  std::int64_t m[4][3];
  int e[4][3];
  int k = 0;
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      decompose(pm.param_d(t, i)[c], m[i][c], e[i][c]);
      if (m[i][c] != 0) k = std::max(k, -e[i][c]);
    }
  }
  if (k > 60) return false;
  for (int c = 0; c < 3; ++c) {
    const double f = std::floor(pm.param_d(t, 0)[c]);
    if (!(std::fabs(f) < 4e15)) return false;
    st.offset[c] = static_cast<std::int64_t>(f);
  }
  st.d = Int128(1) << k;
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      const int sh = e[i][c] + k;  // >= 0 for m != 0
      if (m[i][c] != 0 && sh > 70) return false;
      const Int128 v = m[i][c] == 0 ? Int128(0) : Int128(m[i][c]) * (Int128(1) << sh);
      st.p[i][c] = v - st.d * Int128(st.offset[c]);
    }
  }
  return true;
}

ScaledTet<mpz_class> scaled_from_rationals(const ParamMesh& pm, int t) {
  ScaledTet<mpz_class> st;
  st.d = 1;
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c)
      mpz_lcm(st.d.get_mpz_t(), st.d.get_mpz_t(), pm.param(t, i)[c].get_den_mpz_t());
  mpz_class fl;
  for (int c = 0; c < 3; ++c) {
    const Rational& q = pm.param(t, 0)[c];
    mpz_fdiv_q(fl.get_mpz_t(), q.get_num_mpz_t(), q.get_den_mpz_t());
    st.offset[c] = mpz_sizeinbase(fl.get_mpz_t(), 2) < 60 ? fl.get_si() : 0;
  }
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      const Rational& q = pm.param(t, i)[c];
      st.p[i][c] = q.get_num() * (st.d / q.get_den()) - st.d * st.offset[c];
    }
  }
  return st;
}

}  // namespace

RasterInput::RasterInput(const ParamMesh& p) : pm(p), double_exact(p.mesh.n_tets(), 0) {
  tbb::parallel_for(tbb::blocked_range<int>(0, pm.mesh.n_tets(), 1024), [&](const auto& r) {
    for (int t = r.begin(); t < r.end(); ++t) {
      bool ok = true;
      for (int i = 0; i < 4 && ok; ++i)
        for (int c = 0; c < 3 && ok; ++c) ok = exact_in_double(pm.param(t, i)[c]);
      double_exact[t] = ok;
    }
  });
}

void finish_geom64(TetGeom64& g) {
  for (int i = 0; i < 4; ++i) {
    const auto& a = g.p[kTetFace[i][0]];
    const auto& b = g.p[kTetFace[i][1]];
    const auto& c = g.p[kTetFace[i][2]];
    const auto u = TetGeom64::minus(c, a), v = TetGeom64::minus(b, a);  // inward
    g.n[i] = {Int128(u[1]) * v[2] - Int128(u[2]) * v[1], Int128(u[2]) * v[0] - Int128(u[0]) * v[2],
              Int128(u[0]) * v[1] - Int128(u[1]) * v[0]};
  }
  g.det = wide_dot(g.n[0], TetGeom64::minus(g.p[0], g.p[kTetFace[0][0]]));
}

void build_geom(const RasterInput& in, int t, AnyGeom& g) {
  g.tet = t;
  ScaledTet<Int128> s128;
  if (in.double_exact[t] && scaled_from_doubles(in.pm, t, s128) && within_bound(s128)) {
    g.big = false;
    g.small.d = static_cast<std::int64_t>(s128.d);
    g.small.offset = s128.offset;
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) g.small.p[i][c] = static_cast<std::int64_t>(s128.p[i][c]);
    finish_geom64(g.small);
    return;
  }
  ScaledTet<mpz_class> st = scaled_from_rationals(in.pm, t);
  if (within_bound(st)) {
    g.big = false;
    g.small.d = st.d.get_si();
    g.small.offset = st.offset;
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) g.small.p[i][c] = st.p[i][c].get_si();
    finish_geom64(g.small);
    return;
  }
  g.big = true;
  g.large.st = std::move(st);
  finish_geom(g.large);
}

double ratio_to_double(const mpz_class& a, const mpz_class& b) {
  mpq_class q(a, b);
  q.canonicalize();
  return q.get_d();
}

mpz_class to_mpz(const Wide& w) {
  mpz_class r = to_mpz(w.hi);
  r <<= 64;
  return r + to_mpz(Int128(w.lo));
}

void bbox_of(const TetGeom<mpz_class>& g, Vec3i& lo, Vec3i& hi) {
  for (int c = 0; c < 3; ++c) {
    mpz_class mn = g.st.p[0][c], mx = mn;
    for (int i = 1; i < 4; ++i) {
      if (g.st.p[i][c] < mn) mn = g.st.p[i][c];
      if (g.st.p[i][c] > mx) mx = g.st.p[i][c];
    }
    lo[c] = to_int64(mpz_class(-floor_div(mpz_class(-mn), g.st.d))) + g.st.offset[c];
    hi[c] = to_int64(floor_div(mx, g.st.d)) + g.st.offset[c];
  }
}

void TetGeom64::bbox(Vec3i& lo, Vec3i& hi) const {
  auto fdiv = [](std::int64_t a, std::int64_t b) {  // floor(a / b), b > 0
    std::int64_t q = a / b;
    if (a % b != 0 && a < 0) --q;
    return q;
  };
  for (int c = 0; c < 3; ++c) {
    std::int64_t mn = p[0][c], mx = mn;
    for (int i = 1; i < 4; ++i) {
      mn = std::min(mn, p[i][c]);
      mx = std::max(mx, p[i][c]);
    }
    lo[c] = -fdiv(-mn, d) + offset[c];
    hi[c] = fdiv(mx, d) + offset[c];
  }
}

double ratio_to_double(const Wide& a, const Wide& b) {
  if (sign_of(a) == 0) return 0;
  if (a.hi == b.hi && a.lo == b.lo) return 1;
  static_assert(LDBL_MANT_DIG == 64, "the fast exact quotient needs x87 extended precision");
  // a, b to 64 bits (hi rounded, lo added: two roundings, no cancellation as a, b >= 0) and the
  // quotient rounded: r = (a / b)(1 + d), |d| < 5.01 * 2^-64, so r is within 5 units of the last
  // of its 64 bits. Truncating to 53 bits is then exact unless the 11 discarded bits are within
  // 32 units of a multiple of 2^11 (decided exactly with GMP below).
  const long double r = approx(a) / approx(b);
  int e = 0;
  const long double f = std::frexp(r, &e);
  const auto mant = static_cast<std::uint64_t>(f * 18446744073709551616.0L);  // f 2^64
  const std::uint64_t low = mant & 2047u;
  if (low >= 32 && low <= 2047 - 32) return std::ldexp(static_cast<double>(mant >> 11), e - 53);
  return ratio_to_double(to_mpz(a), to_mpz(b));
}

}  // namespace hexquant::extract_detail
