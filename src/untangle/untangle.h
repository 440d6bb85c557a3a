// SPDX-License-Identifier: MIT
// Stage: the foldover-free untangler of hexquant (Garanzha, Kaporin, Kudryavtseva, Protais, Ray,
// Sokolov 2021, "Foldover-free maps in 50 lines of code"; ../shared/docs/reparam.md §6.2 and
// hexopt.md §3.1), and the project's one sparse Cholesky wrapper (CHOLMOD).
//
// Requires: simplices (tets) with finite target shapes, an affine map from the unknowns y to the
//   point coordinates x = L y + c, and a start y (it may be tangled: inverted simplices are fine).
// Produces: y minimizing sum_t w_t f_eps(J_t) under Garanzha's eps-continuation, where
//   J_t = [x1-x0, x2-x0, x3-x0] * ref_inv_t and
//   f_eps(J) = (1 - theta) ||J||_F^2 / chi(det J, eps)^(2/3) + theta (det^2 J + 1) / chi(det J,
//   eps), chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2, and a report (rounds, Newton steps, the eps of
//   every round, why it stopped, the simplices still inverted). Nothing here is exact: callers
//   check the result with their own exact test.
//
// Method: projected Newton per round of fixed eps. The Hessian of f_eps is isotropic (a function
// of ||J||^2 and det J), so its eigen-system is analytic (Smith, de Goes, Kim 2019: twist, flip
// and scaling modes from the signed SVD of J); negative eigenvalues are clamped to zero, so every
// per-simplex Hessian is PSD. L^T H L is assembled through a scatter map computed once (one
// symbolic CHOLMOD factorization for all steps), the local matrices in parallel and the scatter
// serial in simplex order, so results do not depend on the thread count. Backtracking (Armijo)
// line search; once every movable simplex is positive, a step is accepted only if all of them
// stay positive. After each round: sigma = max(1 - E_end / E_start, 0.1),
// mu = (1 - sigma) chi(D_min, eps), eps <- 2 sqrt(mu (mu - D_min)) if D_min < mu, else a tiny
// floor (the sigma/mu rule of Garanzha et al. 2021).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstddef>
#include <ctime>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/log.h"

namespace hexquant {

/// Process CPU-time stopwatch in seconds: the clock of every budget of the untangler and of its
/// callers (the geometry stage). std::clock is the CPU time of all threads of the process, so a
/// budget means an amount of work that does not shrink when other processes load the machine;
/// with TBB on k cores a budget of B CPU seconds is about B / k wall seconds on an idle machine
/// (idle TBB workers sleep, they do not accrue CPU time for long).
class CpuStopwatch {
 public:
  CpuStopwatch() : start_(std::clock()) {}
  double seconds() const { return static_cast<double>(std::clock() - start_) / CLOCKS_PER_SEC; }
  void reset() { start_ = std::clock(); }

 private:
  std::clock_t start_;
};

/// Point coordinates x in R^{3P} (point p, coordinate k at 3p+k) as an affine function of the
/// unknowns y in R^n: x = L y + c, L sparse, stored by rows (row r = coordinate r of x). A row
/// without entries is a fixed coordinate (x_r = c_r).
struct AffineMap {
  int n_unknowns = 0;
  std::vector<std::size_t> row_begin;  // size 3P+1
  std::vector<int> col;                // unknown index per entry
  std::vector<double> coef;            // coefficient per entry
  std::vector<double> constant;        // size 3P
  int n_points() const { return static_cast<int>(constant.size() / 3); }
  /// x = L y + c.
  void eval(const std::vector<double>& y, std::vector<double>& x) const;
  /// Every coordinate free: y = x (n_unknowns = 3 n_points).
  static AffineMap identity(int n_points);
  /// Every coordinate free except those of the points with fixed[p] != 0, which stay at
  /// x_fixed; unknowns are numbered in point order. `x` gives the fixed values (size 3P).
  static AffineMap with_fixed_points(const std::vector<char>& fixed, const std::vector<double>& x);
};

/// The simplices whose maps must be orientation preserving: tet t has points tets[t] and a target
/// (reference) shape given by the inverse of its 3x3 edge matrix: J_t = [x1-x0, x2-x0, x3-x0] *
/// ref_inv[t] (column-major 3x3: entry (r, c) at r + 3c). det J_t > 0 is the goal; weight[t] >= 0
/// scales tet t's energy (the weights are normalized to sum 1 over the movable tets).
struct SimplexSet {
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<double, 9>> ref_inv;
  std::vector<double> weight;  // empty = all equal
  int size() const { return static_cast<int>(tets.size()); }
  /// Appends a tet whose target is the tet of reference points r0..r3 (det must be != 0).
  void add(const std::array<int, 4>& tet, const std::array<Eigen::Vector3d, 4>& reference,
           double weight = -1);
};

struct UntangleOptions {
  double theta = 0.5;              // shape/volume balance of f_eps (the reference code's value)
  int max_outer = 200;             // eps-continuation rounds
  int newton_steps = 30;           // projected-Newton steps per round at most
  double newton_tolerance = 1e-6;  // a round ends when the Newton decrement is below this * E
  double min_det = 0;     // "positive" means det J_t > min_det (relative to the target, det 1)
  int stall_rounds = 20;  // rounds without progress while tangled -> give up ("stalled")
  double time_limit_seconds = 60;       // CPU-time budget, CpuStopwatch (0 = none)
  bool improve_after_untangled = true;  // keep minimizing f_eps (quality) once all are positive,
                                        // never letting a positive simplex invert (line search)
  double convergence = 1e-5;  // untangled and |E_start - E_end| <= convergence * E_end: done
  /// Polled before every Newton step (empty = never): true stops the run with stop_reason
  /// "budget". Lets a caller impose a budget shared by several calls (e.g. CPU seconds).
  std::function<bool()> should_stop;
  Logger logger;
};

/// One eps-continuation round: the energies at its start and end (at the round's eps; the end is
/// never above the start) and the orientation state at its end.
struct UntangleRound {
  double eps = 0, energy_start = 0, energy_end = 0, min_det = 0;
  int inverted = 0, newton_steps = 0;
};

struct UntangleReport {
  bool untangled = false;                 // every movable simplex has det J > min_det
  int inverted_before = 0, inverted = 0;  // movable simplices with det J <= min_det
  int forced = 0;                         // simplices with no movable corner (never counted above)
  int forced_inverted = 0;  // ... of which det J <= min_det: nothing here can repair them
  int skipped = 0;          // simplices with a non-finite reference (left out)
  double min_det_before = 0, min_det = 0;  // over the movable simplices (+inf if none)
  double energy = 0;                       // final sum_t w_t f_eps(J_t) at the last eps
  int outer_iterations = 0, newton_iterations = 0;
  std::vector<double> eps_schedule;  // eps of every round
  std::vector<UntangleRound> rounds;
  std::vector<int> stalled;  // movable simplices still inverted at the end
  std::string stop_reason;   // "untangled+converged", "untangled", "stalled", "time limit",
                             // "max rounds", "budget", "no movable simplex", "solver failed: why",
                             // "invalid input: why"
  double seconds = 0;        // wall-clock seconds of the call
  double cpu_seconds = 0;    // process CPU seconds of the call (what time_limit_seconds limits)
};

/// Minimizes sum_t w_t f_eps(J_t) over y with Garanzha's eps-continuation, starting from y
/// (which may be tangled), by projected Newton on L^T H L. y is updated in place; it is never
/// made worse in the sense that, once every movable simplex is positive, all stay positive.
UntangleReport untangle(const SimplexSet& simplices, const AffineMap& map, std::vector<double>& y,
                        const UntangleOptions& options = {});

/// Sparse symmetric positive definite solves with CHOLMOD (supernodal LL^T). The project's one
/// CHOLMOD wrapper: an empty system (n = 0, every unknown determined) is solved trivially, every
/// CHOLMOD status is checked, and CHOLMOD prints nothing (its messages go to error()).
class SpdSolver {
 public:
  using Matrix = Eigen::SparseMatrix<double>;  // column-major; only the lower triangle is read
  SpdSolver();
  ~SpdSolver();
  SpdSolver(const SpdSolver&) = delete;
  SpdSolver& operator=(const SpdSolver&) = delete;
  /// Numeric factorization of A; the symbolic analysis (fill-reducing ordering) is redone only
  /// when the pattern differs from the previous call's (or `new_pattern` forces it). False (with
  /// error()) if A is not square, not numerically positive definite, or CHOLMOD fails.
  bool factorize(const Matrix& a, bool new_pattern = false);
  /// x = A^-1 b with the last successful factorization. False (with error()) otherwise.
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  /// Convenience: the solution, or an empty vector on failure (also for n = 0).
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  int size() const;
  const std::string& error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexquant
