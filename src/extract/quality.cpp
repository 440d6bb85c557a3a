// SPDX-License-Identifier: MIT
// Hex quality: Knupp's scaled Jacobian (hexex.md §10), the Verdict/HexaLab centre variant, and
// the trilinear volume.
#include <algorithm>
#include <cmath>

#include "extract/extract.h"

namespace hexquant {
namespace {

// Corner (i, j, k) of the local cube -> position in the HexMesh (VTK) order.
constexpr int kVtk[2][2][2] = {{{0, 4}, {3, 7}}, {{1, 5}, {2, 6}}};  // [i][j][k]

const Vec3d& at(const std::array<Vec3d, 8>& x, int i, int j, int k) { return x[kVtk[i][j][k]]; }

// Normalized determinant of three columns; -1 (flagged as worst) if a column has zero length.
double normalized_det(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const double la = norm(a), lb = norm(b), lc = norm(c);
  if (!(la > 0) || !(lb > 0) || !(lc > 0)) return -1;
  const double v = det3(a, b, c) / (la * lb * lc);
  return std::clamp(v, -1.0, 1.0);
}

// det J of the trilinear map at local coordinates (s, t, u) in [0, 1]^3.
double jacobian_det(const std::array<Vec3d, 8>& x, double s, double t, double u) {
  const double ws[2] = {1 - s, s}, wt[2] = {1 - t, t}, wu[2] = {1 - u, u};
  Vec3d ds{0, 0, 0}, dt{0, 0, 0}, du{0, 0, 0};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      ds += (wt[a] * wu[b]) * (at(x, 1, a, b) - at(x, 0, a, b));
      dt += (ws[a] * wu[b]) * (at(x, a, 1, b) - at(x, a, 0, b));
      du += (ws[a] * wt[b]) * (at(x, a, b, 1) - at(x, a, b, 0));
    }
  }
  return det3(ds, dt, du);
}

}  // namespace

std::array<Vec3d, 8> hex_corners(const HexMesh& m, int h) {
  std::array<Vec3d, 8> x;
  for (int c = 0; c < 8; ++c) x[c] = m.vertices[m.hexes[h][c]];
  return x;
}

double scaled_jacobian(const std::array<Vec3d, 8>& x) {
  double sj = 1;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 2; ++k) {
        // The three edge vectors through the corner, each in the positive local direction.
        const Vec3d c1 = at(x, 1, j, k) - at(x, 0, j, k);
        const Vec3d c2 = at(x, i, 1, k) - at(x, i, 0, k);
        const Vec3d c3 = at(x, i, j, 1) - at(x, i, j, 0);
        sj = std::min(sj, normalized_det(c1, c2, c3));
      }
    }
  }
  return sj;
}

double scaled_jacobian_with_centre(const std::array<Vec3d, 8>& x) {
  Vec3d x1{0, 0, 0}, x2{0, 0, 0}, x3{0, 0, 0};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      x1 += at(x, 1, a, b) - at(x, 0, a, b);
      x2 += at(x, a, 1, b) - at(x, a, 0, b);
      x3 += at(x, a, b, 1) - at(x, a, b, 0);
    }
  }
  return std::min(scaled_jacobian(x), normalized_det(x1, x2, x3));
}

double hex_volume(const std::array<Vec3d, 8>& x) {
  // det J has degree <= 2 in each local coordinate: the 2-point Gauss rule per axis is exact.
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  double v = 0;
  for (double s : g)
    for (double t : g)
      for (double u : g) v += jacobian_det(x, s, t, u);
  return v / 8;
}

QualityStats hex_quality(const HexMesh& m) {
  QualityStats q;
  if (m.hexes.empty()) {
    q.min_sj = q.mean_sj = q.min_sj_centre = q.mean_sj_centre = 0;
    return q;
  }
  double sum = 0, sum_c = 0;
  for (int h = 0; h < m.n_hexes(); ++h) {
    const auto x = hex_corners(m, h);
    const double sj = scaled_jacobian(x);
    const double sjc = scaled_jacobian_with_centre(x);
    q.min_sj = std::min(q.min_sj, sj);
    q.min_sj_centre = std::min(q.min_sj_centre, sjc);
    sum += sj;
    sum_c += sjc;
    q.negative += sj < 0;
    q.nonpositive += sj <= 0;
    const int bin = static_cast<int>(std::floor((sj + 1) / (2.0 / QualityStats::kBins)));
    ++q.histogram[std::clamp(bin, 0, QualityStats::kBins - 1)];
  }
  q.mean_sj = sum / m.n_hexes();
  q.mean_sj_centre = sum_c / m.n_hexes();
  return q;
}

}  // namespace hexquant
