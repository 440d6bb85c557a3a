// SPDX-License-Identifier: MIT
#include "quantize/integer_program.h"

#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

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

bool row_holds(const Row& row, const std::vector<std::int64_t>& x) {
  std::int64_t s = 0;
  for (std::size_t i = 0; i < row.vars.size(); ++i) s += row.coeffs[i] * x[row.vars[i]];
  return row.equality ? s == row.rhs : s >= row.rhs;
}

bool disjunction_holds(const Disjunction& d, const std::vector<std::int64_t>& x) {
  for (const Row& r : d.alternatives)
    if (row_holds(r, x)) return true;
  return false;
}

bool iqp_feasible(const IntegerProgram& p, const std::vector<std::int64_t>& x,
                  int* first_violated_row) {
  if (static_cast<int>(x.size()) != p.n_vars()) return false;
  for (int a = 0; a < p.n_vars(); ++a) {
    if (p.lower[a] != -IntegerProgram::kUnbounded && x[a] < p.lower[a]) return false;
    if (p.upper[a] != IntegerProgram::kUnbounded && x[a] > p.upper[a]) return false;
  }
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    if (!row_holds(p.rows[r], x)) {
      if (first_violated_row) *first_violated_row = static_cast<int>(r);
      return false;
    }
  }
  for (std::size_t d = 0; d < p.disjunctions.size(); ++d) {
    if (!disjunction_holds(p.disjunctions[d], x)) {
      if (first_violated_row) *first_violated_row = static_cast<int>(p.rows.size() + d);
      return false;
    }
  }
  return true;
}

namespace {

IqpResult solve_milp(const IntegerProgram& p, const IqpOptions& options);

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
std::int64_t ceil_div(std::int64_t a, std::int64_t b) {
  return -floor_div(-a, b);
}

// Bound propagation over the rows (all bounds finite): for sum c x >= r, every x_j satisfies
// c_j x_j >= r - (max activity of the other terms). Only removes infeasible points; it makes the
// big-Ms of the disjunctions much smaller (e.g. an arc that alone forms a block edge is >= 0 by
// (8) although its declared range is Z).
void propagate_bounds(IntegerProgram& p) {
  auto tighten = [&](const std::vector<int>& vars, const std::vector<std::int64_t>& c,
                     std::int64_t r) {
    std::int64_t max_act = 0;
    for (std::size_t i = 0; i < vars.size(); ++i)
      max_act += c[i] * (c[i] > 0 ? p.upper[vars[i]] : p.lower[vars[i]]);
    bool changed = false;
    for (std::size_t i = 0; i < vars.size(); ++i) {
      const int v = vars[i];
      const std::int64_t rest = max_act - c[i] * (c[i] > 0 ? p.upper[v] : p.lower[v]);
      const std::int64_t need = r - rest;  // c_i x_v >= need
      if (c[i] > 0) {
        const std::int64_t lo = ceil_div(need, c[i]);
        if (lo > p.lower[v]) p.lower[v] = lo, changed = true;
      } else {
        const std::int64_t hi = floor_div(need, c[i]);
        if (hi < p.upper[v]) p.upper[v] = hi, changed = true;
      }
    }
    return changed;
  };
  for (int round = 0; round < 20; ++round) {
    bool changed = false;
    for (const Row& row : p.rows) {
      std::vector<std::int64_t> c(row.coeffs.begin(), row.coeffs.end());
      changed |= tighten(row.vars, c, row.rhs);
      if (row.equality) {
        for (auto& x : c) x = -x;
        changed |= tighten(row.vars, c, -row.rhs);
      }
    }
    if (!changed) break;
  }
}

}  // namespace

namespace {

// Arcs forced equal by a patch (7) whose opposite sides are single arcs form one variable
// (isp.md §6.2 "bundles"): sum_{a in B} w_a (x - t_a)^2 = W (x - t_B)^2 + const with W = sum w_a,
// t_B the weighted mean. The reduced program has the same optimum; it is several times smaller.
struct Reduction {
  IntegerProgram program;
  std::vector<int> var;  // per original variable: its reduced variable
  double constant = 0;   // original objective = reduced objective + constant
};

Row substitute(const Row& r, const std::vector<int>& var) {
  std::map<int, int> c;
  for (std::size_t i = 0; i < r.vars.size(); ++i) c[var[r.vars[i]]] += r.coeffs[i];
  Row out;
  out.equality = r.equality;
  out.rhs = r.rhs;
  for (auto [v, k] : c) {
    if (k == 0) continue;
    out.vars.push_back(v);
    out.coeffs.push_back(k);
  }
  return out;
}

Reduction reduce_equal_pairs(const IntegerProgram& p) {
  const int n = p.n_vars();
  std::vector<int> parent(n);
  for (int a = 0; a < n; ++a) parent[a] = a;
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  std::vector<char> merged_row(p.rows.size(), 0);
  for (std::size_t i = 0; i < p.rows.size(); ++i) {
    const Row& r = p.rows[i];
    if (!r.equality || r.rhs != 0 || r.vars.size() != 2 || r.coeffs[0] != -r.coeffs[1]) continue;
    parent[find(r.vars[0])] = find(r.vars[1]);
    merged_row[i] = 1;
  }
  Reduction red;
  red.var.assign(n, -1);
  std::vector<int> root_var(n, -1);
  IntegerProgram& q = red.program;
  for (int a = 0; a < n; ++a) {
    const int r = find(a);
    if (root_var[r] < 0) {
      root_var[r] = q.n_vars();
      q.target.push_back(0);
      q.weight.push_back(0);
      q.lower.push_back(-IntegerProgram::kUnbounded);
      q.upper.push_back(IntegerProgram::kUnbounded);
    }
    const int v = red.var[a] = root_var[r];
    q.target[v] += p.weight[a] * p.target[a];
    q.weight[v] += p.weight[a];
    q.lower[v] = std::max(q.lower[v], p.lower[a]);
    q.upper[v] = std::min(q.upper[v], p.upper[a]);
    red.constant += p.weight[a] * p.target[a] * p.target[a];
  }
  for (int v = 0; v < q.n_vars(); ++v) {
    q.target[v] /= q.weight[v];
    red.constant -= q.weight[v] * q.target[v] * q.target[v];
  }
  for (std::size_t i = 0; i < p.rows.size(); ++i) {
    if (merged_row[i]) continue;
    Row r = substitute(p.rows[i], red.var);
    const bool holds = r.equality ? r.rhs == 0 : r.rhs <= 0;
    if (r.vars.empty() && holds) continue;
    q.rows.push_back(std::move(r));  // an empty row that cannot hold keeps the program infeasible
  }
  for (const Disjunction& d : p.disjunctions) {
    Disjunction e;
    bool vacuous = false;
    for (const Row& alt : d.alternatives) {
      Row r = substitute(alt, red.var);
      if (r.vars.empty()) {
        vacuous = vacuous || r.rhs <= 0;
        continue;  // identically 0 >= rhs
      }
      e.alternatives.push_back(std::move(r));
    }
    if (!vacuous) q.disjunctions.push_back(std::move(e));
  }
  return red;
}

// solve_iqp on a program without equal pairs.
IqpResult solve_reduced(const IntegerProgram& p, const IqpOptions& options) {
  if (p.disjunctions.empty()) return solve_milp(p, options);
  // Bound every variable to [t - B, t + B] for finite big-Ms; widen until the bounded optimum is
  // provably the unbounded one (objective <= B^2) or nothing is feasible even far out.
  Stopwatch clock;
  double bound = std::max(1.0, options.disjunction_bound);
  IqpOptions o = options;
  IqpResult r;
  int solves = 0;
  while (true) {
    IntegerProgram b = p;
    for (int a = 0; a < p.n_vars(); ++a) {
      const auto lo = static_cast<std::int64_t>(std::floor(p.target[a] - bound));
      const auto hi = static_cast<std::int64_t>(std::ceil(p.target[a] + bound));
      b.lower[a] = p.lower[a] == -IntegerProgram::kUnbounded ? lo : std::max(lo, p.lower[a]);
      b.upper[a] = p.upper[a] == IntegerProgram::kUnbounded ? hi : std::min(hi, p.upper[a]);
    }
    propagate_bounds(b);
    o.time_limit = std::max(0.5, options.time_limit - clock.seconds());
    r = solve_milp(b, o);
    solves += r.milp_solves;
    if (r.feasible) {
      if (r.objective <= bound * bound || r.time_limit_hit) break;
      bound = std::ceil(std::sqrt(r.objective)) + 1;
      o.start = r.x;
    } else if (r.time_limit_hit || bound > 1e6) {
      break;
    } else {
      bound *= 4;
    }
  }
  r.milp_solves = solves;
  r.seconds = clock.seconds();
  return r;
}

}  // namespace

IqpResult solve_iqp(const IntegerProgram& p, const IqpOptions& options) {
  Stopwatch clock;
  const Reduction red = reduce_equal_pairs(p);
  IqpOptions o = options;
  if (!options.start.empty()) {
    o.start.assign(red.program.n_vars(), 0);
    for (int a = 0; a < p.n_vars(); ++a) o.start[red.var[a]] = options.start[a];
  }
  IqpResult r = solve_reduced(red.program, o);
  if (r.feasible) {
    std::vector<std::int64_t> x(p.n_vars());
    for (int a = 0; a < p.n_vars(); ++a) x[a] = r.x[red.var[a]];
    r.x = std::move(x);
    r.objective = iqp_objective(p, r.x);
    r.bound += red.constant;
    r.gap = std::max(0.0, r.objective - r.bound) / std::max(1.0, std::fabs(r.objective));
    if (!iqp_feasible(p, r.x)) {
      r.feasible = false;
      r.status = "the expanded solution violates the program";
    }
  }
  r.seconds = clock.seconds();
  return r;
}

namespace {

IqpResult solve_milp(const IntegerProgram& p, const IqpOptions& options) {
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

  // Disjunctions: one binary y per alternative, sum y >= 1, and per alternative
  // sum c x - M y >= rhs - M with M = rhs - min(sum c x) over the bounds. Alternatives that hold
  // everywhere make the disjunction vacuous; alternatives that can never hold are dropped.
  struct BigMRow {
    std::vector<int> vars;
    std::vector<double> coeffs;
    double lo;
  };
  std::vector<BigMRow> bigm;
  // Per kept disjunction: (alternative, y column) of the alternatives that can hold.
  std::vector<std::vector<std::pair<const Row*, int>>> disjunction_columns;
  int n_bin = 0;
  for (const Disjunction& d : p.disjunctions) {
    std::vector<BigMRow> alt;
    std::vector<const Row*> alt_rows;
    bool vacuous = false;
    for (const Row& r : d.alternatives) {
      double lo = 0, hi = 0;
      for (std::size_t i = 0; i < r.vars.size(); ++i) {
        const double c = r.coeffs[i];
        const double l = as_bound(p.lower[r.vars[i]]), u = as_bound(p.upper[r.vars[i]]);
        lo += c > 0 ? c * l : c * u;
        hi += c > 0 ? c * u : c * l;
      }
      const double rhs = static_cast<double>(r.rhs);
      if (hi < rhs) continue;  // can never hold
      if (lo >= rhs) {
        vacuous = true;
        break;
      }
      BigMRow b;
      b.vars = r.vars;
      b.coeffs.assign(r.coeffs.begin(), r.coeffs.end());
      b.vars.push_back(-1);  // the binary, filled in below
      b.coeffs.push_back(-(rhs - lo));
      b.lo = lo;
      alt.push_back(std::move(b));
      alt_rows.push_back(&r);
    }
    if (vacuous) continue;
    disjunction_columns.emplace_back();
    for (std::size_t j = 0; j < alt.size(); ++j) {
      const int col = 2 * n + n_bin++;
      alt[j].vars.back() = col;
      disjunction_columns.back().push_back({alt_rows[j], col});
      bigm.push_back(std::move(alt[j]));
    }
  }
  result.binaries = n_bin;
  const int n_cols = 2 * n + n_bin;

  std::vector<std::int64_t> incumbent = options.start;
  while (true) {
    // Columns: x_a (integer), z_a (continuous, >= 0), then the binaries of the disjunctions.
    CoinPackedMatrix m(false, 0, 0);
    m.setDimensions(0, n_cols);
    std::vector<double> row_lo, row_hi;
    for (const Row& row : p.rows) {
      std::vector<double> c(row.coeffs.begin(), row.coeffs.end());
      m.appendRow(static_cast<int>(row.vars.size()), row.vars.data(), c.data());
      row_lo.push_back(static_cast<double>(row.rhs));
      row_hi.push_back(row.equality ? static_cast<double>(row.rhs) : kInf);
    }
    for (const BigMRow& b : bigm) {
      m.appendRow(static_cast<int>(b.vars.size()), b.vars.data(), b.coeffs.data());
      row_lo.push_back(b.lo);
      row_hi.push_back(kInf);
    }
    // Cover rows: with all targets 0 the epigraph satisfies z_a >= |x_a| (the secants through
    // -1, 0, 1), so the alternative that holds gives 1 <= sum |c_a| |x_a| <= sum |c_a| z_a. Valid
    // for every solution, and it makes the LP relaxation pay for each disjunction.
    for (const auto& alts : disjunction_columns) {
      std::map<int, double> cover;
      bool zero_targets = true;
      for (const auto& [row, col] : alts)
        for (std::size_t i = 0; i < row->vars.size(); ++i) {
          zero_targets = zero_targets && p.target[row->vars[i]] == 0;
          double& c = cover[n + row->vars[i]];
          c = std::max(c, std::fabs(static_cast<double>(row->coeffs[i])));
        }
      if (!zero_targets || cover.empty()) continue;
      std::vector<int> idx;
      std::vector<double> val;
      for (auto [c, v] : cover) {
        idx.push_back(c);
        val.push_back(v);
      }
      m.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
      row_lo.push_back(1.0);
      row_hi.push_back(kInf);
    }
    for (const auto& alts : disjunction_columns) {
      std::vector<int> cols;
      for (const auto& [row, col] : alts) cols.push_back(col);
      const std::vector<double> ones(cols.size(), 1.0);
      m.appendRow(static_cast<int>(cols.size()), cols.data(), ones.data());
      row_lo.push_back(1.0);
      row_hi.push_back(kInf);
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
    std::vector<double> col_lo(n_cols, 0.0), col_hi(n_cols, kInf), obj(n_cols, 0.0);
    for (int a = 0; a < n; ++a) {
      col_lo[a] = as_bound(p.lower[a]);
      col_hi[a] = as_bound(p.upper[a]);
      obj[n + a] = p.weight[a];
    }
    for (int c = 2 * n; c < n_cols; ++c) col_hi[c] = 1.0;
    OsiClpSolverInterface solver;
    solver.loadProblem(m, col_lo.data(), col_hi.data(), obj.data(), row_lo.data(), row_hi.data());
    for (int a = 0; a < n; ++a) solver.setInteger(a);
    for (int c = 2 * n; c < n_cols; ++c) solver.setInteger(c);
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
      std::vector<double> sol(n_cols, 0.0);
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
      for (const auto& alts : disjunction_columns) {
        for (const auto& [row, col] : alts) {
          if (!row_holds(*row, incumbent)) continue;
          sol[col] = 1.0;
          break;
        }
      }
      model.setBestSolution(sol.data(), n_cols, f, true);
    }
    const double remaining = std::max(0.5, options.time_limit - clock.seconds());
    const std::string sec = std::to_string(remaining);
    const std::string ratio = std::to_string(options.relative_gap);
    // Cuts and primal heuristics off: with the secant epigraph the root cuts cost more than they
    // gain, and strong branching finds the incumbents (bench_quantize: femur shell1 at s = 0,
    // 4x less CPU).
    // -slog 0: also silence Clp inside CbcMain1 (its presolve notes, e.g. Coin0505I, went to
    // stdout and broke the single JSON object the CLI prints there).
    std::vector<std::string> args = {"hexquant", "-log",        "0",      "-slog", "0",
                                     "-sec",     sec,           "-ratio", ratio,   "-cuts",
                                     "off",      "-heuristics", "off"};
    args.push_back("-solve");
    args.push_back("-quit");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    CbcMain1(
        static_cast<int>(argv.size()), argv.data(), model, [](CbcModel*, int) { return 0; }, data);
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

}  // namespace

}  // namespace hexquant::quantize_detail
