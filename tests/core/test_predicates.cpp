// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>

#include "core/predicates.h"

namespace hexquant {
namespace {

Vec3Q q(long a, long b, long c) { return {Rational(a), Rational(b), Rational(c)}; }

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
      for (int k = 0; k < 3; ++k) p[3][k] = p[0][k] + s * (p[1][k] - p[0][k]) + t * (p[2][k] - p[0][k]);
      p[3][trial % 3] *= 1 + std::ldexp(1.0, -45);
    }
    if (trial % 3 == 2) {  // exactly coplanar on a grid of dyadics
      for (auto& v : p)
        for (int k = 0; k < 3; ++k) v[k] = std::round(v[k] * 8) / 8;
      p[3] = {p[0][0] + p[1][0] - p[2][0], p[0][1] + p[1][1] - p[2][1], p[0][2] + p[1][2] - p[2][2]};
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

}  // namespace
}  // namespace hexquant
