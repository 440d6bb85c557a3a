// SPDX-License-Identifier: MIT
#include "core/predicates.h"

#include <atomic>
#include <cmath>

namespace hexquant {
namespace {

std::atomic<std::uint64_t> g_fallbacks{0};

// Filter bound. Inputs are rounded towards zero by mpq_get_d, so each converted coordinate x~
// satisfies |x - x~| <= 2^-52 |x~|. A difference entry d~ = fl(b~ - a~) then has absolute error at
// most rho * S with S = |a~| + |b~| and rho = 1.01 * 2^-51 (conversion of both operands plus the
// subtraction). Each of the six determinant terms is a product of three entries, so the data error
// is at most ((1 + rho)^3 - 1) Perm(S) <= 3.01 rho Perm(S), and evaluating det(D~) in double adds at
// most 8u Perm(S) (u = 2^-53). The total is below 2.3e-15 Perm(S); we use 4e-15 Perm(S), where
// Perm(S) is itself computed in double (its own rounding is absorbed by the margin).
constexpr double kFilterFactor = 4e-15;
// Below this magnitude products may underflow; the filter then abstains.
constexpr double kTiny = 1e-90;

int filtered_sign(const double a[3], const double b[3], const double c[3], const double d[3],
                  bool inputs_exact) {
  double m[3][3], s[3][3];
  for (int i = 0; i < 3; ++i) {
    m[0][i] = b[i] - a[i];
    m[1][i] = c[i] - a[i];
    m[2][i] = d[i] - a[i];
    s[0][i] = std::fabs(b[i]) + std::fabs(a[i]);
    s[1][i] = std::fabs(c[i]) + std::fabs(a[i]);
    s[2][i] = std::fabs(d[i]) + std::fabs(a[i]);
  }
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const double perm = s[0][0] * (s[1][1] * s[2][2] + s[1][2] * s[2][1]) +
                      s[0][1] * (s[1][0] * s[2][2] + s[1][2] * s[2][0]) +
                      s[0][2] * (s[1][0] * s[2][1] + s[1][1] * s[2][0]);
  if (!std::isfinite(det) || !std::isfinite(perm)) return 2;
  // Exact double inputs only carry the subtraction and evaluation errors (2^-53 per entry).
  const double bound = (inputs_exact ? 2.5e-15 : kFilterFactor) * perm;
  if (perm < kTiny) return 2;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return 2;
}

}  // namespace

Rational det3(const Vec3Q& u, const Vec3Q& v, const Vec3Q& w) {
  Rational r = u[0] * (v[1] * w[2] - v[2] * w[1]);
  r -= u[1] * (v[0] * w[2] - v[2] * w[0]);
  r += u[2] * (v[0] * w[1] - v[1] * w[0]);
  return r;
}

// Exact det(b - a, c - a, d - a) in integers: coordinate k of the four points is X_ik / L_k with
// L_k the lcm of their denominators (usually equal, or powers of two for double-born maps), so
// the difference matrix is Z / diag(L) with integer Z and the determinant is det(Z) / (L_0 L_1
// L_2), canonicalized once. Rational arithmetic would reduce every one of the ~25 intermediate
// fractions by a gcd; this costs 2-2.5x fewer instructions on the dataset's maps, same value.
Rational det3(const Vec3Q& a, const Vec3Q& b, const Vec3Q& c, const Vec3Q& d) {
  const Vec3Q* p[4] = {&a, &b, &c, &d};
  mpz_class z[3][3], lcm[3], x[4], factor;
  for (int k = 0; k < 3; ++k) {
    lcm[k] = a[k].get_den();
    for (int i = 1; i < 4; ++i) {
      const mpz_class& den = (*p[i])[k].get_den();
      if (den != lcm[k]) mpz_lcm(lcm[k].get_mpz_t(), lcm[k].get_mpz_t(), den.get_mpz_t());
    }
    for (int i = 0; i < 4; ++i) {
      const mpz_class& den = (*p[i])[k].get_den();
      if (den == lcm[k]) {
        x[i] = (*p[i])[k].get_num();
      } else {
        mpz_divexact(factor.get_mpz_t(), lcm[k].get_mpz_t(), den.get_mpz_t());
        x[i] = (*p[i])[k].get_num() * factor;
      }
    }
    for (int i = 0; i < 3; ++i) z[i][k] = x[i + 1] - x[0];
  }
  Rational r;
  r.get_num() = z[0][0] * (z[1][1] * z[2][2] - z[1][2] * z[2][1]) -
                z[0][1] * (z[1][0] * z[2][2] - z[1][2] * z[2][0]) +
                z[0][2] * (z[1][0] * z[2][1] - z[1][1] * z[2][0]);
  r.get_den() = lcm[0] * lcm[1] * lcm[2];
  r.canonicalize();
  return r;
}

Sign orient3d(const Vec3Q& a, const Vec3Q& b, const Vec3Q& c, const Vec3Q& d) {
  double pa[3], pb[3], pc[3], pd[3];
  for (int i = 0; i < 3; ++i) {
    pa[i] = a[i].get_d();
    pb[i] = b[i].get_d();
    pc[i] = c[i].get_d();
    pd[i] = d[i].get_d();
  }
  const int s = filtered_sign(pa, pb, pc, pd, false);
  if (s != 2) return static_cast<Sign>(s);
  g_fallbacks.fetch_add(1, std::memory_order_relaxed);
  return sign_of(det3(a, b, c, d));
}

Sign orient3d(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  const double pa[3] = {a[0], a[1], a[2]}, pb[3] = {b[0], b[1], b[2]};
  const double pc[3] = {c[0], c[1], c[2]}, pd[3] = {d[0], d[1], d[2]};
  const int s = filtered_sign(pa, pb, pc, pd, true);
  if (s != 2) return static_cast<Sign>(s);
  g_fallbacks.fetch_add(1, std::memory_order_relaxed);
  auto q = [](const Vec3d& p) { return Vec3Q(Rational(p[0]), Rational(p[1]), Rational(p[2])); };
  return sign_of(det3(q(a), q(b), q(c), q(d)));
}

std::uint64_t orient3d_exact_fallbacks() { return g_fallbacks.load(); }

}  // namespace hexquant
