// SPDX-License-Identifier: MIT
// TEMPORARY stand-in for src/untangle (deleted when the module lands on main): Garanzha et al.
// 2021 f_eps with their eps rule, projected Newton (per-simplex 9x9 Hessians projected to PSD),
// Eigen's simplicial LDL^T, a line search that keeps positive simplices positive once all are.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <limits>

#include "optimize/untangle_api.h"

namespace hexquant {
namespace {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

struct Chi {
  double v, d1, d2;
};

Chi chi(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  Chi c;
  if (d >= 0) {
    c.v = 0.5 * (d + r);
    c.d1 = 0.5 + 0.5 * d / r;
  } else {
    c.v = eps * eps / (2 * (r - d));
    c.d1 = eps * eps / (2 * r * (r - d));
  }
  c.d2 = eps * eps / (2 * r * r * r);
  return c;
}

double energy_of(const Eigen::Matrix3d& j, double eps, double theta) {
  const double d = j.determinant();
  const Chi c = chi(d, eps);
  return (1 - theta) * j.squaredNorm() / std::cbrt(c.v * c.v) + theta * (d * d + 1) / c.v;
}

void derivatives(const Eigen::Matrix3d& j, double eps, double theta, Vec9& grad, Mat9& hess) {
  const double d = j.determinant();
  const double f2 = j.squaredNorm();
  const Chi c = chi(d, eps);
  const double c23 = std::cbrt(c.v * c.v);
  const double gf = (1 - theta) / c23;
  const double gfd = -(2.0 / 3.0) * (1 - theta) * c.d1 / (c23 * c.v);
  const double gd = -(2.0 / 3.0) * (1 - theta) * f2 * c.d1 / (c23 * c.v) +
                    theta * (2 * d / c.v - (d * d + 1) * c.d1 / (c.v * c.v));
  const double gdd =
      (1 - theta) * f2 *
          ((10.0 / 9.0) * c.d1 * c.d1 / (c23 * c.v * c.v) - (2.0 / 3.0) * c.d2 / (c23 * c.v)) +
      theta * (2 / c.v - 4 * d * c.d1 / (c.v * c.v) - (d * d + 1) * c.d2 / (c.v * c.v) +
               2 * (d * d + 1) * c.d1 * c.d1 / (c.v * c.v * c.v));
  Vec9 gF, gD;
  Eigen::Matrix3d cof;
  cof.row(0) = j.row(1).cross(j.row(2));
  cof.row(1) = j.row(2).cross(j.row(0));
  cof.row(2) = j.row(0).cross(j.row(1));
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) {
      gF[3 * k + l] = 2 * j(k, l);
      gD[3 * k + l] = cof(k, l);
    }
  grad = gf * gF + gd * gD;
  Mat9 hd = Mat9::Zero();
  auto levi = [](int a, int b, int c) { return (a - b) * (b - c) * (c - a) / 2; };
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) {
      if (r == s) continue;
      const int t = 3 - r - s;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          if (a == b) continue;
          hd(3 * r + a, 3 * s + b) = levi(r, s, t) * levi(a, b, 3 - a - b) * j(t, 3 - a - b);
        }
    }
  hess = 2 * gf * Mat9::Identity() + gd * hd + gfd * (gF * gD.transpose() + gD * gF.transpose()) +
         gdd * gD * gD.transpose();
  Eigen::SelfAdjointEigenSolver<Mat9> es(hess);
  Vec9 ev = es.eigenvalues();
  for (int i = 0; i < 9; ++i) ev[i] = std::max(ev[i], 0.0);
  hess = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

struct Problem {
  const SimplexSet& s;
  const AffineMap& map;
  std::vector<char> forced;
  std::vector<double> w;

  void eval(const std::vector<double>& y, std::vector<double>& x) const {
    const std::size_t rows = map.constant.size();
    x.resize(rows);
    for (std::size_t r = 0; r < rows; ++r) {
      double v = map.constant[r];
      for (std::size_t k = map.row_begin[r]; k < map.row_begin[r + 1]; ++k)
        v += map.coef[k] * y[map.col[k]];
      x[r] = v;
    }
  }
  Eigen::Matrix3d jacobian(int t, const std::vector<double>& x) const {
    Eigen::Matrix3d e;
    const auto& v = s.tets[t];
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) e(k, c) = x[3 * v[c + 1] + k] - x[3 * v[0] + k];
    Eigen::Matrix3d r;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) r(k, c) = s.ref_inv[t][3 * c + k];
    return e * r;
  }
  double energy(const std::vector<double>& x, double eps, double theta) const {
    double e = 0;
    for (std::size_t t = 0; t < s.tets.size(); ++t)
      if (!forced[t]) e += w[t] * energy_of(jacobian(static_cast<int>(t), x), eps, theta);
    return e;
  }
  double min_det(const std::vector<double>& x, int* bad, double margin) const {
    double m = std::numeric_limits<double>::infinity();
    int b = 0;
    for (std::size_t t = 0; t < s.tets.size(); ++t) {
      if (forced[t]) continue;
      const double d = jacobian(static_cast<int>(t), x).determinant();
      if (!std::isfinite(d)) {
        m = -std::numeric_limits<double>::infinity();
        ++b;
        continue;
      }
      m = std::min(m, d);
      b += !(d > margin);
    }
    if (bad) *bad = b;
    return m;
  }
};

}  // namespace

AffineMap AffineMap::identity(int n_points) {
  AffineMap m;
  m.n_unknowns = 3 * n_points;
  m.row_begin.resize(3 * static_cast<std::size_t>(n_points) + 1);
  for (int r = 0; r <= 3 * n_points; ++r) m.row_begin[r] = r;
  m.col.resize(3 * static_cast<std::size_t>(n_points));
  for (int r = 0; r < 3 * n_points; ++r) m.col[r] = r;
  m.coef.assign(3 * static_cast<std::size_t>(n_points), 1.0);
  m.constant.assign(3 * static_cast<std::size_t>(n_points), 0.0);
  return m;
}

UntangleReport untangle(const SimplexSet& simplices, const AffineMap& map, std::vector<double>& y,
                        const UntangleOptions& o) {
  Stopwatch clock;
  UntangleReport rep;
  const int nt = static_cast<int>(simplices.tets.size());
  const int n = map.n_unknowns;
  Problem pb{simplices, map, std::vector<char>(nt, 1), {}};
  pb.w = simplices.weight.empty() ? std::vector<double>(nt, 1.0) : simplices.weight;
  for (int t = 0; t < nt; ++t)
    for (int v : simplices.tets[t])
      for (int k = 0; k < 3; ++k)
        if (map.row_begin[3 * v + k] != map.row_begin[3 * v + k + 1]) pb.forced[t] = 0;
  for (int t = 0; t < nt; ++t) rep.forced += pb.forced[t];
  std::vector<double> x, yt(n), xt;
  pb.eval(y, x);
  int bad = 0;
  rep.min_det_before = rep.min_det = pb.min_det(x, &bad, o.min_det);
  rep.inverted_before = rep.inverted = bad;
  if (n == 0 || nt == rep.forced) {
    rep.untangled = bad == 0;
    rep.stop_reason = "nothing to move";
    return rep;
  }
  double eps = rep.min_det > 0 ? 1e-3 : std::max(1.0, -2 * rep.min_det);
  double prev = std::numeric_limits<double>::infinity();
  int stalled = 0, best_bad = bad;
  for (int outer = 0; outer < o.max_outer; ++outer) {
    if (o.time_limit_seconds > 0 && clock.seconds() > o.time_limit_seconds) {
      rep.stop_reason = "time limit";
      break;
    }
    rep.eps_schedule.push_back(eps);
    ++rep.outer_iterations;
    double e = pb.energy(x, eps, o.theta);
    const double e_start = e;
    for (int step = 0; step < o.newton_steps; ++step) {
      std::vector<Eigen::Triplet<double>> trip;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      for (int t = 0; t < nt; ++t) {
        if (pb.forced[t]) continue;
        Vec9 gj;
        Mat9 hj;
        derivatives(pb.jacobian(t, x), eps, o.theta, gj, hj);
        double d[4][3];
        for (int l = 0; l < 3; ++l) {
          d[0][l] = 0;
          for (int m = 0; m < 3; ++m) {
            d[m + 1][l] = simplices.ref_inv[t][3 * l + m];
            d[0][l] -= d[m + 1][l];
          }
        }
        double gx[12], hx[12][12];
        for (int i = 0; i < 4; ++i)
          for (int k = 0; k < 3; ++k) {
            gx[3 * i + k] = 0;
            for (int l = 0; l < 3; ++l) gx[3 * i + k] += pb.w[t] * d[i][l] * gj(3 * k + l);
          }
        for (int i = 0; i < 4; ++i)
          for (int k = 0; k < 3; ++k)
            for (int jj = 0; jj < 4; ++jj)
              for (int kk = 0; kk < 3; ++kk) {
                double v = 0;
                for (int l = 0; l < 3; ++l)
                  for (int ll = 0; ll < 3; ++ll)
                    v += d[i][l] * hj(3 * k + l, 3 * kk + ll) * d[jj][ll];
                hx[3 * i + k][3 * jj + kk] = pb.w[t] * v;
              }
        const auto& tv = simplices.tets[t];
        for (int a = 0; a < 12; ++a) {
          const std::size_t ra = 3 * static_cast<std::size_t>(tv[a / 3]) + a % 3;
          for (std::size_t ka = map.row_begin[ra]; ka < map.row_begin[ra + 1]; ++ka) {
            g[map.col[ka]] += map.coef[ka] * gx[a];
            for (int b = 0; b < 12; ++b) {
              const std::size_t rb = 3 * static_cast<std::size_t>(tv[b / 3]) + b % 3;
              for (std::size_t kb = map.row_begin[rb]; kb < map.row_begin[rb + 1]; ++kb)
                trip.emplace_back(map.col[ka], map.col[kb], map.coef[ka] * map.coef[kb] * hx[a][b]);
            }
          }
        }
      }
      Eigen::SparseMatrix<double> h(n, n);
      h.setFromTriplets(trip.begin(), trip.end());
      double tr = 0;
      for (int i = 0; i < n; ++i) tr += h.coeff(i, i);
      const double shift = 1e-9 * tr / n + 1e-300;
      for (int i = 0; i < n; ++i) h.coeffRef(i, i) += shift;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(h);
      if (solver.info() != Eigen::Success) break;
      const Eigen::VectorXd dir = solver.solve(-g);
      if (!dir.allFinite()) break;
      const double slope = g.dot(dir);
      if (!(slope < 0) || -slope < 1e-14 * std::fabs(e)) break;
      const bool keep_positive = rep.inverted == 0;
      bool accepted = false;
      double alpha = 1;
      for (int ls = 0; ls < 40 && !accepted; ++ls, alpha *= 0.5) {
        for (int i = 0; i < n; ++i) yt[i] = y[i] + alpha * dir[i];
        pb.eval(yt, xt);
        int bt = 0;
        if (keep_positive) {
          pb.min_det(xt, &bt, o.min_det);
          if (bt > 0) continue;
        }
        const double et = pb.energy(xt, eps, o.theta);
        if (std::isfinite(et) && et <= e + 1e-4 * alpha * slope) {
          accepted = true;
          y.swap(yt);
          x.swap(xt);
          e = et;
        }
      }
      ++rep.newton_iterations;
      rep.min_det = pb.min_det(x, &bad, o.min_det);
      rep.inverted = bad;
      if (!accepted) break;
    }
    // Garanzha et al.'s eps rule.
    const double sigma = std::max(1 - e / e_start, 0.1);
    const double mu = (1 - sigma) * chi(rep.min_det, eps).v;
    if (rep.min_det < mu) {
      eps = std::max(2 * std::sqrt(std::max(mu * (mu - rep.min_det), 0.0)), 1e-12);
    } else {
      eps = 1e-10;
    }
    if (rep.inverted == 0 &&
        (!o.improve_after_untangled || std::fabs(prev - e) < 1e-5 * std::fabs(e))) {
      rep.stop_reason = o.improve_after_untangled ? "untangled+converged" : "untangled";
      break;
    }
    prev = e;
    if (rep.inverted < best_bad) {
      best_bad = rep.inverted;
      stalled = 0;
    } else if (rep.inverted > 0 && ++stalled >= o.stall_rounds) {
      rep.stop_reason = "stalled";
      break;
    }
  }
  if (rep.stop_reason.empty()) rep.stop_reason = "iteration limit";
  rep.untangled = rep.inverted == 0;
  if (!rep.untangled) {
    for (int t = 0; t < nt; ++t)
      if (!pb.forced[t] && !(pb.jacobian(t, x).determinant() > o.min_det)) rep.stalled.push_back(t);
  }
  rep.seconds = clock.seconds();
  return rep;
}

}  // namespace hexquant
