// SPDX-License-Identifier: MIT
// Exact validity of trilinear hexes (hexopt.md §2.3) against independent evaluations.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "core/predicates.h"
#include "extract/distance.h"
#include "optimize/optimize.h"

namespace hexquant {
namespace {

using Hex = std::array<Vec3d, 8>;

Hex unit_hex() {
  return {Vec3d{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
          {0, 0, 1},      {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
}

// Direct evaluation of det dX at (u, v, w) from the trilinear map's partial derivatives,
// written independently of the library (VTK order, corner c at cube position kPos[c]).
constexpr int kPos[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
double direct_det(const Hex& x, double u, double v, double w) {
  double d[3][3] = {};
  for (int c = 0; c < 8; ++c) {
    const double bu = kPos[c][0] ? u : 1 - u, bv = kPos[c][1] ? v : 1 - v,
                 bw = kPos[c][2] ? w : 1 - w;
    const double su = kPos[c][0] ? 1 : -1, sv = kPos[c][1] ? 1 : -1, sw = kPos[c][2] ? 1 : -1;
    for (int k = 0; k < 3; ++k) {
      d[0][k] += su * bv * bw * x[c][k];
      d[1][k] += sv * bu * bw * x[c][k];
      d[2][k] += sw * bu * bv * x[c][k];
    }
  }
  return d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
         d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
         d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
}

double bernstein_eval(const std::array<double, 27>& b, double u, double v, double w) {
  auto B = [](int i, double t) {
    return i == 0 ? (1 - t) * (1 - t) : (i == 1 ? 2 * t * (1 - t) : t * t);
  };
  double s = 0;
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q)
      for (int r = 0; r < 3; ++r) s += b[9 * p + 3 * q + r] * B(p, u) * B(q, v) * B(r, w);
  return s;
}

Hex random_hex(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> g(0, sigma);
  Hex x = unit_hex();
  for (auto& p : x)
    for (int k = 0; k < 3; ++k) p[k] += g(rng);
  return x;
}

Vec3Q decimal(const char* a, const char* b, const char* c) {
  Rational x, y, z;
  EXPECT_EQ(parse_rational(a, x), ParseStatus::Ok);
  EXPECT_EQ(parse_rational(b, y), ParseStatus::Ok);
  EXPECT_EQ(parse_rational(c, z), ParseStatus::Ok);
  return {x, y, z};
}

// hexopt.md §2.3: all corner Jacobians positive, negative inside on edge 3-7.
std::array<Vec3Q, 8> brief_hex() {
  return {decimal("-.6", ".4", "-.3"), decimal("1.2", "-.5", "0"), decimal("1.2", ".2", "-.5"),
          decimal(".7", ".9", ".6"),   decimal(".1", "-.2", ".9"), decimal(".9", "0", "1.2"),
          decimal("1", "1.4", "1"),    decimal("-.3", "1.1", ".9")};
}

TEST(HexValidity, Tets58Table) {
  const auto& t = hex_tets58();
  ASSERT_EQ(t.size(), 58u);
  std::set<std::array<int, 4>> seen;
  int det1 = 0, det2 = 0;
  const Hex c = unit_hex();
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::array<int, 4> s = t[i];
    std::sort(s.begin(), s.end());
    EXPECT_TRUE(seen.insert(s).second) << "duplicate subset " << i;
    EXPECT_EQ(orient3d(c[t[i][0]], c[t[i][1]], c[t[i][2]], c[t[i][3]]), Sign::Positive);
    const double d =
        det3(c[t[i][1]] - c[t[i][0]], c[t[i][2]] - c[t[i][0]], c[t[i][3]] - c[t[i][0]]);
    det1 += d == 1;
    det2 += d == 2;
    const auto m = hex_tet_reference(static_cast<int>(i));
    const double dm = m[0] * (m[4] * m[8] - m[7] * m[5]) - m[3] * (m[1] * m[8] - m[7] * m[2]) +
                      m[6] * (m[1] * m[5] - m[4] * m[2]);
    EXPECT_EQ(dm, d);
  }
  EXPECT_EQ(det1, 56);  // volume 1/6
  EXPECT_EQ(det2, 2);   // the two inscribed regular tets, volume 1/3
  // The first 8 are the corner tets: apex, then its u-, v-, w-neighbours.
  for (int i = 0; i < 8; ++i) {
    for (int k = 1; k < 4; ++k) {
      const Vec3d e = c[t[i][k]] - c[t[i][0]];
      EXPECT_EQ(std::fabs(e[0]) + std::fabs(e[1]) + std::fabs(e[2]), 1.0);
    }
  }
}

TEST(HexValidity, UnitCube) {
  const auto b = bernstein_coefficients(unit_hex());
  for (double v : b) EXPECT_DOUBLE_EQ(v, 1.0);
  EXPECT_TRUE(tets58_positive(unit_hex()));
  const HexCertificate c = certify_hex(unit_hex());
  EXPECT_EQ(c.status, HexValidity::Valid);
  EXPECT_STREQ(c.method, "tets58");
}

TEST(HexValidity, AffineHexesHaveConstantCoefficients) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (int it = 0; it < 200; ++it) {
    const Vec3d a{g(rng), g(rng), g(rng)}, b{g(rng), g(rng), g(rng)}, c{g(rng), g(rng), g(rng)},
        o{g(rng), g(rng), g(rng)};
    Hex x;
    for (int i = 0; i < 8; ++i)
      x[i] = o + (1.0 * kPos[i][0]) * a + (1.0 * kPos[i][1]) * b + (1.0 * kPos[i][2]) * c;
    const double det = det3(a, b, c);
    for (double v : bernstein_coefficients(x)) EXPECT_NEAR(v, det, 1e-12 * (1 + std::fabs(det)));
  }
}

TEST(HexValidity, CoefficientsMatchDirectEvaluation) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst = 0;
  for (int it = 0; it < 1000; ++it) {
    const Hex x = random_hex(rng, 0.3);
    const auto b = bernstein_coefficients(x);
    for (int s = 0; s < 10; ++s) {
      const double u = u01(rng), v = u01(rng), w = u01(rng);
      const double d = direct_det(x, u, v, w);
      worst = std::max(worst, std::fabs(bernstein_eval(b, u, v, w) - d) / (1 + std::fabs(d)));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(HexValidity, ExactCoefficientsAndVolume) {
  std::mt19937 rng(3);
  for (int it = 0; it < 50; ++it) {
    const Hex x = random_hex(rng, 0.2);
    std::array<Vec3Q, 8> q;
    for (int c = 0; c < 8; ++c)
      q[c] = {from_double(x[c][0]), from_double(x[c][1]), from_double(x[c][2])};
    const auto bq = bernstein_coefficients(q);
    const auto bd = bernstein_coefficients(x);
    for (int i = 0; i < 27; ++i) EXPECT_NEAR(bq[i].get_d(), bd[i], 1e-13);
    EXPECT_NEAR(exact_hex_volume(q).get_d(), hex_volume(x), 1e-13);
    // Corner coefficients are the corner determinants, exactly.
    EXPECT_EQ(bq[0], jacobian_det(q, 0, 0, 0));
    EXPECT_EQ(bq[26], jacobian_det(q, 1, 1, 1));
    EXPECT_EQ(bq[2], jacobian_det(q, 0, 0, 1));
  }
}

TEST(HexValidity, BriefHexIsInvalidInside) {
  const auto q = brief_hex();
  // All corner determinants positive...
  for (int i = 0; i < 8; ++i)
    EXPECT_GT(sgn(jacobian_det(q, kPos[i][0], kPos[i][1], kPos[i][2])), 0) << "corner " << i;
  // ... yet det dX(0, 1, 3/8) = -1643/6400 on edge 3-7.
  EXPECT_EQ(jacobian_det(q, 0, 1, Rational(3, 8)), Rational(-1643, 6400));
  const HexCertificate c = certify_hex(q);
  EXPECT_EQ(c.status, HexValidity::Invalid);
  EXPECT_STREQ(c.method, "subdivision");
  EXPECT_LE(sgn(c.witness_det), 0);
  EXPECT_EQ(jacobian_det(q, c.witness[0], c.witness[1], c.witness[2]), c.witness_det);
  // The double version of the same hex (coordinates rounded) is invalid too.
  Hex x;
  for (int i = 0; i < 8; ++i) x[i] = to_double(q[i]);
  EXPECT_TRUE(corners_positive(x));
  EXPECT_EQ(certify_hex(x).status, HexValidity::Invalid);
}

TEST(HexValidity, FuzzCertificates) {
  std::mt19937 rng(2024);
  int valid = 0, invalid = 0, undecided = 0, by58 = 0, corner_valid_inside_invalid = 0;
  for (int it = 0; it < 4000; ++it) {
    const Hex x = random_hex(rng, 0.28);
    const HexCertificate c = certify_hex(x, 6);
    if (c.status == HexValidity::Valid) {
      ++valid;
      by58 += std::string(c.method) == "tets58";
      // Valid => det > 0 on a 9^3 grid (double evaluation; margin for rounding).
      double m = 1e300, scale = 0;
      for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 8; ++j)
          for (int k = 0; k <= 8; ++k) {
            const double d = direct_det(x, i / 8.0, j / 8.0, k / 8.0);
            m = std::min(m, d);
            scale = std::max(scale, std::fabs(d));
          }
      EXPECT_GT(m, -1e-12 * scale) << "hex " << it;
    } else if (c.status == HexValidity::Invalid) {
      ++invalid;
      std::array<Vec3Q, 8> q;
      for (int v = 0; v < 8; ++v)
        q[v] = {from_double(x[v][0]), from_double(x[v][1]), from_double(x[v][2])};
      EXPECT_LE(sgn(c.witness_det), 0);
      EXPECT_EQ(jacobian_det(q, c.witness[0], c.witness[1], c.witness[2]), c.witness_det);
      corner_valid_inside_invalid += std::string(c.method) != "corner";
    } else {
      ++undecided;
    }
    // 58 positive => every Bernstein coefficient positive (sufficiency).
    if (tets58_positive(x)) {
      for (double b : bernstein_coefficients(x)) EXPECT_GT(b, 0);
    }
  }
  EXPECT_GT(valid, 1000);
  EXPECT_GT(invalid, 100);
  EXPECT_GT(corner_valid_inside_invalid, 0);  // the corner test is not sufficient
  EXPECT_LT(by58, valid);                     // the 58-test is conservative
  EXPECT_LT(undecided, 20);
}

// The one-sided Hausdorff distance the stage reports (extract_detail::hausdorff_quads): the
// realized value is attained (at most the densest sampling's maximum can exceed it by the
// stated gap) and the proven upper bound is never below a dense sampling, on random bilinear
// quads over a curved triangulated surface (z = 0.3 sin x cos y on a 12 x 12 grid).
TEST(Hausdorff, BoundsBracketDenseSampling) {
  std::vector<std::array<Vec3d, 3>> tris;
  auto f = [](double x, double y) { return Vec3d{x, y, 0.3 * std::sin(3 * x) * std::cos(2 * y)}; };
  const int n = 12;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x0 = double(i) / n, x1 = double(i + 1) / n, y0 = double(j) / n,
                   y1 = double(j + 1) / n;
      tris.push_back({f(x0, y0), f(x1, y0), f(x1, y1)});
      tris.push_back({f(x0, y0), f(x1, y1), f(x0, y1)});
    }
  const extract_detail::TriangleTree tree(tris);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.1, 0.9), z(-0.2, 0.2);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::array<Vec3d, 4>> quads;
    for (int k = 0; k < 3; ++k) {
      const double x = u(rng), y = u(rng), h = 0.1;
      quads.push_back({f(x, y) + Vec3d{0, 0, z(rng)}, f(x + h, y) + Vec3d{0, 0, z(rng)},
                       f(x + h, y + h) + Vec3d{0, 0, z(rng)}, f(x, y + h) + Vec3d{0, 0, z(rng)}});
    }
    const auto hd = extract_detail::hausdorff_quads(quads, tree, tris, 0.01, 1e-6);
    ASSERT_TRUE(hd.converged);
    double sampled = 0;
    for (const auto& q : quads)
      for (int i = 0; i <= 64; ++i)
        for (int j = 0; j <= 64; ++j) {
          const double s = i / 64.0, t = j / 64.0;
          const Vec3d p = ((1 - s) * (1 - t)) * q[0] + (s * (1 - t)) * q[1] + (s * t) * q[2] +
                          ((1 - s) * t) * q[3];
          sampled = std::max(sampled, std::sqrt(tree.closest(p).distance2));
        }
    EXPECT_LE(sampled, hd.upper * (1 + 1e-12)) << trial;
    EXPECT_LE(hd.lower, hd.upper) << trial;
    EXPECT_LE(hd.upper - hd.lower, std::max(0.01 * hd.lower, 1e-6) * (1 + 1e-9)) << trial;
    EXPECT_GE(hd.lower, sampled - (hd.upper - hd.lower) - 1e-12) << trial;
  }
}

}  // namespace
}  // namespace hexquant
