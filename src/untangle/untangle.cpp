// SPDX-License-Identifier: MIT
// Garanzha et al. 2021 eps-continuation with projected Newton (see untangle.h for the method).
#include "untangle/untangle.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "untangle/assembly.h"
#include "untangle/energy.h"

namespace hexquant {

void AffineMap::eval(const std::vector<double>& y, std::vector<double>& x) const {
  const std::size_t n = constant.size();
  x.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t v = r.begin(); v < r.end(); ++v) {
                        double s = constant[v];
                        for (std::size_t e = row_begin[v]; e < row_begin[v + 1]; ++e)
                          s += coef[e] * y[col[e]];
                        x[v] = s;
                      }
                    });
}

AffineMap AffineMap::identity(int n_points) {
  return with_fixed_points({}, std::vector<double>(3 * static_cast<std::size_t>(n_points), 0.0));
}

AffineMap AffineMap::with_fixed_points(const std::vector<char>& fixed,
                                       const std::vector<double>& x) {
  AffineMap m;
  const std::size_t rows = x.size();
  m.row_begin.assign(rows + 1, 0);
  m.constant.assign(rows, 0.0);
  for (std::size_t r = 0; r < rows; ++r) {
    if (!fixed.empty() && fixed[r / 3]) {
      m.constant[r] = x[r];
    } else {
      m.col.push_back(m.n_unknowns++);
      m.coef.push_back(1.0);
    }
    m.row_begin[r + 1] = m.col.size();
  }
  return m;
}

void SimplexSet::add(const std::array<int, 4>& tet, const std::array<Eigen::Vector3d, 4>& reference,
                     double w) {
  Eigen::Matrix3d e;
  for (int c = 0; c < 3; ++c) e.col(c) = reference[c + 1] - reference[0];
  const Eigen::Matrix3d inv = e.inverse();
  std::array<double, 9> r;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) r[k + 3 * c] = inv(k, c);
  if (w >= 0 && weight.empty()) weight.assign(tets.size(), 1.0);
  tets.push_back(tet);
  ref_inv.push_back(r);
  if (!weight.empty()) weight.push_back(w >= 0 ? w : 1.0);
}

namespace {

using namespace untangle_detail;

// eps0 in units of the relative det (the target has det 1). The reference code starts at 1 on a
// rescaled model; from the inverted quadratic solves of the integer-grid map 1 lets the first
// round settle into a smooth but folded minimizer, 0.1 keeps the folds penalized from the start
// (all 38 dev files untangle in 2-4 rounds with 0.1; one stalls with 1).
constexpr double kEpsStart = 0.1;
constexpr double kEpsFloor = 1e-10;  // the reference implementation's "untangled" eps
// Safeguard on the sigma/mu rule: a start far from the barrier's regime (inverted slivers with
// astronomically large f_eps) makes 1 - E_end / E_start ~ 1 and would shrink eps by orders of
// magnitude in one round; sigma <= 1/2 lets chi(D_min) shrink by at most half per round.
constexpr double kSigmaMax = 0.5;
constexpr double kArmijo = 1e-4;

// Per simplex: B (4x3, row i at 3i) with J = sum_i x_i B_i^T (B_0 = -B_1 - B_2 - B_3).
struct Prepared {
  std::vector<std::array<double, 12>> b;
  std::vector<double> w;    // normalized weight of the active simplices
  std::vector<int> active;  // simplices with a movable corner coordinate (energy terms)
  std::vector<char> state;  // 1 active, 0 forced, -1 skipped
};

Prepared prepare(const SimplexSet& s, const AffineMap& map) {
  Prepared p;
  const int nt = s.size();
  p.b.resize(nt);
  p.w.assign(nt, 0.0);
  p.state.assign(nt, 0);
  double wsum = 0;
  for (int t = 0; t < nt; ++t) {
    const auto& r = s.ref_inv[t];
    bool finite = true;
    for (double v : r) finite = finite && std::isfinite(v);
    for (int l = 0; l < 3; ++l) {
      double sum = 0;
      for (int i = 1; i <= 3; ++i) {
        p.b[t][3 * i + l] = r[(i - 1) + 3 * l];
        sum += r[(i - 1) + 3 * l];
      }
      p.b[t][l] = -sum;
    }
    const double w = s.weight.empty() ? 1.0 : s.weight[t];
    if (!finite || !(w >= 0) || !std::isfinite(w)) {
      p.state[t] = -1;
      continue;
    }
    bool movable = false;
    for (int i = 0; i < 4 && !movable; ++i)
      for (int k = 0; k < 3 && !movable; ++k) {
        const std::size_t row = 3 * static_cast<std::size_t>(s.tets[t][i]) + k;
        movable = map.row_begin[row] != map.row_begin[row + 1];
      }
    if (!movable) continue;
    p.state[t] = 1;
    p.active.push_back(t);
    p.w[t] = w;
    wsum += w;
  }
  if (wsum > 0)
    for (int t : p.active) p.w[t] /= wsum;
  return p;
}

// J_t from the point coordinates, differences first (targets may be slivers with huge B).
Eigen::Matrix3d jacobian(const SimplexSet& s, const Prepared& p, int t,
                         const std::vector<double>& x) {
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  const auto& tet = s.tets[t];
  const auto& b = p.b[t];
  for (int i = 1; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      const double d =
          x[3 * static_cast<std::size_t>(tet[i]) + k] - x[3 * static_cast<std::size_t>(tet[0]) + k];
      for (int l = 0; l < 3; ++l) j(k, l) += d * b[3 * i + l];
    }
  return j;
}

struct Stats {
  double energy = 0;
  double min_det = std::numeric_limits<double>::infinity();
  int inverted = 0;
};

// Energy and the orientation statistics of the active simplices; deterministic reduction.
Stats evaluate(const SimplexSet& s, const Prepared& p, const std::vector<double>& x, double eps,
               double theta, double min_det) {
  const int na = static_cast<int>(p.active.size());
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<int>(0, na, 1024), Stats{},
      [&](const tbb::blocked_range<int>& r, Stats st) {
        for (int k = r.begin(); k < r.end(); ++k) {
          const int t = p.active[k];
          const Eigen::Matrix3d j = jacobian(s, p, t, x);
          const double d = j.determinant();
          st.energy += p.w[t] * f_eps(j, eps, theta, min_det);
          if (!std::isfinite(d)) {
            st.min_det = -std::numeric_limits<double>::infinity();
            ++st.inverted;
            continue;
          }
          st.min_det = std::min(st.min_det, d);
          st.inverted += !(d > min_det);
        }
        return st;
      },
      [](Stats a, const Stats& b) {
        a.energy += b.energy;
        a.min_det = std::min(a.min_det, b.min_det);
        a.inverted += b.inverted;
        return a;
      });
}

// The per-simplex gradient and PSD Hessian in the 12 corner coordinates (index 3i + k):
// with v_m = vec(Q_m B^T) (12-vector), h = w sum_m lambda_m v_m v_m^T and g = w vec(G B^T).
void local_derivatives(const SimplexSet& s, const Prepared& p, const std::vector<double>& x,
                       double eps, double theta, double delta, int t, Mat12& h, Vec12& g) {
  const Eigen::Matrix3d j = jacobian(s, p, t, x);
  Vec9 gj;
  ProjectedHessian ph;
  f_eps_derivatives(j, eps, theta, delta, gj, ph);
  const auto& b = p.b[t];
  const double w = p.w[t];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      g[3 * i + k] =
          w * (gj[3 * k] * b[3 * i] + gj[3 * k + 1] * b[3 * i + 1] + gj[3 * k + 2] * b[3 * i + 2]);
  for (int m = 0; m < 9; ++m) {
    const double lambda = w * ph.lambda[m];
    if (!(lambda > 0)) continue;
    const Eigen::Matrix3d& q = ph.mode[m];
    Vec12 v;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k)
        v[3 * i + k] = q(k, 0) * b[3 * i] + q(k, 1) * b[3 * i + 1] + q(k, 2) * b[3 * i + 2];
    h.selfadjointView<Eigen::Lower>().rankUpdate(v, lambda);
  }
  h.triangularView<Eigen::StrictlyUpper>() = h.transpose();
}

struct Run {
  const SimplexSet& s;
  const AffineMap& map;
  const UntangleOptions& opt;
  Prepared p;
  UntangleReport& report;
  Stopwatch clock;
  CpuStopwatch cpu;  // the budget's clock: load-independent
  std::vector<double> x, yt, xt;

  bool out_of_time() const {
    return (opt.time_limit_seconds > 0 && cpu.seconds() > opt.time_limit_seconds) ||
           (opt.should_stop && opt.should_stop());
  }
  const char* why_out_of_time() const {
    return opt.should_stop && opt.should_stop() ? "budget" : "time limit";
  }
};

enum class Step { Accepted, Converged, NoDecrease, SolverFailed };

// One projected Newton step at eps.
Step newton_step(Run& run, ReducedAssembler& assembler, SpdSolver& solver, bool& analyzed,
                 std::vector<double>& y, Stats& st, double eps) {
  const double theta = run.opt.theta;
  assembler.assemble([&](int t, Mat12& h, Vec12& g) {
    local_derivatives(run.s, run.p, run.x, eps, theta, run.opt.min_det, t, h, g);
  });
  const int n = assembler.n();
  const Eigen::VectorXd& grad = assembler.gradient();
  // The projected Hessian is only PSD (rigid motions, clamped modes): a small relative shift,
  // raised until CHOLMOD accepts the matrix.
  double shift = 1e-10 * std::max(assembler.mean_diagonal(), 1e-300), applied = 0;
  Eigen::VectorXd dir;
  for (int attempt = 0; attempt < 8 && dir.size() == 0; ++attempt, shift *= 100) {
    assembler.shift_diagonal(shift - applied);
    applied = shift;
    if (!solver.factorize(assembler.matrix(), !analyzed)) continue;
    analyzed = true;
    if (!solver.solve(-grad, dir)) dir.resize(0);
  }
  if (dir.size() != n) {
    run.report.stop_reason = "solver failed: " + solver.error();
    return Step::SolverFailed;
  }
  const double slope = grad.dot(dir);
  // Newton decrement lambda^2 / 2 = -slope / 2 estimates E - E*: the round's minimum is reached.
  if (!(slope < 0) || -0.5 * slope <= run.opt.newton_tolerance * std::fabs(st.energy))
    return Step::Converged;
  const bool keep_positive = st.inverted == 0;
  for (double alpha = 1; alpha > 1e-12; alpha *= 0.5) {
    for (int i = 0; i < n; ++i) run.yt[i] = y[i] + alpha * dir[i];
    run.map.eval(run.yt, run.xt);
    const Stats trial = evaluate(run.s, run.p, run.xt, eps, theta, run.opt.min_det);
    // Once every movable simplex is positive, none may become non-positive.
    if (keep_positive && trial.inverted > 0) continue;
    if (std::isfinite(trial.energy) && trial.energy <= st.energy + kArmijo * alpha * slope) {
      y.swap(run.yt);
      run.x.swap(run.xt);
      st = trial;
      return Step::Accepted;
    }
  }
  return Step::NoDecrease;
}

// Garanzha et al. 2021: sigma = max(1 - E_end / E_start, 0.1), mu = (1 - sigma) chi(D_min, eps),
// eps <- 2 sqrt(mu (mu - D_min)) (so that chi(D_min, eps_new) = mu) if D_min < mu, else tiny.
double next_eps(double eps, double e_start, double e_end, double d_min) {
  const double sigma = std::min(std::max(1 - e_end / e_start, 0.1), kSigmaMax);
  const double mu = (1 - sigma) * chi(d_min, eps).v;
  if (d_min < mu) return std::max(2 * std::sqrt(mu * (mu - d_min)), kEpsFloor);
  return kEpsFloor;
}

void finish_report(Run& run, const Stats& st) {
  UntangleReport& r = run.report;
  r.inverted = st.inverted;
  r.min_det = st.min_det;
  r.energy = st.energy;
  r.untangled = st.inverted == 0;
  r.stalled.clear();
  for (int t : run.p.active) {
    const double d = jacobian(run.s, run.p, t, run.x).determinant();
    if (!(d > run.opt.min_det)) r.stalled.push_back(t);
  }
  r.seconds = run.clock.seconds();
  r.cpu_seconds = run.cpu.seconds();
}

}  // namespace

UntangleReport untangle(const SimplexSet& simplices, const AffineMap& map, std::vector<double>& y,
                        const UntangleOptions& options) {
  UntangleReport report;
  const int nt = simplices.size();
  const std::size_t rows = map.constant.size();
  auto invalid = [&](const std::string& why) {
    report.stop_reason = "invalid input: " + why;
    return report;
  };
  if (static_cast<int>(y.size()) != map.n_unknowns) return invalid("y has the wrong size");
  if (map.row_begin.size() != rows + 1 || rows % 3 != 0) return invalid("malformed affine map");
  if (simplices.ref_inv.size() != simplices.tets.size() ||
      (!simplices.weight.empty() && simplices.weight.size() != simplices.tets.size()))
    return invalid("simplex arrays of different sizes");
  for (const auto& tet : simplices.tets)
    for (int v : tet)
      if (v < 0 || 3 * static_cast<std::size_t>(v) >= rows) return invalid("point out of range");
  for (int c : map.col)
    if (c < 0 || c >= map.n_unknowns) return invalid("unknown out of range");

  Run run{simplices, map, options, prepare(simplices, map), report, {}, {}, {}, {}, {}};
  for (int t = 0; t < nt; ++t) report.skipped += run.p.state[t] < 0;
  map.eval(y, run.x);
  for (int t = 0; t < nt; ++t) {
    if (run.p.state[t] != 0) continue;
    ++report.forced;
    report.forced_inverted +=
        !(jacobian(simplices, run.p, t, run.x).determinant() > options.min_det);
  }
  const double theta = options.theta;
  double eps = kEpsStart;
  Stats st = evaluate(simplices, run.p, run.x, eps, theta, options.min_det);
  report.inverted_before = st.inverted;
  report.min_det_before = st.min_det;
  if (st.inverted == 0) eps = kEpsFloor;  // already untangled: f_eps is a barrier
  if (run.p.active.empty() || map.n_unknowns == 0) {
    report.stop_reason = "no movable simplex";
    finish_report(run, st);
    return report;
  }
  run.yt.resize(y.size());
  ReducedAssembler assembler(simplices, map, run.p.active);
  SpdSolver solver;
  bool analyzed = false;
  int best_inverted = st.inverted, stall = 0;
  double best_min_det = st.min_det;
  st = evaluate(simplices, run.p, run.x, eps, theta, options.min_det);
  for (int outer = 0;; ++outer) {
    if (outer >= options.max_outer) {
      report.stop_reason = "max rounds";
      break;
    }
    if (run.out_of_time()) {
      report.stop_reason = run.why_out_of_time();
      break;
    }
    report.eps_schedule.push_back(eps);
    ++report.outer_iterations;
    const double e_start = st.energy;
    UntangleRound round{eps, e_start, e_start, st.min_det, st.inverted, 0};
    Step step = Step::Accepted;
    for (int k = 0; k < options.newton_steps && step == Step::Accepted && !run.out_of_time(); ++k) {
      ++report.newton_iterations;
      ++round.newton_steps;
      step = newton_step(run, assembler, solver, analyzed, y, st, eps);
    }
    round.energy_end = st.energy;
    round.min_det = st.min_det;
    round.inverted = st.inverted;
    report.rounds.push_back(round);
    if (step == Step::SolverFailed) break;  // stop_reason set by newton_step
    options.logger.verbose("untangle: round " + std::to_string(outer) + ": eps " +
                           std::to_string(eps) + ", energy " + std::to_string(st.energy) +
                           ", min det " + std::to_string(st.min_det) + ", " +
                           std::to_string(st.inverted) + " inverted");
    if (st.inverted == 0) {
      if (!options.improve_after_untangled) {
        report.stop_reason = "untangled";
        break;
      }
      if (std::fabs(e_start - st.energy) <= options.convergence * std::fabs(st.energy)) {
        report.stop_reason = "untangled+converged";
        break;
      }
    } else {
      // Progress: fewer inverted simplices or a clearly larger minimum det.
      const double tol = 1e-3 * std::fabs(best_min_det) + 1e-12;
      if (st.inverted < best_inverted || st.min_det > best_min_det + tol) {
        best_inverted = std::min(best_inverted, st.inverted);
        best_min_det = std::max(best_min_det, st.min_det);
        stall = 0;
      } else if (++stall >= options.stall_rounds) {
        report.stop_reason = "stalled";
        break;
      }
    }
    eps = next_eps(eps, e_start, st.energy, st.min_det - options.min_det);  // barrier at min_det
    st = evaluate(simplices, run.p, run.x, eps, theta, options.min_det);
  }
  finish_report(run, st);
  options.logger.verbose("untangle: " + report.stop_reason + " after " +
                         std::to_string(report.outer_iterations) + " rounds, " +
                         std::to_string(report.newton_iterations) + " Newton steps, " +
                         std::to_string(report.inverted) + " inverted");
  return report;
}

}  // namespace hexquant
