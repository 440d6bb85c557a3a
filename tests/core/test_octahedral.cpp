// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/octahedral.h"

namespace hexquant {
namespace {

// Matrix of a rotation, built from its action on the unit axes.
std::array<std::array<int, 3>, 3> matrix(Rotation r) {
  std::array<std::array<int, 3>, 3> m{};
  for (int j = 0; j < 3; ++j) {
    Vec3i e(0, 0, 0);
    e[j] = 1;
    const Vec3i c = r.apply(e);
    for (int i = 0; i < 3; ++i) m[i][j] = static_cast<int>(c[i]);
  }
  return m;
}

int det(const std::array<std::array<int, 3>, 3>& m) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

TEST(Octahedral, TwentyFourDistinctProperRotations) {
  std::set<std::array<std::array<int, 3>, 3>> seen;
  for (int i = 0; i < Rotation::kCount; ++i) {
    const auto m = matrix(Rotation::from_index(i));
    EXPECT_EQ(det(m), 1);
    for (int r = 0; r < 3; ++r) {  // signed permutation: one non-zero per row
      int nz = 0;
      for (int c = 0; c < 3; ++c) nz += m[r][c] != 0;
      EXPECT_EQ(nz, 1);
    }
    seen.insert(m);
  }
  EXPECT_EQ(seen.size(), 24u);
  EXPECT_TRUE(Rotation::from_index(0).is_identity());
  EXPECT_EQ(matrix(Rotation::identity())[1][1], 1);
}

TEST(Octahedral, ClosedUnderCompositionAndInverse) {
  for (int a = 0; a < 24; ++a) {
    const Rotation ra = Rotation::from_index(a);
    EXPECT_TRUE((ra * ra.inverse()).is_identity());
    EXPECT_TRUE((ra.inverse() * ra).is_identity());
    for (int b = 0; b < 24; ++b) {
      const Rotation rb = Rotation::from_index(b);
      // Composition agrees with matrix multiplication.
      const auto ma = matrix(ra), mb = matrix(rb), mab = matrix(ra * rb);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          int s = 0;
          for (int k = 0; k < 3; ++k) s += ma[i][k] * mb[k][j];
          EXPECT_EQ(mab[i][j], s);
        }
      for (int c = 0; c < 24; ++c) {
        const Rotation rc = Rotation::from_index(c);
        EXPECT_EQ((ra * rb) * rc, ra * (rb * rc));
      }
    }
  }
}

TEST(Octahedral, ElementOrdersAndAxes) {
  int count[5] = {0, 0, 0, 0, 0};
  int coordinate = 0;
  for (int i = 0; i < 24; ++i) {
    const Rotation r = Rotation::from_index(i);
    count[r.order()]++;
    if (r.coordinate_axis() >= 0) {
      ++coordinate;
      Vec3i e(0, 0, 0);
      e[r.coordinate_axis()] = 5;
      EXPECT_EQ(r.apply(e), e);
    }
  }
  // 1 identity, 9 quarter/three-quarter... : 6 quarter turns (order 4), 3 + 6 half turns (order 2),
  // 8 third turns (order 3).
  EXPECT_EQ(count[1], 1);
  EXPECT_EQ(count[4], 6);
  EXPECT_EQ(count[2], 9);
  EXPECT_EQ(count[3], 8);
  EXPECT_EQ(coordinate, 9);  // 6 quarter turns + 3 coordinate half turns
}

TEST(Octahedral, ImageOfAxis) {
  for (int i = 0; i < 24; ++i) {
    const Rotation r = Rotation::from_index(i);
    for (int j = 0; j < 3; ++j) {
      int s = 0;
      const int slot = r.image_of_axis(j, s);
      Vec3i e(0, 0, 0);
      e[j] = 1;
      Vec3i expect(0, 0, 0);
      expect[slot] = s;
      EXPECT_EQ(r.apply(e), expect);
    }
  }
}

Vec3Q random_vec(std::mt19937& rng) {
  std::uniform_int_distribution<int> num(-50, 50), den(1, 9);
  Vec3Q v;
  for (int k = 0; k < 3; ++k) {
    v[k] = Rational(num(rng), den(rng));
    v[k].canonicalize();  // mpq_class(p, q) does not reduce; exact equality needs canonical form
  }
  return v;
}

TEST(Transition, ThenAndInverseLaws) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> rot(0, 23);
  for (int trial = 0; trial < 200; ++trial) {
    const Transition a{Rotation::from_index(rot(rng)), random_vec(rng)};
    const Transition b{Rotation::from_index(rot(rng)), random_vec(rng)};
    const Vec3Q x = random_vec(rng);
    EXPECT_EQ(a.then(b).apply(x), b.apply(a.apply(x)));
    EXPECT_EQ(a.inverse().apply(a.apply(x)), x);
    EXPECT_TRUE(a.then(a.inverse()).is_identity());
    EXPECT_EQ(a.then(b).inverse(), b.inverse().then(a.inverse()));
    EXPECT_EQ(a.apply_vector(x), a.rotation.apply(x));
  }
}

}  // namespace
}  // namespace hexquant
