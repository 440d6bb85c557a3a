// SPDX-License-Identifier: MIT
#include "quantize/integer_program.h"

#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "core/log.h"

namespace hexquant::quantize_detail {
namespace {

// Secant of phi(x) = (x - t)^2 through k and k + 1:  z >= slope x + intercept with
// slope = 2k + 1 - 2t and intercept = t^2 - k(k + 1).
struct Secant {
  int var;
  std::int64_t k;
};

double phi(double x, double t) {
  return (x - t) * (x - t);
}

const double kInf = COIN_DBL_MAX;

double as_bound(std::int64_t b) {
  if (b == IntegerProgram::kUnbounded) return kInf;
  if (b == -IntegerProgram::kUnbounded) return -kInf;
  return static_cast<double>(b);
}

}  // namespace

double iqp_objective(const IntegerProgram& p, const std::vector<std::int64_t>& x) {
  double f = 0;
  for (int a = 0; a < p.n_vars(); ++a)
    f += p.weight[a] * phi(static_cast<double>(x[a]), p.target[a]);
  return f;
}

bool iqp_feasible(const IntegerProgram& p, const std::vector<std::int64_t>& x,
                  int* first_violated_row) {
  if (static_cast<int>(x.size()) != p.n_vars()) return false;
  for (int a = 0; a < p.n_vars(); ++a) {
    if (p.lower[a] != -IntegerProgram::kUnbounded && x[a] < p.lower[a]) return false;
    if (p.upper[a] != IntegerProgram::kUnbounded && x[a] > p.upper[a]) return false;
  }
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    const Row& row = p.rows[r];
    std::int64_t s = 0;
    for (std::size_t i = 0; i < row.vars.size(); ++i) s += row.coeffs[i] * x[row.vars[i]];
    const bool ok = row.equality ? s == row.rhs : s >= row.rhs;
    if (!ok) {
      if (first_violated_row) *first_violated_row = static_cast<int>(r);
      return false;
    }
  }
  return true;
}

IqpResult solve_iqp(const IntegerProgram& p, const IqpOptions& options) {
  Stopwatch clock;
  IqpResult result;
  const int n = p.n_vars();

  // Secant set per variable (ordered, to add each secant once).
  std::vector<std::set<std::int64_t>> secants(n);
  auto clamp_k = [&](int a, std::int64_t k) {
    // Secants between k and k+1 are only useful inside the variable's range.
    if (p.lower[a] != -IntegerProgram::kUnbounded) k = std::max(k, p.lower[a]);
    if (p.upper[a] != IntegerProgram::kUnbounded) k = std::min(k, p.upper[a] - 1);
    return k;
  };
  for (int a = 0; a < n; ++a) {
    const auto lo = static_cast<std::int64_t>(std::floor(p.target[a])) - options.window;
    const auto hi = static_cast<std::int64_t>(std::ceil(p.target[a])) + options.window;
    for (std::int64_t k = lo; k < hi; ++k) secants[a].insert(clamp_k(a, k));
    if (!options.start.empty()) {
      secants[a].insert(clamp_k(a, options.start[a] - 1));
      secants[a].insert(clamp_k(a, options.start[a]));
    }
  }

  std::vector<std::int64_t> incumbent = options.start;
  while (true) {
    // Columns: x_a (integer) then z_a (continuous, >= 0).
    CoinPackedMatrix m(false, 0, 0);
    m.setDimensions(0, 2 * n);
    std::vector<double> row_lo, row_hi;
    for (const Row& row : p.rows) {
      std::vector<double> c(row.coeffs.begin(), row.coeffs.end());
      m.appendRow(static_cast<int>(row.vars.size()), row.vars.data(), c.data());
      row_lo.push_back(static_cast<double>(row.rhs));
      row_hi.push_back(row.equality ? static_cast<double>(row.rhs) : kInf);
    }
    int n_secants = 0;
    for (int a = 0; a < n; ++a) {
      const double t = p.target[a];
      for (std::int64_t k : secants[a]) {
        const double kd = static_cast<double>(k);
        const int idx[2] = {a, n + a};
        const double val[2] = {-(2 * kd + 1 - 2 * t), 1.0};
        m.appendRow(2, idx, val);
        row_lo.push_back(t * t - kd * (kd + 1));
        row_hi.push_back(kInf);
        ++n_secants;
      }
    }
    std::vector<double> col_lo(2 * n, 0.0), col_hi(2 * n, kInf), obj(2 * n, 0.0);
    for (int a = 0; a < n; ++a) {
      col_lo[a] = as_bound(p.lower[a]);
      col_hi[a] = as_bound(p.upper[a]);
      obj[n + a] = p.weight[a];
    }
    OsiClpSolverInterface solver;
    solver.loadProblem(m, col_lo.data(), col_hi.data(), obj.data(), row_lo.data(), row_hi.data());
    for (int a = 0; a < n; ++a) solver.setInteger(a);
    // Coin prints on stdout, which carries the CLI's JSON: every handler at log level 0 (the
    // Osi interface, its Clp model -- presolve's Coin0505I comes from there -- and, below, the
    // copies CbcModel makes; -slog 0 keeps CbcMain1 from raising the LP solver's level again).
    solver.messageHandler()->setLogLevel(0);
    solver.getModelPtr()->setLogLevel(0);

    CbcModel model(solver);
    CbcSolverUsefulData data;
    data.noPrinting_ = true;
    CbcMain0(model, data);
    model.setLogLevel(0);
    model.messageHandler()->setLogLevel(0);
    model.solver()->messageHandler()->setLogLevel(0);
    if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver()))
      clp->getModelPtr()->setLogLevel(0);
    if (!incumbent.empty() && static_cast<int>(incumbent.size()) == n &&
        iqp_feasible(p, incumbent)) {
      // A feasible start: z at the current secant envelope.
      std::vector<double> sol(2 * n);
      double f = 0;
      for (int a = 0; a < n; ++a) {
        const double x = static_cast<double>(incumbent[a]);
        double z = 0;
        for (std::int64_t k : secants[a]) {
          const double kd = static_cast<double>(k);
          z = std::max(
              z, (2 * kd + 1 - 2 * p.target[a]) * x + p.target[a] * p.target[a] - kd * (kd + 1));
        }
        sol[a] = x;
        sol[n + a] = z;
        f += p.weight[a] * z;
      }
      model.setBestSolution(sol.data(), 2 * n, f, true);
    }
    const double remaining = std::max(0.5, options.time_limit - clock.seconds());
    const std::string sec = std::to_string(remaining);
    const std::string ratio = std::to_string(options.relative_gap);
    const char* argv[] = {"hexquant", "-log",   "0",           "-slog",  "0",    "-sec",
                          sec.c_str(), "-ratio", ratio.c_str(), "-solve", "-quit"};
    CbcMain1(
        static_cast<int>(sizeof(argv) / sizeof(argv[0])), argv, model,
        [](CbcModel*, int) { return 0; }, data);
    ++result.milp_solves;
    result.secant_rows = n_secants;

    const double* best = model.bestSolution();
    if (!best) {
      result.feasible = false;
      result.status = model.isProvenInfeasible() ? "infeasible" : "no solution found";
      result.time_limit_hit = model.isSecondsLimitReached();
      break;
    }
    std::vector<std::int64_t> x(n);
    for (int a = 0; a < n; ++a) x[a] = static_cast<std::int64_t>(std::llround(best[a]));
    int bad_row = -1;
    if (!iqp_feasible(p, x, &bad_row)) {
      result.status = "solver returned a solution violating row " + std::to_string(bad_row);
      break;
    }
    incumbent = x;
    result.feasible = true;
    result.x = x;
    result.objective = iqp_objective(p, x);
    result.bound = model.getBestPossibleObjValue();
    result.time_limit_hit = model.isSecondsLimitReached();
    result.optimal = model.isProvenOptimal() && !result.time_limit_hit;
    // Lazy secants: wherever the epigraph under-estimates phi at the solution, add the two
    // secants around x_a, which make the envelope exact there.
    bool added = false;
    for (int a = 0; a < n; ++a) {
      const double z = best[n + a];
      if (z + 1e-7 * (1 + std::fabs(z)) < phi(static_cast<double>(x[a]), p.target[a])) {
        added |= secants[a].insert(clamp_k(a, x[a] - 1)).second;
        added |= secants[a].insert(clamp_k(a, x[a])).second;
      }
    }
    if (!added || result.time_limit_hit || clock.seconds() > options.time_limit) break;
  }
  result.gap = result.feasible ? std::max(0.0, (result.objective - result.bound)) /
                                     std::max(1.0, std::fabs(result.objective))
                               : 0;
  if (result.feasible && result.status.empty())
    result.status =
        result.optimal ? "optimal" : (result.time_limit_hit ? "time limit" : "feasible");
  result.seconds = clock.seconds();
  return result;
}

}  // namespace hexquant::quantize_detail
