// SPDX-License-Identifier: MIT
// Exact sparse elimination of the node system (sanitize.md §5.8, "our design": rationals, no
// fixed-point grid, Markowitz-style pivots, free variables at their input values).
#include <algorithm>
#include <queue>
#include <tuple>

#include "seamless/detail.h"

namespace hexquant::seamless_detail {

Rational round_to_grid(const Rational& q, int exponent) {
  // y = q / 2^exponent, rounded to the nearest integer z (ties away from zero), z * 2^exponent.
  Rational y = q;
  if (exponent >= 0) {
    mpq_div_2exp(y.get_mpq_t(), y.get_mpq_t(), static_cast<mp_bitcnt_t>(exponent));
  } else {
    mpq_mul_2exp(y.get_mpq_t(), y.get_mpq_t(), static_cast<mp_bitcnt_t>(-exponent));
  }
  mpz_class twice = 2 * abs(y.get_num()) + y.get_den();
  mpz_class z;
  mpz_fdiv_q(z.get_mpz_t(), twice.get_mpz_t(), mpz_class(2 * y.get_den()).get_mpz_t());
  if (sgn(y) < 0) z = -z;
  Rational r(z);
  if (exponent >= 0) {
    mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(exponent));
  } else {
    mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-exponent));
  }
  return r;
}

int ExactSystem::add_variable(Rational estimate, int priority) {
  estimate_.push_back(std::move(estimate));
  priority_.push_back(priority);
  return static_cast<int>(estimate_.size()) - 1;
}

void ExactSystem::add_row(std::vector<std::pair<int, std::int64_t>> row) {
  std::sort(row.begin(), row.end());
  std::vector<std::pair<int, Rational>> r;
  for (const auto& [col, c] : row) {
    if (!r.empty() && r.back().first == col) {
      r.back().second += Rational(static_cast<long>(c));
      if (r.back().second == 0) r.pop_back();
    } else if (c != 0) {
      r.emplace_back(col, Rational(static_cast<long>(c)));
    }
  }
  if (!r.empty()) rows_.push_back(std::move(r));
}

void ExactSystem::mark_used(std::vector<char>& used) const {
  for (const auto& row : rows_)
    for (const auto& [col, c] : row) used[col] = 1;
}

int ExactSystem::solve(std::vector<Rational>& values) {
  const int n = n_variables();
  const int nr = n_rows();
  values = estimate_;
  std::vector<std::vector<int>> col_rows(n);
  std::vector<int> col_count(n, 0);
  for (int r = 0; r < nr; ++r) {
    for (const auto& [c, a] : rows_[r]) {
      col_rows[c].push_back(r);
      ++col_count[c];
    }
  }
  std::vector<char> active(nr, 1);
  using Item = std::pair<std::size_t, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (int r = 0; r < nr; ++r) heap.emplace(rows_[r].size(), r);
  std::vector<std::pair<int, int>> pivots;  // (row, column) in elimination order
  auto coefficient = [&](int r, int c) -> const Rational* {
    const auto& row = rows_[r];
    auto it =
        std::lower_bound(row.begin(), row.end(), c,
                         [](const std::pair<int, Rational>& e, int col) { return e.first < col; });
    return (it != row.end() && it->first == c) ? &it->second : nullptr;
  };
  Rational tmp;
  while (!heap.empty()) {
    const auto [size, r] = heap.top();
    heap.pop();
    if (!active[r] || rows_[r].size() != size) continue;
    if (rows_[r].empty()) {
      active[r] = 0;
      continue;
    }
    // Pivot column: fewest occurrences, then higher priority, then a unit coefficient.
    int pc = -1;
    for (const auto& [c, a] : rows_[r]) {
      if (pc < 0) {
        pc = c;
        continue;
      }
      const bool unit = abs(a) == 1;
      const bool pc_unit = abs(*coefficient(r, pc)) == 1;
      if (std::tuple(col_count[c], -priority_[c], !unit) <
          std::tuple(col_count[pc], -priority_[pc], !pc_unit))
        pc = c;
    }
    active[r] = 0;
    for (const auto& [c, a] : rows_[r]) --col_count[c];
    pivots.emplace_back(r, pc);
    const Rational pivot = *coefficient(r, pc);
    for (int j : col_rows[pc]) {
      if (!active[j]) continue;
      const Rational* ajc = coefficient(j, pc);
      if (!ajc) continue;
      const Rational factor = *ajc / pivot;
      // row_j -= factor * row_r (sorted merge); column counts follow the change of support.
      const auto& a = rows_[j];
      const auto& b = rows_[r];
      std::vector<std::pair<int, Rational>> out;
      out.reserve(a.size() + b.size());
      std::size_t i = 0, k = 0;
      while (i < a.size() || k < b.size()) {
        if (k >= b.size() || (i < a.size() && a[i].first < b[k].first)) {
          out.push_back(a[i++]);
        } else if (i >= a.size() || b[k].first < a[i].first) {
          tmp = factor * b[k].second;
          out.emplace_back(b[k].first, Rational(-tmp));
          ++col_count[b[k].first];
          col_rows[b[k].first].push_back(j);
          ++k;
        } else {
          tmp = a[i].second - factor * b[k].second;
          if (tmp != 0) {
            out.emplace_back(a[i].first, tmp);
          } else {
            --col_count[a[i].first];
          }
          ++i;
          ++k;
        }
      }
      rows_[j] = std::move(out);
      if (rows_[j].empty()) {
        active[j] = 0;
      } else {
        heap.emplace(rows_[j].size(), j);
      }
    }
    col_rows[pc].clear();
  }
  // Back-substitution: a pivot row holds only its pivot, later pivots and free variables.
  for (auto it = pivots.rbegin(); it != pivots.rend(); ++it) {
    const auto [r, c] = *it;
    Rational sum = 0;
    const Rational* a = nullptr;
    for (const auto& [col, coef] : rows_[r]) {
      if (col == c) {
        a = &coef;
        continue;
      }
      tmp = coef * values[col];
      sum += tmp;
    }
    values[c] = -sum / *a;
  }
  return static_cast<int>(pivots.size());
}

}  // namespace hexquant::seamless_detail
