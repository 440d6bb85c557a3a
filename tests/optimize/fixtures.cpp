// SPDX-License-Identifier: MIT
#include "optimize/fixtures.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

namespace hexquant::test {

int grid_vertex(int nx, int ny, int i, int j, int k) {
  return i + (nx + 1) * (j + (ny + 1) * k);
}

HexMesh grid_mesh(int nx, int ny, int nz, double h) {
  HexMesh m;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.vertices.push_back({h * i, h * j, h * k});
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        auto v = [&](int a, int b, int c) { return grid_vertex(nx, ny, i + a, j + b, k + c); };
        m.hexes.push_back({v(0, 0, 0), v(1, 0, 0), v(1, 1, 0), v(0, 1, 0), v(0, 0, 1), v(1, 0, 1),
                           v(1, 1, 1), v(0, 1, 1)});
      }
  return m;
}

std::vector<char> positive_hexes(const HexMesh& m) {
  std::vector<char> p(m.n_hexes());
  for (int h = 0; h < m.n_hexes(); ++h) p[h] = corners_positive(hex_corners(m, h));
  return p;
}

std::vector<char> certified_hexes(const HexMesh& m) {
  std::vector<char> p(m.n_hexes());
  for (int h = 0; h < m.n_hexes(); ++h)
    p[h] = certify_hex(hex_corners(m, h)).status == HexValidity::Valid;
  return p;
}

namespace {

double seg_dist(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
  const Vec3d ab = b - a;
  const double l = dot(ab, ab);
  const double t = l > 0 ? std::clamp(dot(p - a, ab) / l, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * ab));
}

// Distance to a triangle by projection onto its plane when inside, else the nearest edge: an
// evaluation written independently of the library's Voronoi-region code.
double tri_dist(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d n = cross(b - a, c - a);
  const double l2 = dot(n, n);
  if (l2 > 0) {
    const Vec3d q = p - (dot(p - a, n) / l2) * n;
    const double s1 = dot(cross(b - a, q - a), n), s2 = dot(cross(c - b, q - b), n),
                 s3 = dot(cross(a - c, q - c), n);
    if (s1 >= 0 && s2 >= 0 && s3 >= 0) return std::fabs(dot(p - a, n)) / std::sqrt(l2);
  }
  return std::min({seg_dist(p, a, b), seg_dist(p, b, c), seg_dist(p, c, a)});
}

}  // namespace

double max_distance_to_triangles(const HexMesh& m, const std::vector<int>& vertices,
                                 const SurfaceReference& ref) {
  double worst = 0;
  for (int v : vertices) {
    double best = 1e300;
    for (const auto& t : ref.triangles)
      best = std::min(
          best, tri_dist(m.vertices[v], ref.points[t[0]], ref.points[t[1]], ref.points[t[2]]));
    worst = std::max(worst, best);
  }
  return worst;
}

double distance_to_curves(const Vec3d& p, const SurfaceReference& ref) {
  double best = 1e300;
  for (const auto& e : ref.curve_edges)
    best = std::min(best, seg_dist(p, ref.points[e[0]], ref.points[e[1]]));
  return best;
}

std::vector<int> boundary_vertices(const HexMesh& m) {
  static constexpr int kQuad[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                      {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  std::map<std::array<int, 4>, int> count;
  for (const auto& h : m.hexes)
    for (const auto& f : kQuad) {
      std::array<int, 4> k{h[f[0]], h[f[1]], h[f[2]], h[f[3]]};
      std::sort(k.begin(), k.end());
      ++count[k];
    }
  std::vector<char> b(m.n_vertices(), 0);
  for (const auto& [k, n] : count)
    if (n == 1)
      for (int v : k) b[v] = 1;
  std::vector<int> out;
  for (int v = 0; v < m.n_vertices(); ++v)
    if (b[v]) out.push_back(v);
  return out;
}

// See fixtures.h.
void expect_invariants(const HexMesh& in, const OptimizeResult& r, const SurfaceReference& ref) {
  ASSERT_EQ(r.mesh.hexes, in.hexes);
  const auto pos_in = positive_hexes(in), pos_out = positive_hexes(r.mesh);
  const auto cert_in = certified_hexes(in), cert_out = certified_hexes(r.mesh);
  for (int h = 0; h < in.n_hexes(); ++h) {
    if (pos_in[h]) {
      EXPECT_TRUE(pos_out[h]) << "hex " << h << " was positive and is not";
    }
    if (cert_in[h]) {
      EXPECT_TRUE(cert_out[h]) << "hex " << h << " was certified and is not";
    }
  }
  const auto bnd = boundary_vertices(in);
  const double diag = ref.diagonal();
  EXPECT_LE(max_distance_to_triangles(r.mesh, bnd, ref), 1e-9 * diag);
  // Vertices on a curve in the input stay on curves; corners do not move.
  for (int v : bnd) {
    const double d_in = distance_to_curves(in.vertices[v], ref);
    if (d_in <= 1e-12 * diag) {
      EXPECT_LE(distance_to_curves(r.mesh.vertices[v], ref), 1e-9 * diag);
    }
    for (int c : ref.corners) {
      if (in.vertices[v] == ref.points[c]) {
        EXPECT_TRUE(r.mesh.vertices[v] == in.vertices[v]);
      }
    }
  }
}

}  // namespace hexquant::test
