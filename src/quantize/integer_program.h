// SPDX-License-Identifier: MIT
// Internal to the quantize stage: a separable convex integer quadratic program
//   minimize  sum_a w_a (x_a - t_a)^2   s.t.  linear rows (= or >=) with integer coefficients,
//             lo_a <= x_a <= hi_a,  x integer,
// solved exactly with CoinOR CBC. The quadratic is replaced by its piecewise-linear interpolation
// at the integers (an epigraph of secants z_a >= phi_a(k) + (phi_a(k+1) - phi_a(k)) (x_a - k)),
// which coincides with phi_a at every integer, so the MILP optimum is the IQP optimum (isp.md
// §6.2). Secants are added lazily: an initial window around each target, then, after every MILP
// solve, the two secants around every x_a whose epigraph value z_a is below phi_a(x_a).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace hexquant::quantize_detail {

struct Row {
  std::vector<int> vars;
  std::vector<int> coeffs;
  bool equality = false;  // otherwise sum >= rhs
  std::int64_t rhs = 0;
};

/// At least one of the alternatives (rows "sum >= rhs") holds. Encoded with one binary per
/// alternative and a big-M derived from the variable bounds (finite bounds are imposed around the
/// targets while disjunctions exist; see IqpOptions::disjunction_bound).
struct Disjunction {
  std::vector<Row> alternatives;
};

struct IntegerProgram {
  static constexpr std::int64_t kUnbounded = std::numeric_limits<std::int64_t>::max();
  std::vector<double> target;              // t_a
  std::vector<double> weight;              // w_a > 0
  std::vector<std::int64_t> lower, upper;  // -kUnbounded / kUnbounded for none
  std::vector<Row> rows;
  std::vector<Disjunction> disjunctions;
  int n_vars() const { return static_cast<int>(target.size()); }
};

struct IqpOptions {
  double time_limit = 60;           // seconds for one call (all MILP solves together)
  double relative_gap = 0;          // 0: prove optimality
  std::vector<std::int64_t> start;  // optional warm start (may violate new rows)
  int window = 2;                   // initial secants cover [floor(t) - window, ceil(t) + window]
  /// With disjunctions, every variable is also bounded to [t - B, t + B] (B >= this value) so that
  /// the big-M of each alternative is finite. The bound never changes the optimum: if the optimum
  /// F of the bounded program exceeds B^2 the program is re-solved with B = ceil(sqrt(F)) + 1
  /// (any point outside the box has objective > B^2 >= F).
  double disjunction_bound = 0;
};

struct IqpResult {
  bool feasible = false;
  bool optimal = false;  // proven optimal (within relative_gap)
  bool time_limit_hit = false;
  std::vector<std::int64_t> x;
  double objective = 0;  // exact value of sum w (x - t)^2 at x
  double bound = 0;      // best lower bound proven by the solver
  double gap = 0;        // (objective - bound) / max(1, |objective|)
  int milp_solves = 0;
  int binaries = 0;  // of the last MILP (one per disjunction alternative)
  int secant_rows = 0;
  double seconds = 0;
  std::string status;
};

IqpResult solve_iqp(const IntegerProgram& program, const IqpOptions& options);

/// Value of the objective at x (exact in the sense of double evaluation of the quadratic).
double iqp_objective(const IntegerProgram& program, const std::vector<std::int64_t>& x);
/// True if x satisfies every row, disjunction and bound exactly (integer arithmetic).
bool iqp_feasible(const IntegerProgram& program, const std::vector<std::int64_t>& x,
                  int* first_violated_row = nullptr);
bool row_holds(const Row& row, const std::vector<std::int64_t>& x);
bool disjunction_holds(const Disjunction& d, const std::vector<std::int64_t>& x);

}  // namespace hexquant::quantize_detail
