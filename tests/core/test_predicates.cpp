// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>

#include "core/predicates.h"

namespace hexquant {
namespace {

Vec3Q q(long a, long b, long c) {
  return {Rational(a), Rational(b), Rational(c)};
}

TEST(Predicates, ConventionOnTheUnitTet) {
  // minimal.hexex's first tet (0,0,0),(1,0,0),(0,1,0),(0,0,1) is positive.
  EXPECT_EQ(orient3d(q(0, 0, 0), q(1, 0, 0), q(0, 1, 0), q(0, 0, 1)), Sign::Positive);
  EXPECT_EQ(orient3d(q(0, 0, 0), q(0, 1, 0), q(1, 0, 0), q(0, 0, 1)), Sign::Negative);
  EXPECT_EQ(orient3d(q(0, 0, 0), q(1, 0, 0), q(2, 0, 0), q(0, 0, 1)), Sign::Zero);
  EXPECT_EQ(det3(q(0, 0, 0), q(2, 0, 0), q(0, 3, 0), q(0, 0, 1)), Rational(6));
}

// Differential test against pure rational evaluation: random, nearly degenerate (perturbed by
// 2^-45 relative) and exactly degenerate inputs.
TEST(Predicates, FilterAgreesWithExactEvaluation) {
  const unsigned seed = 12345;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-10, 10);
  int zeros = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Vec3d p[4];
    for (auto& v : p) v = {u(rng), u(rng), u(rng)};
    if (trial % 3 == 1) {  // d close to the plane of a, b, c
      const double s = u(rng) / 10, t = u(rng) / 10;
      for (int k = 0; k < 3; ++k)
        p[3][k] = p[0][k] + s * (p[1][k] - p[0][k]) + t * (p[2][k] - p[0][k]);
      p[3][trial % 3] *= 1 + std::ldexp(1.0, -45);
    }
    if (trial % 3 == 2) {  // exactly coplanar on a grid of dyadics
      for (auto& v : p)
        for (int k = 0; k < 3; ++k) v[k] = std::round(v[k] * 8) / 8;
      p[3] = {p[0][0] + p[1][0] - p[2][0], p[0][1] + p[1][1] - p[2][1],
              p[0][2] + p[1][2] - p[2][2]};
    }
    Vec3Q e[4];
    for (int i = 0; i < 4; ++i) e[i] = {Rational(p[i][0]), Rational(p[i][1]), Rational(p[i][2])};
    const Sign exact = sign_of(det3(e[0], e[1], e[2], e[3]));
    zeros += exact == Sign::Zero;
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), exact) << "seed " << seed << " trial " << trial;
    ASSERT_EQ(orient3d(e[0], e[1], e[2], e[3]), exact) << "seed " << seed << " trial " << trial;
  }
  EXPECT_GT(zeros, 1000);  // the degenerate family really exercised the exact path
}

TEST(Predicates, RationalInputsBeyondDoublePrecision) {
  // d differs from a coplanar point by 1/10^40: invisible in doubles, decided exactly.
  const Rational tiny(mpz_class(1), mpz_class("10000000000000000000000000000000000000000"));
  const Vec3Q a = q(0, 0, 0), b = q(1, 0, 0), c = q(0, 1, 0);
  Vec3Q d(Rational(1, 3), Rational(1, 3), tiny);
  EXPECT_EQ(orient3d(a, b, c, d), Sign::Positive);
  d[2] = -tiny;
  EXPECT_EQ(orient3d(a, b, c, d), Sign::Negative);
  d[2] = 0;
  EXPECT_EQ(orient3d(a, b, c, d), Sign::Zero);
}

// The integer evaluation of det3(a, b, c, d) (per-axis common denominators) against rational
// arithmetic on the differences, det3(b - a, c - a, d - a): equal denominators, powers of two,
// large coprime denominators, integers, zeros and negative values, and exactly degenerate tets.
TEST(Predicates, Det3OfPointsEqualsRationalDeterminantOfDifferences) {
  const unsigned seed = 4242;
  std::mt19937_64 rng(seed);
  const mpz_class big("340282366920938463463374607431768211507");  // an odd 129-bit number
  auto coordinate = [&](int kind) {
    const long n = static_cast<long>(rng() % 2001) - 1000;
    switch (kind) {
      case 0:
        return Rational(n);
      case 1:
        return Rational(n, 7);
      case 2:
        return Rational(mpz_class(n), mpz_class(1) << static_cast<unsigned>(rng() % 60));
      case 3:
        return Rational(mpz_class(n) * big + 1, big + static_cast<long>(rng() % 1000));
      default:
        return Rational(n, static_cast<long>(rng() % 97) + 1);
    }
  };
  int zeros = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    Vec3Q p[4];
    for (auto& v : p)
      for (int k = 0; k < 3; ++k) {
        Rational x = coordinate(static_cast<int>(rng() % 5));
        x.canonicalize();
        v[k] = x;
      }
    if (trial % 4 == 3)  // exactly in the plane of p0, p1, p2
      for (int k = 0; k < 3; ++k)
        p[3][k] = p[0][k] + (p[1][k] - p[0][k]) / 3 + (p[2][k] - p[0][k]) * Rational(5, 2);
    const Rational fast = det3(p[0], p[1], p[2], p[3]);
    const Rational reference = det3(p[1] - p[0], p[2] - p[0], p[3] - p[0]);
    ASSERT_EQ(fast, reference) << "seed " << seed << " trial " << trial;
    ASSERT_EQ(mpz_class(gcd(fast.get_num(), fast.get_den())), 1)
        << "not canonical, trial " << trial;
    zeros += sgn(fast) == 0;
  }
  EXPECT_GE(zeros, 1000);
}

}  // namespace
}  // namespace hexquant
