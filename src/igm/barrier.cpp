// SPDX-License-Identifier: MIT
// Foldover-free untangling (Garanzha, Kaporin, Kudryavtseva, Protais, Ray, Sokolov 2021) in the
// reduced variables: every linear constraint of the integer-grid map stays exact because only z
// moves (reparam.md §6.2). Projected Newton: per-tet Hessians projected to PSD in J-space.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "igm/numeric.h"

namespace hexquant::igm {
namespace {

constexpr double kTheta = 0.5;    // shape / volume balance of the reference implementation
constexpr double kMinEps = 1e-9;  // floor of the regularization e0

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

struct Chi {
  double v, d1, d2;  // chi(D, eps) and its first two derivatives in D
};

Chi chi(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  Chi c;
  if (d >= 0) {
    c.v = 0.5 * (d + r);
    c.d1 = 0.5 + 0.5 * d / r;
  } else {  // stable forms for D < 0
    c.v = eps * eps / (2 * (r - d));
    c.d1 = eps * eps / (2 * r * (r - d));
  }
  c.d2 = eps * eps / (2 * r * r * r);
  return c;
}


// f_eps(J) = (1 - theta) tr(J^T J) / chi^(2/3) + theta (D^2 + 1) / chi.
double energy_of(const Eigen::Matrix3d& j, double eps) {
  const double d = j.determinant();
  const Chi c = chi(d, eps);
  return (1 - kTheta) * j.squaredNorm() / std::cbrt(c.v * c.v) + kTheta * (d * d + 1) / c.v;
}

// Gradient and PSD-projected Hessian of f_eps with respect to vec(J) (index 3k + l).
void derivatives(const Eigen::Matrix3d& j, double eps, Vec9& grad, Mat9& hess) {
  const double d = j.determinant();
  const double f2 = j.squaredNorm();
  const Chi c = chi(d, eps);
  const double c23 = std::cbrt(c.v * c.v);  // chi^(2/3)
  const double gf = (1 - kTheta) / c23;
  const double gfd = -(2.0 / 3.0) * (1 - kTheta) * c.d1 / (c23 * c.v);
  const double gd = -(2.0 / 3.0) * (1 - kTheta) * f2 * c.d1 / (c23 * c.v) +
                    kTheta * (2 * d / c.v - (d * d + 1) * c.d1 / (c.v * c.v));
  const double gdd =
      (1 - kTheta) * f2 *
          ((10.0 / 9.0) * c.d1 * c.d1 / (c23 * c.v * c.v) - (2.0 / 3.0) * c.d2 / (c23 * c.v)) +
      kTheta * (2 / c.v - 4 * d * c.d1 / (c.v * c.v) - (d * d + 1) * c.d2 / (c.v * c.v) +
                2 * (d * d + 1) * c.d1 * c.d1 / (c.v * c.v * c.v));
  Vec9 gF, gD;
  Eigen::Matrix3d cof;  // d det / dJ
  cof.row(0) = j.row(1).cross(j.row(2));
  cof.row(1) = j.row(2).cross(j.row(0));
  cof.row(2) = j.row(0).cross(j.row(1));
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) {
      gF[3 * k + l] = 2 * j(k, l);
      gD[3 * k + l] = cof(k, l);
    }
  grad = gf * gF + gd * gD;
  // Hessian of det: d2 det / dJ_ra dJ_sb = eps(r,s,t) eps(a,b,c) J_tc for r != s, a != b.
  Mat9 hd = Mat9::Zero();
  auto levi = [](int a, int b, int c) { return (a - b) * (b - c) * (c - a) / 2; };
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) {
      if (r == s) continue;
      const int t = 3 - r - s;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          if (a == b) continue;
          const int cc = 3 - a - b;
          hd(3 * r + a, 3 * s + b) = levi(r, s, t) * levi(a, b, cc) * j(t, cc);
        }
    }
  hess = 2 * gf * Mat9::Identity() + gd * hd + gfd * (gF * gD.transpose() + gD * gF.transpose()) +
         gdd * gD * gD.transpose();
  Eigen::SelfAdjointEigenSolver<Mat9> es(hess);
  Vec9 ev = es.eigenvalues();
  for (int i = 0; i < 9; ++i) ev[i] = std::max(ev[i], 0.0);
  hess = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

BarrierOutcome untangle(const TetData& data, const ReducedMap& map, std::vector<double>& y,
                        const InjectivityOptions& options, const Logger& log) {
  const int nt = data.n_tets();
  const int n = map.n_active();
  // Every tet counts equally: f_eps is scale invariant (J is relative to the target), and the
  // seamless maps we get contain parametric slivers (relative volume 1e-8 and less) that a
  // volume weighting would leave without any barrier force.
  const std::vector<double> weight(nt, 1.0 / nt);
  // Tets whose corners do not depend on any active variable cannot move: they are left out of
  // the stopping test (a forced inversion is reported by the exact check, not chased here).
  std::vector<char> forced(nt, 1);
  for (int t = 0; t < nt; ++t)
    for (int v : data.var[t])
      if (map.begin(v) != map.end(v)) forced[t] = 0;

  auto energy = [&](const std::vector<double>& x, double eps) {
    double e = 0;
    for (int t = 0; t < nt; ++t)
      if (!forced[t]) e += weight[t] * energy_of(relative_jacobian(data, t, x), eps);
    return e;
  };
  auto min_det = [&](const std::vector<double>& x) {
    double m = std::numeric_limits<double>::infinity();
    for (int t = 0; t < nt; ++t) {
      if (forced[t]) continue;
      const double d = relative_jacobian(data, t, x).determinant();
      m = std::isfinite(d) ? std::min(m, d) : -std::numeric_limits<double>::infinity();
    }
    return m;
  };

  BarrierOutcome out;
  std::vector<double> x, yt(n), xt;
  map.eval(y, x);
  out.min_det = min_det(x);
  if (n == 0 || !(out.min_det < std::numeric_limits<double>::infinity())) return out;

  ReducedAssembler assembler(data, map, false);
  SpdSolver solver;
  bool analyzed = false;
  double e0 = 1e-3;
  int valid_since = -1, stalled = 0;
  double prev_energy = std::numeric_limits<double>::infinity(), best_dmin = out.min_det;
  auto count_bad = [&](const std::vector<double>& xv) {
    int b = 0;
    for (int t = 0; t < nt; ++t)
      if (!forced[t]) b += !(relative_jacobian(data, t, xv).determinant() > options.min_relative_det);
    return b;
  };
  int best_bad = count_bad(x);
  for (int outer = 0; outer < options.barrier_outer_iterations; ++outer) {
    const double dmin = out.min_det;
    const bool valid = dmin > options.min_relative_det;
    if (valid && valid_since < 0) valid_since = outer;
    const double eps = dmin > 0 ? e0 : std::sqrt(e0 * e0 + 0.04 * dmin * dmin);
    double e = energy(x, eps);
    // Stop once injective and converged (or a few outer iterations after becoming injective).
    if (valid && (std::fabs(prev_energy - e) < 1e-5 * std::fabs(e) || outer >= valid_since + 3))
      break;
    prev_energy = e;
    for (int step = 0; step < options.barrier_newton_steps; ++step) {
      assembler.assemble(
          [&](int t, Eigen::Matrix<double, 12, 12>& h, Eigen::Matrix<double, 12, 1>& g) {
            if (forced[t]) return;
            Vec9 gj;
            Mat9 hj;
            derivatives(relative_jacobian(data, t, x), eps, gj, hj);
            // g = B^T gj, h = B^T hj B with B(3k+l, 3i+k) = D(i, l), D = data.jac[t] (4x3):
            // per coordinate pair (k, k') the 4x4 block D H_kk' D^T (a third of the dense cost).
            const auto& d = data.jac[t];
            const double wt = weight[t];
            for (int i = 0; i < 4; ++i)
              for (int k = 0; k < 3; ++k)
                g(3 * i + k) = wt * (d[3 * i] * gj(3 * k) + d[3 * i + 1] * gj(3 * k + 1) +
                                     d[3 * i + 2] * gj(3 * k + 2));
            for (int k = 0; k < 3; ++k)
              for (int kk = 0; kk < 3; ++kk) {
                double tm[4][3];
                for (int i = 0; i < 4; ++i)
                  for (int l2 = 0; l2 < 3; ++l2)
                    tm[i][l2] = d[3 * i] * hj(3 * k, 3 * kk + l2) +
                                d[3 * i + 1] * hj(3 * k + 1, 3 * kk + l2) +
                                d[3 * i + 2] * hj(3 * k + 2, 3 * kk + l2);
                for (int i = 0; i < 4; ++i)
                  for (int j = 0; j < 4; ++j)
                    h(3 * i + k, 3 * j + kk) =
                        wt * (tm[i][0] * d[3 * j] + tm[i][1] * d[3 * j + 1] + tm[i][2] * d[3 * j + 2]);
              }
          },
          0.0);
      SpMat& h = assembler.matrix();
      double trace = 0;
      for (int i = 0; i < n; ++i) trace += h.coeff(i, i);
      double shift = 1e-9 * trace / n + 1e-300, applied = 0;
      Eigen::VectorXd dir;
      for (int attempt = 0; attempt < 6 && dir.size() == 0; ++attempt, shift *= 100) {
        for (int i = 0; i < n; ++i) h.coeffRef(i, i) += shift - applied;
        applied = shift;
        const bool ok = solver.factorize(h, !analyzed);
        analyzed = true;
        if (!ok) continue;
        dir = solver.solve(-assembler.vector());
        if (!dir.allFinite()) dir.resize(0);
      }
      if (dir.size() == 0) break;
      const double slope = assembler.vector().dot(dir);
      if (!(slope < 0) || -slope < 1e-12 * std::fabs(e)) break;  // Newton decrement ~ 0
      // Backtracking line search; once all tets are positive they stay positive.
      const bool keep_positive = out.min_det > 0;
      bool accepted = false;
      double alpha = 1;
      for (int ls = 0; ls < 40 && !accepted; ++ls, alpha *= 0.5) {
        for (int i = 0; i < n; ++i) yt[i] = y[i] + alpha * dir[i];
        map.eval(yt, xt);
        if (keep_positive && !(min_det(xt) > 0)) continue;
        const double et = energy(xt, eps);
        if (std::isfinite(et) && et <= e + 1e-4 * alpha * slope) {
          accepted = true;
          y.swap(yt);
          x.swap(xt);
          e = et;
        }
      }
      ++out.iterations;
      out.min_det = min_det(x);
      if (!accepted) break;
    }
    log.verbose("igm: barrier outer " + std::to_string(outer) + ": eps " + std::to_string(eps) +
                ", energy " + std::to_string(e) + ", min det " + std::to_string(out.min_det));
    // When neither the number of inverted tets nor the minimum determinant improves, the
    // minimizer of f_eps is slightly inverted (|D| < eps, where f_eps is no barrier yet):
    // sharpen eps; give up only when eps is at its floor (typically an infeasible assignment).
    const int bad = count_bad(x);
    if (bad < best_bad || out.min_det > best_dmin + std::max(0.01 * std::fabs(best_dmin), 1e-6)) {
      best_bad = std::min(best_bad, bad);
      best_dmin = std::max(best_dmin, out.min_det);
      stalled = 0;
    } else if (++stalled >= 3 && bad > 0) {
      if (e0 <= kMinEps) break;
      e0 = std::max(0.1 * e0, kMinEps);
      stalled = 0;
    }
    if (outer % 10 == 9) e0 = std::max(e0 / 2, kMinEps);
  }
  int n_forced = 0;
  for (int t = 0; t < nt; ++t) n_forced += forced[t];
  out.forced_tets = n_forced;
  return out;
}

}  // namespace hexquant::igm
