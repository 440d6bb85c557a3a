// SPDX-License-Identifier: MIT
#include "fixtures.h"

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <tuple>

#include "core/octahedral.h"
#include "core/predicates.h"

namespace hexquant::test {
namespace {

using Key = std::tuple<int, int, int, int>;

struct Corner {
  Key key;
  Vec3d position;
  Vec3Q param;
};

// Collects vertices by key and emits the 6 Freudenthal tets of each sub-cube; the tets follow
// the paths from the min to the max corner, so shared faces always get the same diagonal.
class Builder {
 public:
  template <class F>
  void cell(F corner, int a, int b, int c) {
    Corner k[2][2][2];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l) k[i][j][l] = corner(a + i, b + j, c + l);
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& p : perms) {
      std::array<int, 3> x{0, 0, 0};
      std::array<const Corner*, 4> path;
      path[0] = &k[0][0][0];
      for (int s = 0; s < 3; ++s) {
        x[p[s]] = 1;
        path[s + 1] = &k[x[0]][x[1]][x[2]];
      }
      if (orient3d(path[0]->param, path[1]->param, path[2]->param, path[3]->param) != Sign::Positive)
        std::swap(path[2], path[3]);
      Tet t;
      for (int s = 0; s < 4; ++s) {
        t[s] = id(*path[s]);
        chart.push_back(path[s]->param);
      }
      tets.push_back(t);
    }
  }
  ParamMesh finish() {
    auto pm = make_param_mesh(positions, tets, chart);
    if (!pm) throw std::runtime_error(pm.error().message);
    return std::move(pm).value();
  }

 private:
  int id(const Corner& c) {
    auto [it, fresh] = ids.emplace(c.key, static_cast<int>(positions.size()));
    if (fresh) positions.push_back(c.position);
    return it->second;
  }
  std::map<Key, int> ids;
  std::vector<Vec3d> positions;
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
};

Rational frac(int a, int n) {
  Rational q(a, n);
  q.canonicalize();
  return q;
}

}  // namespace

ParamMesh grid_prism(const std::vector<std::array<int, 2>>& cells, int n, std::uint64_t perturb) {
  // Lattice points on a boundary plane of coordinate c: the cell faces not shared by two cells.
  std::map<std::array<int, 2>, int> cell_set;
  for (const auto& c : cells) cell_set[c] = 1;
  auto inside = [&](int x, int y) { return cell_set.count({x, y}) != 0; };
  // Is lattice coordinate value x (scaled by n) on a boundary plane x = const at lattice point p?
  auto on_plane = [&](int axis, const std::array<int, 3>& p) {
    if (axis == 2) return p[2] == 0 || p[2] == n;
    if (p[axis] % n != 0) return false;
    const int o = 1 - axis;
    const int k = p[axis] / n;
    // Cells on both sides along `axis`, at the cells touching p in the other direction.
    for (int d = -1; d <= 0; ++d) {
      const int q = p[o] / n + d;
      if (p[o] % n != 0 && d == -1) continue;
      std::array<int, 2> lo{}, hi{};
      lo[axis] = k - 1;
      hi[axis] = k;
      lo[o] = hi[o] = p[o] % n != 0 ? p[o] / n : q;
      if (inside(lo[0], lo[1]) != inside(hi[0], hi[1])) return true;
    }
    return false;
  };
  std::mt19937_64 rng(perturb);
  std::map<std::array<int, 3>, Vec3Q> offset;
  auto jitter = [&](const std::array<int, 3>& p) -> const Vec3Q& {
    auto it = offset.find(p);
    if (it != offset.end()) return it->second;
    Vec3Q d{Rational(0), Rational(0), Rational(0)};
    for (int c = 0; c < 3 && perturb != 0; ++c) {
      if (on_plane(c, p)) continue;
      Rational q(static_cast<long>(rng() % 15) - 7, 112L * n);  // |q| <= 1/(16 n)
      q.canonicalize();
      d[c] = q;
    }
    return offset.emplace(p, d).first->second;
  };
  Builder b;
  auto corner = [&](int x, int y, int z) {
    Vec3Q q{frac(x, n), frac(y, n), frac(z, n)};
    q += jitter({x, y, z});
    return Corner{{0, x, y, z}, to_double(q), q};
  };
  for (const auto& c : cells)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) b.cell(corner, c[0] * n + i, c[1] * n + j, l);
  return b.finish();
}

ParamMesh sector_prism(int sectors, int n) {
  Builder b;
  for (int s = 0; s < sectors; ++s) {
    const double t0 = 2 * std::numbers::pi * s / sectors, t1 = 2 * std::numbers::pi * (s + 1) / sectors;
    auto corner = [&](int a, int bb, int c) {
      Key key{s, a, bb, c};
      if (a == 0 && bb == 0) key = {-1, 0, 0, c};
      else if (a == 0) key = {(s + 1) % sectors, bb, 0, c};
      const double x = (a * std::cos(t0) + bb * std::cos(t1)) / n;
      const double y = (a * std::sin(t0) + bb * std::sin(t1)) / n;
      return Corner{key, {x, y, double(c) / n}, {frac(a, n), frac(bb, n), frac(c, n)}};
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) b.cell(corner, i, j, l);
  }
  return b.finish();
}

ParamMesh ring(int sectors, int n) {
  Builder b;
  for (int s = 0; s < sectors; ++s) {
    auto corner = [&](int a, int bb, int c) {
      Key key = a == n ? Key{(s + 1) % sectors, 0, bb, c} : Key{s, a, bb, c};
      const double th = 2 * std::numbers::pi * (s + double(a) / n) / sectors;
      const double r = 1 + double(bb) / n;
      Rational u = frac(a, n);
      u += s;
      return Corner{key, {r * std::cos(th), r * std::sin(th), double(c) / n}, {u, frac(bb, n), frac(c, n)}};
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) b.cell(corner, i, j, l);
  }
  return b.finish();
}

void scramble(ParamMesh& pm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int t = 0; t < pm.mesh.n_tets(); ++t) {
    const Rotation r = Rotation::from_index(static_cast<int>(rng() % 24));
    Vec3Q shift;
    for (int c = 0; c < 3; ++c) {
      Rational q(static_cast<long>(rng() % 2001) - 1000, static_cast<long>(rng() % 97) + 1);
      q.canonicalize();
      shift[c] = q;
    }
    for (int i = 0; i < 4; ++i) {
      Vec3Q& p = pm.chart[4 * static_cast<std::size_t>(t) + i];
      p = r.apply(p) + shift;
      pm.chart_d[4 * static_cast<std::size_t>(t) + i] = to_double(p);
    }
  }
}

}  // namespace hexquant::test
