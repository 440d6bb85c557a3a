// SPDX-License-Identifier: MIT
// The untangler: the analytic projected Hessian, the CHOLMOD wrapper, and untangling of scrambled
// tet meshes with fixed boundary (every tet positive in the end, decided by the exact orient3d),
// monotone energy per eps, no re-inversion once untangled, determinism, and the reporting of
// forced and infeasible (stalled) simplices.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <algorithm>

#include <Eigen/Dense>
#include <chrono>
#include <random>
#include <thread>

#include "core/predicates.h"
#include "untangle/energy.h"
#include "untangle/untangle.h"

namespace hexquant {
namespace {

using untangle_detail::Mat9;
using untangle_detail::ProjectedHessian;
using untangle_detail::Vec9;

Eigen::Matrix3d random_matrix(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = u(rng);
  return m;
}

TEST(UntangleEnergy, GradientAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d j = random_matrix(rng, 1.5);  // about half are inverted
    const double eps = trial % 2 ? 0.3 : 1e-2;
    Vec9 g;
    ProjectedHessian ph;
    untangle_detail::f_eps_derivatives(j, eps, 0.5, 0.0, g, ph);
    const Mat9 h = untangle_detail::f_eps_hessian(j, eps, 0.5);
    const double step = 1e-6;
    for (int i = 0; i < 9; ++i) {
      Eigen::Matrix3d jp = j, jm = j;
      jp(i / 3, i % 3) += step;
      jm(i / 3, i % 3) -= step;
      const double fd =
          (untangle_detail::f_eps(jp, eps, 0.5) - untangle_detail::f_eps(jm, eps, 0.5)) /
          (2 * step);
      EXPECT_NEAR(g[i], fd, 1e-5 * (1 + std::fabs(fd)));
      Vec9 gp, gm;
      ProjectedHessian dummy;
      untangle_detail::f_eps_derivatives(jp, eps, 0.5, 0.0, gp, dummy);
      untangle_detail::f_eps_derivatives(jm, eps, 0.5, 0.0, gm, dummy);
      const Vec9 col = (gp - gm) / (2 * step);
      for (int k = 0; k < 9; ++k) EXPECT_NEAR(h(k, i), col[k], 1e-4 * (1 + h.col(i).norm()));
    }
  }
}

TEST(UntangleEnergy, AnalyticEigensystemIsTheAbsProjectedHessian) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d j = random_matrix(rng, 2.0);
    if (trial % 7 == 0) j = Eigen::Matrix3d::Identity();  // repeated singular values
    if (trial % 11 == 0) j.col(2) = j.col(0);             // singular J
    const double eps = std::pow(10.0, -(trial % 5));
    const double delta = trial % 3 == 0 ? 1e-3 : 0.0;  // barrier shifted to det = delta
    Vec9 g;
    ProjectedHessian ph;
    untangle_detail::f_eps_derivatives(j, eps, 0.5, delta, g, ph);
    Mat9 analytic = Mat9::Zero();
    for (int m = 0; m < 9; ++m) {
      EXPECT_GE(ph.lambda[m], 0.0);
      Vec9 v;
      for (int i = 0; i < 9; ++i) v[i] = ph.mode[m](i / 3, i % 3);
      EXPECT_NEAR(v.norm(), 1.0, 1e-9);
      analytic += ph.lambda[m] * v * v.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Mat9> es(untangle_detail::f_eps_hessian(j, eps, 0.5, delta));
    Vec9 ev = es.eigenvalues().cwiseAbs();  // the abs projection
    const Mat9 numeric = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    EXPECT_LE((analytic - numeric).norm(), 1e-8 * (1 + numeric.norm())) << "trial " << trial;
  }
}

TEST(SpdSolver, EmptySystemIsTrivial) {
  SpdSolver solver;
  SpdSolver::Matrix a(0, 0);
  a.makeCompressed();
  ASSERT_TRUE(solver.factorize(a)) << solver.error();
  Eigen::VectorXd x;
  EXPECT_TRUE(solver.solve(Eigen::VectorXd(0), x));
  EXPECT_EQ(x.size(), 0);
}

TEST(SpdSolver, SolvesAndReusesThePattern) {
  const int n = 50;
  SpdSolver::Matrix a(n, n);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 4.0);
    if (i + 1 < n) t.emplace_back(i + 1, i, -1.0);  // lower triangle only
  }
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  SpdSolver solver;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1, 2);
  for (double scale : {1.0, 3.0}) {  // second round: same pattern, new values
    SpdSolver::Matrix as = scale * a;
    ASSERT_TRUE(solver.factorize(as)) << solver.error();
    Eigen::VectorXd x;
    ASSERT_TRUE(solver.solve(b, x)) << solver.error();
    const Eigen::MatrixXd full = Eigen::MatrixXd(as).selfadjointView<Eigen::Lower>();
    EXPECT_LE((full * x - b).norm(), 1e-12 * b.norm());
  }
}

TEST(SpdSolver, FailuresAreReportedAndNothingIsPrinted) {
  SpdSolver::Matrix a(2, 2);
  std::vector<Eigen::Triplet<double>> t{{0, 0, 1.0}, {1, 0, 2.0}, {1, 1, 1.0}};  // indefinite
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  SpdSolver solver;
  testing::internal::CaptureStdout();
  const bool ok = solver.factorize(a);
  Eigen::VectorXd x;
  const bool solved = solver.solve(Eigen::VectorXd::Ones(2), x);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_FALSE(ok);
  EXPECT_FALSE(solved);
  EXPECT_FALSE(solver.error().empty());
  EXPECT_EQ(out, "");
  SpdSolver::Matrix r(2, 3);
  r.makeCompressed();
  EXPECT_FALSE(solver.factorize(r));
}

// ---------------------------------------------------------------------------------------------
// A structured tet mesh of the cube [0, n]^3: n^3 cubes, 6 tets each (Freudenthal), positive.

struct Grid {
  int n = 0;
  std::vector<Eigen::Vector3d> p;
  std::vector<std::array<int, 4>> tets;
  std::vector<char> boundary;
  int vertex(int i, int j, int k) const { return i + (n + 1) * (j + (n + 1) * k); }
};

Grid make_grid(int n) {
  Grid g;
  g.n = n;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        g.p.emplace_back(i, j, k);
        g.boundary.push_back(i == 0 || j == 0 || k == 0 || i == n || j == n || k == n);
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& pm : perms) {
          int c[3] = {i, j, k};
          std::array<int, 4> t;
          t[0] = g.vertex(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[pm[s]];
            t[s + 1] = g.vertex(c[0], c[1], c[2]);
          }
          const Eigen::Vector3d a = g.p[t[0]];
          Eigen::Matrix3d e;
          for (int s = 0; s < 3; ++s) e.col(s) = g.p[t[s + 1]] - a;
          if (e.determinant() < 0) std::swap(t[1], t[2]);
          g.tets.push_back(t);
        }
  return g;
}

SimplexSet ideal_simplices(const Grid& g) {
  SimplexSet s;
  for (const auto& t : g.tets) s.add(t, {g.p[t[0]], g.p[t[1]], g.p[t[2]], g.p[t[3]]});
  return s;
}

std::vector<double> flatten(const std::vector<Eigen::Vector3d>& p) {
  std::vector<double> x;
  for (const auto& v : p) x.insert(x.end(), {v[0], v[1], v[2]});
  return x;
}

// Interior vertices moved: `uniform` = anywhere in the box, else by up to `amplitude`.
std::vector<double> scrambled(const Grid& g, unsigned seed, double amplitude, bool uniform) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> box(0, g.n), d(-amplitude, amplitude);
  std::vector<Eigen::Vector3d> p = g.p;
  for (std::size_t v = 0; v < p.size(); ++v) {
    if (g.boundary[v]) continue;
    for (int k = 0; k < 3; ++k) p[v][k] = uniform ? box(rng) : p[v][k] + d(rng);
  }
  return flatten(p);
}

int exact_non_positive(const Grid& g, const std::vector<double>& x) {
  int bad = 0;
  for (const auto& t : g.tets) {
    Vec3d q[4];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) q[i][k] = x[3 * t[i] + k];
    bad += orient3d(q[0], q[1], q[2], q[3]) != Sign::Positive;
  }
  return bad;
}

void expect_monotone_rounds(const UntangleReport& r) {
  bool untangled = false;
  for (const UntangleRound& round : r.rounds) {
    EXPECT_LE(round.energy_end, round.energy_start) << "eps " << round.eps;
    if (untangled) {
      EXPECT_EQ(round.inverted, 0) << "a positive simplex inverted again";
    }
    untangled = untangled || round.inverted == 0;
  }
  EXPECT_EQ(r.eps_schedule.size(), r.rounds.size());
}

TEST(Untangle, ScrambledInteriorsComeBackPositive) {
  const Grid g = make_grid(4);
  const SimplexSet s = ideal_simplices(g);
  const AffineMap map = AffineMap::with_fixed_points(g.boundary, flatten(g.p));
  int tangled_cases = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const bool uniform = seed > 3;
    const std::vector<double> x0 = scrambled(g, seed, 0.9, uniform);
    std::vector<double> y;
    for (int v = 0; v < static_cast<int>(g.p.size()); ++v)
      if (!g.boundary[v]) y.insert(y.end(), {x0[3 * v], x0[3 * v + 1], x0[3 * v + 2]});
    const int before = exact_non_positive(g, x0);
    tangled_cases += before > 0;
    const UntangleReport r = untangle(s, map, y);
    std::vector<double> x;
    map.eval(y, x);
    EXPECT_TRUE(r.untangled) << "seed " << seed << ": " << r.stop_reason << ", " << r.inverted
                             << " of " << before << " still inverted";
    EXPECT_EQ(exact_non_positive(g, x), 0) << "seed " << seed;
    EXPECT_EQ(r.inverted_before, before) << "seed " << seed;
    EXPECT_GT(r.forced, 0);  // the grid's corner tets have four boundary vertices
    EXPECT_EQ(r.forced_inverted, 0);
    EXPECT_TRUE(r.stalled.empty());
    EXPECT_EQ(r.stop_reason, "untangled+converged");
    expect_monotone_rounds(r);
    for (int v = 0; v < static_cast<int>(g.p.size()); ++v)  // the boundary did not move
      if (g.boundary[v]) {
        for (int k = 0; k < 3; ++k) EXPECT_EQ(x[3 * v + k], g.p[v][k]);
      }
  }
  EXPECT_EQ(tangled_cases, 6) << "every start must be tangled for the test to mean anything";
}

// A caller's shared budget (should_stop) ends the run between Newton steps: the report says
// "budget", counts what is still inverted and never claims untangled.
TEST(Untangle, ACallersBudgetStopsTheRun) {
  const Grid g = make_grid(4);
  const SimplexSet s = ideal_simplices(g);
  const AffineMap map = AffineMap::with_fixed_points(g.boundary, flatten(g.p));
  const std::vector<double> x0 = scrambled(g, 2, 0.9, false);
  const int before = exact_non_positive(g, x0);
  ASSERT_GT(before, 0);
  for (int allowed : {0, 3}) {
    std::vector<double> y;
    for (int v = 0; v < static_cast<int>(g.p.size()); ++v)
      if (!g.boundary[v]) y.insert(y.end(), {x0[3 * v], x0[3 * v + 1], x0[3 * v + 2]});
    UntangleOptions o;
    int polls = 0;
    o.should_stop = [&] { return ++polls > allowed; };
    const UntangleReport r = untangle(s, map, y, o);
    std::vector<double> x;
    map.eval(y, x);
    EXPECT_EQ(r.stop_reason, "budget") << allowed;
    EXPECT_LE(r.newton_iterations, allowed);
    EXPECT_EQ(r.inverted, exact_non_positive(g, x)) << allowed;
    EXPECT_EQ(r.untangled, r.inverted == 0);
    if (allowed == 0) {
      EXPECT_EQ(r.inverted, before);
    }
  }
}

// time_limit_seconds is a CPU-time budget: waiting (here a should_stop callback that sleeps
// before every Newton step, as a loaded machine would make the run wait) does not use it
// up, so the run ends the way it would on an idle machine although its wall time exceeds the
// limit many times. A limit the run's own work exceeds still stops it ("time limit").
TEST(Untangle, TheTimeLimitIsCpuTimeNotWallTime) {
  const Grid g = make_grid(4);
  const SimplexSet s = ideal_simplices(g);
  const AffineMap map = AffineMap::with_fixed_points(g.boundary, flatten(g.p));
  const std::vector<double> x0 = scrambled(g, 2, 0.9, false);
  ASSERT_GT(exact_non_positive(g, x0), 0);
  auto start = [&] {
    std::vector<double> y;
    for (int v = 0; v < static_cast<int>(g.p.size()); ++v)
      if (!g.boundary[v]) y.insert(y.end(), {x0[3 * v], x0[3 * v + 1], x0[3 * v + 2]});
    return y;
  };
  std::vector<double> free_run = start();
  const UntangleReport unlimited = untangle(s, map, free_run, UntangleOptions{});
  ASSERT_EQ(unlimited.stop_reason, "untangled+converged");
  // The limit leaves the run's own work 4x room (whatever the build: Release or ASan), and the
  // waits add up to about 3x the limit, so only a wall-clock budget would stop the run.
  UntangleOptions o;
  o.time_limit_seconds = std::max(0.1, 4 * unlimited.cpu_seconds);
  const std::chrono::duration<double> wait(3 * o.time_limit_seconds /
                                           std::max(1, unlimited.newton_iterations));
  o.should_stop = [wait] {
    std::this_thread::sleep_for(wait);
    return false;
  };
  std::vector<double> y = start();
  const UntangleReport r = untangle(s, map, y, o);
  EXPECT_GT(r.seconds, 2 * o.time_limit_seconds) << "the waits must exceed the limit in wall time";
  EXPECT_LT(r.cpu_seconds, o.time_limit_seconds);
  EXPECT_EQ(r.stop_reason, unlimited.stop_reason);
  EXPECT_EQ(r.newton_iterations, unlimited.newton_iterations);
  EXPECT_EQ(y, free_run);  // deterministic: the same result as without waits
  // The work itself is measured: a limit below it stops the run.
  UntangleOptions tiny;
  tiny.time_limit_seconds = 1e-9;
  std::vector<double> y2 = start();
  const UntangleReport stopped = untangle(s, map, y2, tiny);
  EXPECT_EQ(stopped.stop_reason, "time limit");
  EXPECT_LT(stopped.newton_iterations, unlimited.newton_iterations);
}

TEST(Untangle, AValidStartStaysValidWhileImproving) {
  const Grid g = make_grid(3);
  const SimplexSet s = ideal_simplices(g);
  const AffineMap map = AffineMap::with_fixed_points(g.boundary, flatten(g.p));
  std::vector<double> x0 = scrambled(g, 9, 0.15, false);
  ASSERT_EQ(exact_non_positive(g, x0), 0);
  std::vector<double> y;
  for (int v = 0; v < static_cast<int>(g.p.size()); ++v)
    if (!g.boundary[v]) y.insert(y.end(), {x0[3 * v], x0[3 * v + 1], x0[3 * v + 2]});
  const UntangleReport r = untangle(s, map, y);
  EXPECT_TRUE(r.untangled);
  EXPECT_EQ(r.inverted_before, 0);
  ASSERT_FALSE(r.rounds.empty());
  for (const UntangleRound& round : r.rounds) EXPECT_EQ(round.inverted, 0);
  expect_monotone_rounds(r);
  // The grid itself is the minimizer: the interior returns to it.
  std::vector<double> x;
  map.eval(y, x);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], flatten(g.p)[i], 1e-3);
}

TEST(Untangle, DeterministicWhateverTheThreadCount) {
  const Grid g = make_grid(4);
  const SimplexSet s = ideal_simplices(g);
  const AffineMap map = AffineMap::with_fixed_points(g.boundary, flatten(g.p));
  const std::vector<double> x0 = scrambled(g, 4, 0.9, true);
  std::vector<double> y0;
  for (int v = 0; v < static_cast<int>(g.p.size()); ++v)
    if (!g.boundary[v]) y0.insert(y0.end(), {x0[3 * v], x0[3 * v + 1], x0[3 * v + 2]});
  std::vector<double> y1 = y0, y2 = y0;
  const UntangleReport r1 = untangle(s, map, y1);
  UntangleReport r2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    r2 = untangle(s, map, y2);
  }
  EXPECT_EQ(y1, y2);
  EXPECT_EQ(r1.newton_iterations, r2.newton_iterations);
}

TEST(Untangle, ForcedAndInfeasibleSimplicesAreReported) {
  // Points 0..4: a regular-ish base 0,1,2, apex 3 (fixed, below: tet (0,1,2,3) inverted and
  // forced), and a free apex 4 shared by two tets of opposite orientation over the same base
  // (0,1,2,4) and (0,2,1,4): no position of 4 makes both positive.
  const std::vector<Eigen::Vector3d> p = {
      {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}, {0.3, 0.3, 0.5}};
  const std::array<Eigen::Vector3d, 4> ideal = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                                Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
  SimplexSet s;
  s.add({0, 1, 2, 3}, ideal);
  s.add({0, 1, 2, 4}, ideal);
  s.add({0, 2, 1, 4}, ideal);
  std::vector<char> fixed = {1, 1, 1, 1, 0};
  const AffineMap map = AffineMap::with_fixed_points(fixed, flatten(p));
  std::vector<double> y = {p[4][0], p[4][1], p[4][2]};
  UntangleOptions opt;
  opt.stall_rounds = 10;
  const UntangleReport r = untangle(s, map, y, opt);
  EXPECT_EQ(r.forced, 1);
  EXPECT_EQ(r.forced_inverted, 1);
  EXPECT_FALSE(r.untangled);
  EXPECT_EQ(r.stop_reason, "stalled");
  ASSERT_EQ(r.stalled.size(), 1u);
  EXPECT_TRUE(r.stalled[0] == 1 || r.stalled[0] == 2);
  EXPECT_EQ(r.inverted, 1);
  expect_monotone_rounds(r);

  // Only the forced tet: nothing can move; it is reported, never counted as movable.
  SimplexSet only;
  only.add({0, 1, 2, 3}, ideal);
  std::vector<double> none;
  const AffineMap all_fixed = AffineMap::with_fixed_points({1, 1, 1, 1, 1}, flatten(p));
  const UntangleReport f = untangle(only, all_fixed, none);
  EXPECT_EQ(f.forced, 1);
  EXPECT_EQ(f.forced_inverted, 1);
  EXPECT_EQ(f.inverted, 0);
  EXPECT_EQ(f.stop_reason, "no movable simplex");
}

TEST(Untangle, ReducedVariablesKeepTheirConstraints) {
  // Every interior vertex of the grid constrained to the plane z = its original height (one
  // unknown per x and y only), plus a shared unknown that moves two vertices together: the
  // untangled map satisfies every affine relation exactly because only y moves.
  const Grid g = make_grid(3);
  const SimplexSet s = ideal_simplices(g);
  AffineMap map;
  map.row_begin.push_back(0);
  const int tied_a = g.vertex(1, 1, 1), tied_b = g.vertex(2, 1, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-0.8, 0.8);
  std::vector<double> y;
  int shared = -1;
  for (int v = 0; v < static_cast<int>(g.p.size()); ++v)
    for (int k = 0; k < 3; ++k) {
      double c = g.p[v][k];
      if (!g.boundary[v] && k < 2) {
        c = 0;
        if (k == 1 && v == tied_b) {  // a and b have the same y: one unknown for both
          map.col.push_back(shared);
        } else {
          if (k == 1 && v == tied_a) shared = map.n_unknowns;
          map.col.push_back(map.n_unknowns++);
          y.push_back(g.p[v][k] + d(rng));
        }
        map.coef.push_back(1.0);
      }
      map.constant.push_back(c);
      map.row_begin.push_back(map.col.size());
    }
  std::vector<double> x;
  map.eval(y, x);
  ASSERT_GT(exact_non_positive(g, x), 0);
  const UntangleReport r = untangle(s, map, y);
  map.eval(y, x);
  EXPECT_TRUE(r.untangled) << r.stop_reason;
  EXPECT_EQ(exact_non_positive(g, x), 0);
  EXPECT_EQ(x[3 * tied_b + 1] - x[3 * tied_a + 1], 0.0);
  for (int v = 0; v < static_cast<int>(g.p.size()); ++v) EXPECT_EQ(x[3 * v + 2], g.p[v][2]);
}

TEST(Untangle, RejectsMalformedInput) {
  const Grid g = make_grid(3);
  const SimplexSet s = ideal_simplices(g);
  const AffineMap map = AffineMap::with_fixed_points(g.boundary, flatten(g.p));
  std::vector<double> y(3);  // wrong size
  EXPECT_EQ(untangle(s, map, y).stop_reason.rfind("invalid input", 0), 0u);
}

}  // namespace
}  // namespace hexquant
