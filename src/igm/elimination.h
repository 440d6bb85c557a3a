// SPDX-License-Identifier: MIT
// Exact sparse Gaussian elimination of linear equality constraints into a null-space
// parametrization X = P z + q (reparam.md §5.1). Internal to the igm stage.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/rational.h"

namespace hexquant::igm {

/// One term c * x_var of a linear expression.
struct Term {
  int var = -1;
  Rational coef;
};

/// sum(terms) + constant; terms sorted by var, no zero coefficients.
struct LinearExpr {
  std::vector<Term> terms;
  Rational constant;
  bool is_constant() const { return terms.empty(); }
};

/// Incremental exact elimination. Rows are added one at a time; each independent row eliminates
/// one variable (its pivot), whose expression is kept fully reduced in the variables that are
/// still free, so that after the last row every eliminated variable reads x = P_x z + q_x with z
/// the free variables. Redundant rows (0 = 0) are dropped, inconsistent rows (0 = c != 0) are
/// reported. Pivots are chosen by (pivot class, |coef| != 1, Markowitz-style occurrence count),
/// lowest first, so callers steer which variables stay free.
class Eliminator {
 public:
  enum class RowStatus { Independent, Redundant, Inconsistent };

  Eliminator() = default;
  explicit Eliminator(int n_vars);
  int n_vars() const { return static_cast<int>(expr_.size()); }

  /// Lower classes are preferred as pivots (default 0 for all).
  void set_pivot_class(int var, int cls) { class_[var] = static_cast<std::int8_t>(cls); }

  /// Adds sum(coef_i * x_var_i) = rhs. Duplicate vars in `terms` are summed.
  RowStatus add_row(std::span<const std::pair<int, std::int64_t>> terms, const Rational& rhs);

  bool is_eliminated(int var) const { return eliminated_[var] != 0; }
  /// Expression of an eliminated variable in the free variables (undefined for free ones).
  const LinearExpr& expression(int var) const { return expr_[var]; }
  /// x_var expressed in free variables: its expression, or the unit term for a free variable.
  LinearExpr resolved(int var) const;
  int n_eliminated() const { return n_eliminated_; }

 private:
  void substitute_into(int target, int pivot);

  std::vector<LinearExpr> expr_;
  std::vector<char> eliminated_;
  std::vector<std::int8_t> class_;
  std::vector<std::vector<int>> occurs_;  // free var -> eliminated vars whose expression has it
  int n_eliminated_ = 0;
  // Dense scratch accumulator for add_row.
  std::vector<Rational> acc_;
  std::vector<char> touched_;
  std::vector<int> touched_list_;
};

/// a += c * b (sorted merge), skipping variable `skip`.
void axpy(LinearExpr& a, const Rational& c, const LinearExpr& b, int skip = -1);

}  // namespace hexquant::igm
