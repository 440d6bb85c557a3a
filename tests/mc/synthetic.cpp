// SPDX-License-Identifier: MIT
#include "mc/synthetic.h"

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

namespace hexquant::test {
namespace {

// Kuhn subdivision of the cube [0,1]^3 into 6 tets (conforming across neighbouring cubes).
std::vector<std::array<Cell, 4>> kuhn_tets() {
  std::vector<std::array<Cell, 4>> out;
  std::array<int, 3> perm{0, 1, 2};
  do {
    std::array<Cell, 4> t{};
    Cell p{0, 0, 0};
    t[0] = p;
    for (int i = 0; i < 3; ++i) {
      p[perm[i]] += 1;
      t[i + 1] = p;
    }
    const int inversions = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
    if (inversions % 2) std::swap(t[2], t[3]);  // odd permutation: negative orientation
    out.push_back(t);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

// Adds the cube of cells subdivided `subdiv` times with a given embedding; vertices are merged by
// their (rounded) position.
class Builder {
 public:
  explicit Builder(Synthetic& s) : s_(s) {}
  int vertex(const Vec3d& x) {
    const std::array<long long, 3> key{std::llround(x[0] * 1e6), std::llround(x[1] * 1e6),
                                       std::llround(x[2] * 1e6)};
    auto [it, inserted] = index_.emplace(key, static_cast<int>(s_.positions.size()));
    if (inserted) s_.positions.push_back(x);
    return it->second;
  }
  // cell: unit cube at `base` in the chart; embed maps chart points to positions.
  void cube(const Cell& base, int subdiv, const std::function<Vec3d(const Vec3Q&)>& embed) {
    static const auto kuhn = kuhn_tets();
    for (int i = 0; i < subdiv; ++i)
      for (int j = 0; j < subdiv; ++j)
        for (int k = 0; k < subdiv; ++k)
          for (const auto& t : kuhn) {
            Tet tet{};
            for (int c = 0; c < 4; ++c) {
              Vec3Q x(Rational(base[0] * subdiv + i + t[c][0], subdiv),
                      Rational(base[1] * subdiv + j + t[c][1], subdiv),
                      Rational(base[2] * subdiv + k + t[c][2], subdiv));
              for (int d = 0; d < 3; ++d) x[d].canonicalize();
              tet[c] = vertex(embed(x));
              s_.chart.push_back(x);
            }
            s_.tets.push_back(tet);
          }
  }

 private:
  Synthetic& s_;
  std::map<std::array<long long, 3>, int> index_;
};

}  // namespace

Synthetic polycube(const std::vector<Cell>& cells, int subdiv) {
  Synthetic s;
  Builder b(s);
  for (const Cell& c : cells) b.cube(c, subdiv, [](const Vec3Q& x) { return to_double(x); });
  return s;
}

Synthetic prism(int k, int subdiv) {
  Synthetic s;
  Builder b(s);
  const double pi = std::acos(-1.0);
  for (int sector = 0; sector < k; ++sector) {
    const double a0 = 2 * pi * sector / k, a1 = 2 * pi * (sector + 1) / k;
    const Vec3d e0(std::cos(a0), std::sin(a0), 0), e1(std::cos(a1), std::sin(a1), 0);
    b.cube({0, 0, 0}, subdiv, [&](const Vec3Q& x) {
      const Vec3d p = to_double(x);
      return Vec3d(p[0] * e0[0] + p[1] * e1[0], p[0] * e0[1] + p[1] * e1[1], p[2]);
    });
  }
  return s;
}

Synthetic ring(int n, int subdiv) {
  Synthetic s;
  Builder b(s);
  const double pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i) {
    b.cube({i, 0, 0}, subdiv, [&](const Vec3Q& x) {
      const Vec3d p = to_double(x);
      // (u, v, w) -> angle u, radius 2 - v, height w: orientation preserving.
      const double angle = 2 * pi * p[0] / n, r = 2 - p[1];
      return Vec3d(r * std::cos(angle), r * std::sin(angle), p[2]);
    });
  }
  return s;
}

void scramble(Synthetic& s, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> rot(0, Rotation::kCount - 1), num(-1000, 1000), den(1, 97);
  for (std::size_t t = 0; t < s.tets.size(); ++t) {
    Transition tr{Rotation::from_index(rot(rng)), Vec3Q()};
    for (int k = 0; k < 3; ++k) {
      tr.translation[k] = Rational(num(rng), den(rng));
      tr.translation[k].canonicalize();
    }
    for (int c = 0; c < 4; ++c) s.chart[4 * t + c] = tr.apply(s.chart[4 * t + c]);
  }
}

bool on_integer_plane(const std::array<Vec3Q, 3>& p) {
  for (int k = 0; k < 3; ++k) {
    if (p[0][k] == p[1][k] && p[1][k] == p[2][k] && p[0][k].get_den() == 1) return true;
  }
  return false;
}

ParamMesh make_mesh(const Synthetic& s, const Synthetic& canonical, const WallRule& rule) {
  auto r = make_param_mesh(s.positions, s.tets, s.chart);
  if (!r) throw std::runtime_error(r.error().message);
  ParamMesh pm = std::move(r).value();
  const TetMesh& m = pm.mesh;
  pm.has_walls = true;
  for (int f = 0; f < m.n_faces(); ++f) {
    const int t = m.halfface_tet(2 * f);
    std::array<Vec3Q, 3> p;
    for (int i = 0; i < 3; ++i) {
      const int l = m.local_vertex(t, m.face_vertices(f)[i]);
      p[i] = canonical.chart[4 * t + l];
    }
    pm.wall_face[f] = m.is_boundary_face(f) || rule(p);
  }
  return pm;
}

}  // namespace hexquant::test
