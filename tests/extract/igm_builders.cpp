// SPDX-License-Identifier: MIT
#include "extract/igm_builders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "core/predicates.h"

namespace hexquant::test {
namespace {

Vec3Q q3(const Rational& x, const Rational& y, const Rational& z) { return {x, y, z}; }

ParamMesh build(std::vector<Vec3d> p, std::vector<Tet> tets, std::vector<Vec3Q> chart) {
  auto pm = make_param_mesh(std::move(p), std::move(tets), std::move(chart));
  EXPECT_TRUE(pm.ok()) << (pm.ok() ? "" : pm.error().message);
  return std::move(pm).value();
}

// Appends the 6 Kuhn tets of a grid cube with corner vertex ids v[dx][dy][dz], each positively
// oriented with respect to the cube's local frame.
void kuhn_cube(const int v[2][2][2], std::vector<Tet>& tets) {
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int parity[6] = {1, -1, -1, 1, 1, -1};
  for (int p = 0; p < 6; ++p) {
    int c[3] = {0, 0, 0};
    Tet t;
    t[0] = v[0][0][0];
    for (int s = 0; s < 3; ++s) {
      c[perms[p][s]] = 1;
      t[s + 1] = v[c[0]][c[1]][c[2]];
    }
    if (parity[p] < 0) std::swap(t[1], t[2]);
    tets.push_back(t);
  }
}

}  // namespace

ParamMesh kuhn_box(int a, int b, int c, int sub, int scale) {
  const int na = a * sub, nb = b * sub, nc = c * sub;
  auto id = [&](int i, int j, int k) { return (i * (nb + 1) + j) * (nc + 1) + k; };
  std::vector<Vec3d> p;
  std::vector<Vec3Q> param_of;
  for (int i = 0; i <= na; ++i)
    for (int j = 0; j <= nb; ++j)
      for (int k = 0; k <= nc; ++k) {
        p.push_back({static_cast<double>(i) / sub, static_cast<double>(j) / sub,
                     static_cast<double>(k) / sub});
        param_of.push_back(q3(Rational(i * scale, sub), Rational(j * scale, sub),
                              Rational(k * scale, sub)));
        for (int d = 0; d < 3; ++d) param_of.back()[d].canonicalize();
      }
  std::vector<Tet> tets;
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j)
      for (int k = 0; k < nc; ++k) {
        int v[2][2][2];
        for (int dx = 0; dx < 2; ++dx)
          for (int dy = 0; dy < 2; ++dy)
            for (int dz = 0; dz < 2; ++dz) v[dx][dy][dz] = id(i + dx, j + dy, k + dz);
        kuhn_cube(v, tets);
      }
  std::vector<Vec3Q> chart;
  for (const Tet& t : tets)
    for (int v : t) chart.push_back(param_of[v]);
  return build(std::move(p), std::move(tets), std::move(chart));
}

namespace {
ParamMesh unit_cube(int n, const std::vector<Tet>& tets) {
  std::vector<Vec3d> p;
  for (int v = 0; v < 8; ++v) p.push_back({double(v >> 2), double((v >> 1) & 1), double(v & 1)});
  std::vector<Vec3Q> chart;
  for (const Tet& t : tets)
    for (int v : t)
      chart.push_back(q3(Rational(n * (v >> 2)), Rational(n * ((v >> 1) & 1)), Rational(n * (v & 1))));
  return build(p, tets, chart);
}
}  // namespace

ParamMesh cube5(int n) {
  return unit_cube(n, {{0, 4, 2, 1}, {4, 7, 2, 1}, {1, 7, 2, 3}, {1, 4, 7, 5}, {4, 2, 7, 6}});
}

ParamMesh cube6(int n) {
  // Vertex index 4x + 2y + z.
  int v[2][2][2];
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) v[x][y][z] = 4 * x + 2 * y + z;
  std::vector<Tet> tets;
  kuhn_cube(v, tets);
  return unit_cube(n, tets);
}

ParamMesh rechart(const ParamMesh& pm, std::uint32_t seed, std::int64_t range) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> rot(0, 23);
  std::uniform_int_distribution<std::int64_t> tr(-range, range);
  std::vector<Vec3Q> chart;
  for (int t = 0; t < pm.mesh.n_tets(); ++t) {
    const Rotation r = Rotation::from_index(rot(rng));
    const Vec3Q off(Rational(static_cast<long>(tr(rng))), Rational(static_cast<long>(tr(rng))),
                    Rational(static_cast<long>(tr(rng))));
    for (int i = 0; i < 4; ++i) chart.push_back(r.apply(pm.param(t, i)) + off);
  }
  return build(pm.mesh.positions(), pm.mesh.tets(), std::move(chart));
}

namespace {
ParamMesh prism_impl(int k, int n, int h, int sub, const Rational& du, const Rational& dv) {
  const int m = n * sub, nz = h * sub;
  const double pi = std::acos(-1.0);
  const double radius = n;
  // Vertex ids: (sector, a, b, z) with the shared sector sides identified: (j, 0, b) is
  // (j + 1, b, 0), and (j, 0, 0) is the axis.
  std::map<std::tuple<int, int, int, int>, int> ids;
  std::vector<Vec3d> p;
  auto canonical = [&](int j, int a, int b, int z) {
    if (a == 0 && b == 0) return std::make_tuple(0, 0, 0, z);
    if (a == 0) return std::make_tuple((j + 1) % k, b, 0, z);
    return std::make_tuple(j, a, b, z);
  };
  auto position = [&](int j, int a, int b, int z) {
    const double t0 = 2 * pi * j / k, t1 = 2 * pi * (j + 1) / k, tm = 0.5 * (t0 + t1);
    const Vec3d A{radius * std::cos(t0), radius * std::sin(t0), 0};
    const Vec3d B{radius * std::cos(t1), radius * std::sin(t1), 0};
    const Vec3d C{radius * std::cos(tm), radius * std::sin(tm), 0};
    const double s = static_cast<double>(a) / m, t = static_cast<double>(b) / m;
    Vec3d x = (s * (1 - t)) * A + (s * t) * C + ((1 - s) * t) * B;
    x[2] = static_cast<double>(z) / sub;
    return x;
  };
  auto vertex = [&](int j, int a, int b, int z) {
    const auto key = canonical(j, a, b, z);
    auto [it, inserted] = ids.try_emplace(key, static_cast<int>(p.size()));
    if (inserted) p.push_back(position(std::get<0>(key), std::get<1>(key), std::get<2>(key), z));
    return it->second;
  };
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
  for (int j = 0; j < k; ++j) {
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        for (int z = 0; z < nz; ++z) {
          int v[2][2][2];
          std::map<int, Vec3Q> par;
          for (int dx = 0; dx < 2; ++dx)
            for (int dy = 0; dy < 2; ++dy)
              for (int dz = 0; dz < 2; ++dz) {
                v[dx][dy][dz] = vertex(j, a + dx, b + dy, z + dz);
                Vec3Q u(Rational(a + dx, sub), Rational(b + dy, sub), Rational(z + dz, sub));
                for (int d = 0; d < 3; ++d) u[d].canonicalize();
                u[0] += du;
                u[1] += dv;
                par[v[dx][dy][dz]] = u;
              }
          const std::size_t first = tets.size();
          kuhn_cube(v, tets);
          for (std::size_t t = first; t < tets.size(); ++t)
            for (int w : tets[t]) chart.push_back(par[w]);
        }
  }
  return build(std::move(p), std::move(tets), std::move(chart));
}
}  // namespace

ParamMesh prism(int k, int n, int h, int sub) { return prism_impl(k, n, h, sub, 0, 0); }

ParamMesh shifted_prism(int k, int n, int h, const Rational& du, const Rational& dv) {
  return prism_impl(k, n, h, 1, du, dv);
}

ParamMesh cube5_with_sliver() {
  const ParamMesh base = cube5(3);
  std::vector<Vec3d> p = base.mesh.positions();
  // Apex w: the centroid of face (7, 2, 1) pushed slightly towards vertex 3, so that all tets
  // stay positive in 3D while the sliver (1, 7, 2, w) is flat in the parameter domain.
  const Vec3d centroid = (1.0 / 3) * (p[7] + p[2] + p[1]);
  const Vec3d w = centroid + 0.05 * (p[3] - centroid);
  p.push_back(w);
  const int iw = 8;
  std::vector<Tet> tets = {{0, 4, 2, 1}, {4, 7, 2, 1}, {1, 4, 7, 5}, {4, 2, 7, 6},
                           {1, 7, 2, iw}, {iw, 7, 2, 3}, {1, iw, 2, 3}, {1, 7, iw, 3}};
  std::vector<Vec3Q> chart;
  for (const Tet& t : tets)
    for (int v : t)
      chart.push_back(v == iw ? q3(Rational(1), Rational(2), Rational(2))
                              : q3(Rational(3 * (v >> 2)), Rational(3 * ((v >> 1) & 1)),
                                   Rational(3 * (v & 1))));
  return build(std::move(p), std::move(tets), std::move(chart));
}

}  // namespace hexquant::test
