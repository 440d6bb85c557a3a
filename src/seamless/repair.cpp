// SPDX-License-Identifier: MIT
// Orientation repair of a sanitized solution (issue 16). Sanitization replaces the copies of a
// vertex (one per tet, each with its own floating-point noise) by one exact value per sector:
// the mean of the copies where no equation decides it. A tet of the exact map thinner than the
// noise (a sliver: femur_polycube_out has tets of height 4e-8 under noise 4e-5) is positive in its
// own noisy copies but can flip once its vertices take the means of their copies. The equations
// leave those coordinates free (the estimate is only the nearest choice), so such a vertex may go
// anywhere in the kernel of its star: each vertex of a flipped tet is moved, within that freedom,
// to a point where its whole star is positive. Decisions are checked exactly (orient3d on the
// rationals); the linear program that proposes the point is a double-precision measurement.
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>

#include "core/predicates.h"
#include "seamless/detail.h"

namespace hexquant::seamless_detail {
namespace {

// One free coordinate of a vertex copy: corner value[corner][axis] = sign * y_var + const.
struct FreeCoord {
  int corner, axis, var;
  int sign;
};

// Volume (times 6) of tet p and its gradient with respect to corner i (affine in p[i]).
double volume_gradient(const std::array<Vec3d, 4>& p, int i, Vec3d& grad) {
  const Vec3d a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
  const Vec3d g[3] = {cross(b, c), cross(c, a), cross(a, b)};  // d vol / d p[1], p[2], p[3]
  grad = i > 0 ? g[i - 1] : Vec3d{0, 0, 0} - g[0] - g[1] - g[2];
  return dot(a, g[0]);
}

// Solves A z <= b, maximize z[d] (z = (delta_1..delta_d, tau)), by enumerating the vertices of
// the polytope (d + 1 active constraints; d <= 3, a few dozen constraints). Returns false if no
// vertex is feasible.
bool max_tau(const std::vector<std::array<double, 5>>& rows, int d, std::array<double, 4>& best) {
  const int n = static_cast<int>(rows.size()), k = d + 1;
  double best_tau = -INFINITY;
  std::array<int, 4> idx{};
  for (int i = 0; i < k; ++i) idx[i] = i;
  bool found = false;
  while (true) {
    // Gaussian elimination with partial pivoting on the k x k system.
    double a[4][5];
    for (int r = 0; r < k; ++r) {
      for (int c = 0; c < k; ++c) a[r][c] = rows[idx[r]][c];
      a[r][k] = rows[idx[r]][4];
    }
    bool singular = false;
    for (int c = 0; c < k && !singular; ++c) {
      int piv = c;
      for (int r = c + 1; r < k; ++r)
        if (std::fabs(a[r][c]) > std::fabs(a[piv][c])) piv = r;
      if (!(std::fabs(a[piv][c]) > 1e-300)) {
        singular = true;
        break;
      }
      for (int j = 0; j <= k; ++j) std::swap(a[c][j], a[piv][j]);
      for (int r = 0; r < k; ++r) {
        if (r == c) continue;
        const double f = a[r][c] / a[c][c];
        for (int j = c; j <= k; ++j) a[r][j] -= f * a[c][j];
      }
    }
    if (!singular) {
      std::array<double, 4> z{};
      for (int r = 0; r < k; ++r) z[r] = a[r][k] / a[r][r];
      if (z[d] > best_tau) {
        bool feasible = true;
        for (int r = 0; r < n && feasible; ++r) {
          double lhs = 0, scale = std::fabs(rows[r][4]);
          for (int c = 0; c < k; ++c) {
            lhs += rows[r][c] * z[c];
            scale += std::fabs(rows[r][c] * z[c]);
          }
          feasible = lhs <= rows[r][4] + 1e-12 * scale;
        }
        if (feasible) {
          best_tau = z[d];
          best = z;
          found = true;
        }
      }
    }
    // Next k-subset of n.
    int i = k - 1;
    while (i >= 0 && idx[i] == n - k + i) --i;
    if (i < 0) break;
    ++idx[i];
    for (int j = i + 1; j < k; ++j) idx[j] = idx[j - 1] + 1;
  }
  return found;
}

class Repair {
 public:
  Repair(const TetMesh& m, const SystemSolution& s, double noise, std::vector<Vec3Q>& value)
      : m_(m), s_(s), noise_(noise), value_(value) {}

  bool positive(int t) const {
    const auto v = &value_[4 * static_cast<std::size_t>(t)];
    return orient3d(v[0], v[1], v[2], v[3]) == Sign::Positive;
  }

  // Moves vertex v within its freedom so that its star is positive; true if moved.
  bool move(int v, OrientationRepair& rep) {
    std::vector<FreeCoord> coords;
    std::vector<int> vars;  // distinct free roots
    const auto tets = m_.vertex_tets(v);
    for (int t : tets) {
      const int corner = 4 * t + m_.local_vertex(t, v);
      for (int k = 0; k < 3; ++k) {
        const int node = 3 * s_.sector[corner] + k;
        const int r = s_.free_root[node];
        if (r < 0) continue;
        auto it = std::find(vars.begin(), vars.end(), r);
        if (it == vars.end()) {
          vars.push_back(r);
          it = vars.end() - 1;
        }
        coords.push_back({corner, k, static_cast<int>(it - vars.begin()), s_.free_sign[node]});
      }
    }
    const int d = static_cast<int>(vars.size());
    if (d == 0 || d > 3) return false;
    // Per star tet: 6 x volume V and its gradient g with respect to the free variables.
    std::vector<double> vol(tets.size());
    std::vector<std::array<double, 3>> grad(tets.size());
    double scale = 0;
    for (std::size_t q = 0; q < tets.size(); ++q) {
      const int t = tets[q];
      std::array<Vec3d, 4> p;
      for (int i = 0; i < 4; ++i) p[i] = to_double(value_[4 * t + i]);
      for (const auto& e : kTetEdge) scale = std::max(scale, norm(p[e[1]] - p[e[0]]));
      Vec3d g;
      const int i = m_.local_vertex(t, v);
      vol[q] = volume_gradient(p, i, g);
      grad[q] = {0, 0, 0};
      for (const FreeCoord& c : coords)
        if (c.corner == 4 * t + i) grad[q][c.var] += c.sign * g[c.axis];
    }
    // maximize tau: V_q + g_q . delta >= tau |g_q| (tau: distance to the face plane), |delta| <= B.
    const double bound = scale;
    std::vector<std::array<double, 5>> rows;
    for (std::size_t q = 0; q < tets.size(); ++q) {
      double gn = 0;
      for (int j = 0; j < d; ++j) gn += grad[q][j] * grad[q][j];
      gn = std::sqrt(gn);
      if (!(gn > 0)) {
        if (!(vol[q] > 0)) return false;  // a flat or flipped tet this vertex cannot change
        continue;
      }
      std::array<double, 5> r{};
      for (int j = 0; j < d; ++j) r[j] = -grad[q][j];
      r[d] = gn;
      r[4] = vol[q];
      rows.push_back(r);
    }
    for (int j = 0; j < d; ++j) {
      std::array<double, 5> r{};
      r[j] = 1;
      r[4] = bound;
      rows.push_back(r);
      r[j] = -1;
      rows.push_back(r);
    }
    {
      std::array<double, 5> r{};
      r[d] = 1;
      r[4] = bound;
      rows.push_back(r);
    }
    std::array<double, 4> z{};
    if (!max_tau(rows, d, z) || !(z[d] > 0)) return false;
    // Back along the segment 0 -> delta*: the first point with height >= margin in every tet.
    const double tau = z[d];
    const double margin = noise_ > 0 ? std::min(tau / 2, noise_) : tau / 16;
    double lambda = 0;
    for (std::size_t q = 0; q < tets.size(); ++q) {
      double a = 0, gn = 0;
      for (int j = 0; j < d; ++j) a += grad[q][j] * z[j], gn += grad[q][j] * grad[q][j];
      gn = std::sqrt(gn);
      if (a > 0) lambda = std::max(lambda, (margin * gn - vol[q]) / a);
    }
    lambda = std::clamp(lambda, 0.0, 1.0);
    // Apply on the dyadic grid of the solution, exactly; keep only if the whole star is positive.
    std::vector<Rational> delta(d);
    double moved = 0;
    for (int j = 0; j < d; ++j) {
      Rational x(lambda * z[j]);
      delta[j] = s_.double_grid ? round_to_grid(x, s_.grid_exponent) : x;
      moved = std::max(moved, std::fabs(delta[j].get_d()));
    }
    std::vector<Vec3Q> saved;
    for (const FreeCoord& c : coords) saved.push_back(value_[c.corner]);
    for (const FreeCoord& c : coords) {
      Rational& x = value_[c.corner][c.axis];
      if (c.sign > 0) {
        x += delta[c.var];
      } else {
        x -= delta[c.var];
      }
    }
    for (int t : tets) {
      if (positive(t)) continue;
      for (std::size_t i = 0; i < coords.size(); ++i) value_[coords[i].corner] = saved[i];
      return false;
    }
    ++rep.moved_vertices;
    rep.max_move = std::max(rep.max_move, moved);
    return true;
  }

 private:
  const TetMesh& m_;
  const SystemSolution& s_;
  double noise_;
  std::vector<Vec3Q>& value_;
};

}  // namespace

OrientationRepair repair_orientation(const TetMesh& m, const SystemSolution& s, double noise,
                                     std::vector<Vec3Q>& value) {
  OrientationRepair rep;
  Repair repair(m, s, noise, value);
  std::vector<int> bad;
  for (int t = 0; t < m.n_tets(); ++t)
    if (!repair.positive(t)) bad.push_back(t);
  rep.bad_before = static_cast<int>(bad.size());
  // A few sweeps: a vertex that cannot fix its star alone may succeed once a neighbour moved.
  for (int sweep = 0; sweep < 4 && !bad.empty(); ++sweep) {
    std::unordered_set<int> tried;
    for (int t : bad) {
      if (repair.positive(t)) continue;
      for (int v : m.tet(t)) {
        if (!tried.insert(v).second) continue;
        if (repair.move(v, rep)) break;
      }
    }
    std::vector<int> still;
    for (int t : bad)
      if (!repair.positive(t)) still.push_back(t);
    bad = std::move(still);
  }
  rep.bad_after = static_cast<int>(bad.size());
  return rep;
}

}  // namespace hexquant::seamless_detail
