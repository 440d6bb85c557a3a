// SPDX-License-Identifier: MIT
// Scaled Jacobian and volume against independent formulations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "extract/extract.h"

namespace hexquant {
namespace {

using Hex = std::array<Vec3d, 8>;

Hex unit_hex() {
  // VTK order: (000, 100, 110, 010, 001, 101, 111, 011).
  return {Vec3d{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
}

// Verdict's hand-written table: corner i and its three neighbours (right-handed in VTK order).
constexpr int kTriples[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};

double table_sj(const Hex& x) {
  double sj = 2;
  for (const auto& t : kTriples) {
    const Vec3d a = x[t[1]] - x[t[0]], b = x[t[2]] - x[t[0]], c = x[t[3]] - x[t[0]];
    sj = std::min(sj, det3(a, b, c) / (norm(a) * norm(b) * norm(c)));
  }
  return sj;
}

double table_centre(const Hex& x) {
  const Vec3d x1 = (x[1] - x[0]) + (x[2] - x[3]) + (x[5] - x[4]) + (x[6] - x[7]);
  const Vec3d x2 = (x[3] - x[0]) + (x[2] - x[1]) + (x[7] - x[4]) + (x[6] - x[5]);
  const Vec3d x3 = (x[4] - x[0]) + (x[5] - x[1]) + (x[6] - x[2]) + (x[7] - x[3]);
  return det3(x1, x2, x3) / (norm(x1) * norm(x2) * norm(x3));
}

Hex random_hex(std::mt19937& rng, double noise) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-noise, noise);
  // A random affine frame (possibly left-handed) plus per-corner noise.
  Vec3d a{g(rng), g(rng), g(rng)}, b{g(rng), g(rng), g(rng)}, c{g(rng), g(rng), g(rng)};
  Hex x;
  const Hex h = unit_hex();
  for (int i = 0; i < 8; ++i) {
    x[i] = h[i][0] * a + h[i][1] * b + h[i][2] * c;
    for (int j = 0; j < 3; ++j) x[i][j] += u(rng);
  }
  return x;
}

TEST(Quality, UnitAndScaledBoxes) {
  EXPECT_DOUBLE_EQ(scaled_jacobian(unit_hex()), 1.0);
  EXPECT_DOUBLE_EQ(scaled_jacobian_with_centre(unit_hex()), 1.0);
  Hex box = unit_hex();
  for (auto& p : box) p = Vec3d{3 * p[0], 0.5 * p[1], 7 * p[2]} + Vec3d{1, 2, 3};
  EXPECT_DOUBLE_EQ(scaled_jacobian(box), 1.0);
  EXPECT_NEAR(hex_volume(box), 3 * 0.5 * 7, 1e-12);
  // Mirrored ordering (swap the two faces) inverts every corner.
  Hex mirrored;
  for (int i = 0; i < 4; ++i) {
    mirrored[i] = box[i + 4];
    mirrored[i + 4] = box[i];
  }
  EXPECT_DOUBLE_EQ(scaled_jacobian(mirrored), -1.0);
  EXPECT_NEAR(hex_volume(mirrored), -3 * 0.5 * 7, 1e-12);
}

TEST(Quality, MatchesIndependentTripleTable) {
  std::mt19937 rng(42);
  int negative = 0;
  for (int k = 0; k < 2000; ++k) {
    const Hex x = random_hex(rng, k % 2 ? 0.1 : 0.8);
    const double ours = scaled_jacobian(x), ref = table_sj(x);
    EXPECT_NEAR(ours, ref, 1e-12) << "hex " << k;
    EXPECT_NEAR(scaled_jacobian_with_centre(x), std::min(ref, table_centre(x)), 1e-12);
    EXPECT_LE(scaled_jacobian_with_centre(x), ours);
    negative += ours < 0;
  }
  EXPECT_GT(negative, 100);  // the sample exercises inverted corners too
}

TEST(Quality, SheetedHexVolumeIsExact) {
  // A trilinear hex with a twisted top: the volume by an independent fine midpoint sum.
  Hex x = unit_hex();
  x[6] = {1.3, 1.2, 1.4};
  x[4] = {-0.1, 0.1, 0.9};
  const double v = hex_volume(x);
  const int n = 64;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double s = (i + 0.5) / n, t = (j + 0.5) / n, u = (k + 0.5) / n;
        // Finite-difference Jacobian of the trilinear map.
        auto f = [&](double a, double b, double c) {
          const double w[8] = {(1 - a) * (1 - b) * (1 - c), a * (1 - b) * (1 - c), a * b * (1 - c),
                               (1 - a) * b * (1 - c),       (1 - a) * (1 - b) * c, a * (1 - b) * c,
                               a * b * c,                   (1 - a) * b * c};
          Vec3d p{0, 0, 0};
          for (int q = 0; q < 8; ++q) p += w[q] * x[q];
          return p;
        };
        const double h = 1e-5;
        const Vec3d ds = (1 / (2 * h)) * (f(s + h, t, u) - f(s - h, t, u));
        const Vec3d dt = (1 / (2 * h)) * (f(s, t + h, u) - f(s, t - h, u));
        const Vec3d du = (1 / (2 * h)) * (f(s, t, u + h) - f(s, t, u - h));
        sum += det3(ds, dt, du);
      }
  EXPECT_NEAR(v, sum / (n * n * n), 1e-4);
}

TEST(Quality, ZeroLengthEdgeIsWorst) {
  Hex x = unit_hex();
  x[1] = x[0];
  EXPECT_DOUBLE_EQ(scaled_jacobian(x), -1.0);
}

TEST(Quality, StatsAndHistogram) {
  HexMesh m;
  const Hex u = unit_hex();
  for (const auto& p : u) m.vertices.push_back(p);
  for (const auto& p : u) m.vertices.push_back(Vec3d{p[0] + 1, p[1], p[2] * (1 + p[0])});
  m.hexes.push_back({0, 1, 2, 3, 4, 5, 6, 7});
  m.hexes.push_back({8, 9, 10, 11, 12, 13, 14, 15});
  const QualityStats q = hex_quality(m);
  const double sj2 = scaled_jacobian(hex_corners(m, 1));
  ASSERT_LT(sj2, 1.0);
  EXPECT_DOUBLE_EQ(q.min_sj, sj2);
  EXPECT_DOUBLE_EQ(q.mean_sj, 0.5 * (1 + sj2));
  int total = 0;
  for (int c : q.histogram) total += c;
  EXPECT_EQ(total, 2);
  EXPECT_EQ(q.histogram[9], sj2 >= 0.8 ? 2 : 1);
  EXPECT_EQ(q.negative, 0);
}

}  // namespace
}  // namespace hexquant
