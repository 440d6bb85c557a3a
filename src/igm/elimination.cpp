// SPDX-License-Identifier: MIT
#include "igm/elimination.h"

#include <algorithm>
#include <cstdlib>
#include <tuple>

namespace hexquant::igm {

void axpy(LinearExpr& a, const Rational& c, const LinearExpr& b, int skip) {
  if (sgn(c) == 0) return;
  std::vector<Term> out;
  out.reserve(a.terms.size() + b.terms.size());
  std::size_t i = 0, j = 0;
  while (i < a.terms.size() || j < b.terms.size()) {
    if (j == b.terms.size() || (i < a.terms.size() && a.terms[i].var < b.terms[j].var)) {
      if (a.terms[i].var != skip) out.push_back(std::move(a.terms[i]));
      ++i;
    } else if (i == a.terms.size() || b.terms[j].var < a.terms[i].var) {
      if (b.terms[j].var != skip) out.push_back({b.terms[j].var, Rational(c * b.terms[j].coef)});
      ++j;
    } else {
      Rational v = a.terms[i].coef + c * b.terms[j].coef;
      if (sgn(v) != 0 && a.terms[i].var != skip) out.push_back({a.terms[i].var, std::move(v)});
      ++i;
      ++j;
    }
  }
  a.terms = std::move(out);
  a.constant += c * b.constant;
}

Eliminator::Eliminator(int n_vars)
    : expr_(n_vars),
      eliminated_(n_vars, 0),
      class_(n_vars, 0),
      occurs_(n_vars),
      acc_(n_vars),
      touched_(n_vars, 0) {}

LinearExpr Eliminator::resolved(int var) const {
  if (eliminated_[var]) return expr_[var];
  LinearExpr e;
  e.terms.push_back({var, Rational(1)});
  return e;
}

void Eliminator::substitute_into(int target, int pivot) {
  LinearExpr& e = expr_[target];
  const auto it = std::lower_bound(e.terms.begin(), e.terms.end(), pivot,
                                   [](const Term& t, int v) { return t.var < v; });
  if (it == e.terms.end() || it->var != pivot) return;  // stale occurrence entry
  const Rational c = it->coef;
  const LinearExpr& p = expr_[pivot];
  // Register the target with the pivot expression's variables it did not contain before.
  for (const Term& t : p.terms) {
    const auto jt = std::lower_bound(e.terms.begin(), e.terms.end(), t.var,
                                     [](const Term& a, int v) { return a.var < v; });
    if (jt == e.terms.end() || jt->var != t.var) occurs_[t.var].push_back(target);
  }
  axpy(e, c, p, pivot);
}

Eliminator::RowStatus Eliminator::add_row(std::span<const std::pair<int, std::int64_t>> terms,
                                          const Rational& rhs) {
  Rational constant;  // accumulated constant of the substituted left side
  auto touch = [&](int v) {
    if (!touched_[v]) {
      touched_[v] = 1;
      touched_list_.push_back(v);
    }
  };
  for (const auto& [var, c] : terms) {
    if (c == 0) continue;
    const Rational rc(static_cast<long>(c));
    if (eliminated_[var]) {
      const LinearExpr& e = expr_[var];
      for (const Term& t : e.terms) {
        touch(t.var);
        acc_[t.var] += rc * t.coef;
      }
      constant += rc * e.constant;
    } else {
      touch(var);
      acc_[var] += rc;
    }
  }
  std::sort(touched_list_.begin(), touched_list_.end());
  LinearExpr row;
  for (int v : touched_list_) {
    if (sgn(acc_[v]) != 0) row.terms.push_back({v, acc_[v]});
    acc_[v] = 0;
    touched_[v] = 0;
  }
  touched_list_.clear();
  Rational r = rhs - constant;
  if (row.terms.empty()) return sgn(r) == 0 ? RowStatus::Redundant : RowStatus::Inconsistent;

  // Pivot choice: class, then a unit coefficient (keeps P integral), then fewest occurrences.
  std::size_t best = 0;
  auto key = [&](std::size_t i) {
    const Term& t = row.terms[i];
    const bool unit = abs(t.coef) == 1;
    return std::make_tuple(class_[t.var], unit ? 0 : 1, occurs_[t.var].size(), t.var);
  };
  for (std::size_t i = 1; i < row.terms.size(); ++i) {
    if (key(i) < key(best)) best = i;
  }
  const int p = row.terms[best].var;
  const Rational inv = 1 / row.terms[best].coef;
  // x_p = (r - sum_{j != p} a_j x_j) / a_p
  LinearExpr e;
  e.constant = r * inv;
  for (std::size_t i = 0; i < row.terms.size(); ++i) {
    if (i == best) continue;
    e.terms.push_back({row.terms[i].var, Rational(-row.terms[i].coef * inv)});
  }
  expr_[p] = std::move(e);
  eliminated_[p] = 1;
  ++n_eliminated_;
  // Keep every earlier expression reduced: replace x_p where it occurs.
  std::vector<int> users = std::move(occurs_[p]);
  occurs_[p].clear();
  std::sort(users.begin(), users.end());
  users.erase(std::unique(users.begin(), users.end()), users.end());
  for (int u : users) {
    if (eliminated_[u] && u != p) substitute_into(u, p);
  }
  for (const Term& t : expr_[p].terms) occurs_[t.var].push_back(p);
  return RowStatus::Independent;
}

}  // namespace hexquant::igm
