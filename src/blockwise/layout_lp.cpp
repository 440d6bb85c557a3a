// SPDX-License-Identifier: MIT
// The affine collapse plan (layout_detail.h affine_displacements). Unknowns: one displacement per
// class of tied coordinates and three coefficients per affine group. The group equations are
// eliminated exactly (rational Gauss-Jordan on sparse rows), the strict zero-arc inequalities
// become rows over the remaining free unknowns, and a linear program (Clp, in doubles) maximizes
// their common margin. Its solution is read back as exact rationals (every double is one) and the
// inequalities are checked exactly; the equations hold exactly by construction.
#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "blockwise/layout_detail.h"

namespace hexquant::blockwise::detail {
namespace {

using Lin = std::map<int, Rational>;  // unknown -> coefficient

void add_scaled(Lin& into, const Lin& from, const Rational& s) {
  for (const auto& [v, c] : from) {
    Rational& x = into[v];
    x += s * c;
    if (sgn(x) == 0) into.erase(v);
  }
}

/// Gauss-Jordan elimination of homogeneous equations: expr[v] gives each eliminated unknown as a
/// combination of free ones.
class Elimination {
 public:
  explicit Elimination(int n_classes) : n_classes_(n_classes) {}
  void add(Lin eq) {
    for (auto it = eq.begin(); it != eq.end();) {  // substitute the eliminated unknowns
      const auto e = expr_.find(it->first);
      if (e == expr_.end()) {
        ++it;
        continue;
      }
      const Rational c = it->second;
      eq.erase(it);
      add_scaled(eq, e->second, c);
      it = eq.begin();
    }
    if (eq.empty()) return;  // 0 = 0: redundant
    // Pivot: a class unknown if there is one (the free unknowns are then mostly coefficients).
    auto pivot = eq.begin();
    for (auto it = eq.begin(); it != eq.end(); ++it)
      if (it->first < n_classes_) pivot = it;
    const int p = pivot->first;
    const Rational cp = pivot->second;
    eq.erase(pivot);
    Lin e;
    add_scaled(e, eq, Rational(-1 / cp));
    for (auto& [v, ex] : expr_) {
      const auto it = ex.find(p);
      if (it == ex.end()) continue;
      const Rational c = it->second;
      ex.erase(it);
      add_scaled(ex, e, c);
    }
    expr_.emplace(p, std::move(e));
  }
  /// An unknown as a combination of free ones.
  Lin value(int v) const {
    const auto it = expr_.find(v);
    if (it != expr_.end()) return it->second;
    return Lin{{v, Rational(1)}};
  }

 private:
  int n_classes_;
  std::map<int, Lin> expr_;
};

/// max t s.t. rows . y >= t, -1 <= y <= 1, 0 <= t <= 1. Returns t (negative if infeasible).
double max_margin(const std::vector<Lin>& rows, std::map<int, int>& column,
                  std::vector<double>& y) {
  for (const Lin& r : rows)
    for (const auto& [v, c] : r) column.emplace(v, static_cast<int>(column.size()));
  const int nc = static_cast<int>(column.size()) + 1, t = nc - 1;
  CoinPackedMatrix m(false, 0, 0);
  m.setDimensions(0, nc);
  for (const Lin& r : rows) {
    std::vector<int> idx;
    std::vector<double> val;
    for (const auto& [v, c] : r) {
      idx.push_back(column[v]);
      val.push_back(c.get_d());
    }
    idx.push_back(t);
    val.push_back(-1.0);
    m.appendRow(static_cast<int>(idx.size()), idx.data(), val.data());
  }
  std::vector<double> lo(nc, -1.0), hi(nc, 1.0), obj(nc, 0.0);
  lo[t] = 0.0;
  obj[t] = -1.0;
  std::vector<double> rlo(rows.size(), 0.0), rhi(rows.size(), COIN_DBL_MAX);
  ClpSimplex lp;
  lp.setLogLevel(0);
  lp.loadProblem(m, lo.data(), hi.data(), obj.data(), rlo.data(), rhi.data());
  lp.dual();
  if (lp.status() != 0) return -1;
  const double* sol = lp.primalColumnSolution();
  y.assign(sol, sol + nc);
  return sol[t];
}

std::string arc_kind(const Arc& a) {
  return a.singular ? " (singular)" : a.feature ? " (feature)" : a.boundary ? " (boundary)" : "";
}

/// A minimal set of zero-arc rows without a common solution (deletion filter: drop a row, keep it
/// dropped if the rest is still infeasible), as the arcs of those rows. A diagnostic only: it
/// names the arcs whose lower bound a re-quantization would have to raise; the refusal itself
/// was decided by the full LP.
std::vector<int> conflicting_arcs(const std::vector<Lin>& rows, const std::vector<int>& row_arc) {
  std::vector<int> arcs;
  if (rows.size() > 4000) return arcs;  // the filter solves one LP per row
  std::vector<char> keep(rows.size(), 1);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    keep[r] = 0;
    std::vector<Lin> rest;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (keep[i]) rest.push_back(rows[i]);
    std::map<int, int> column;
    std::vector<double> y;
    if (max_margin(rest, column, y) > 1e-9) keep[r] = 1;  // needed for the conflict
  }
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (keep[r]) arcs.push_back(row_arc[r]);
  std::sort(arcs.begin(), arcs.end());
  arcs.erase(std::unique(arcs.begin(), arcs.end()), arcs.end());
  return arcs;
}

}  // namespace

Result<std::vector<Rational>> affine_displacements(const MotorcycleComplex& mc,
                                                   const std::vector<std::int64_t>& length,
                                                   const std::vector<std::vector<WedgeEnds>>& ends,
                                                   const std::vector<AffineGroup>& groups,
                                                   ParityUnionFind& uf, int n_elements) {
  // Unknowns: classes 0..C-1, then 3 coefficients per group.
  std::vector<int> cls(n_elements, -1);
  int n_classes = 0;
  for (int x = 0; x < n_elements; ++x) {
    int p = 1;
    const int r = uf.find(x, p);
    if (!uf.zero(r) && cls[r] < 0) cls[r] = n_classes++;
  }
  // The element's displacement as a linear form (empty for pinned classes).
  auto element = [&](int x) {
    int p = 1;
    const int r = uf.find(x, p);
    return uf.zero(r) ? Lin{} : Lin{{cls[r], Rational(p)}};
  };
  Elimination elim(n_classes);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const int base = n_classes + 3 * static_cast<int>(g);
    for (std::size_t i = 0; i < groups[g].elements.size(); ++i) {
      Lin eq = element(groups[g].elements[i]);  // D(e) - a - b u - c v = 0
      add_scaled(eq, Lin{{base, Rational(1)}}, Rational(-1));
      if (groups[g].uv[i][0] != 0)
        add_scaled(eq, Lin{{base + 1, Rational(1)}}, Rational(-groups[g].uv[i][0]));
      if (groups[g].uv[i][1] != 0)
        add_scaled(eq, Lin{{base + 2, Rational(1)}}, Rational(-groups[g].uv[i][1]));
      elim.add(std::move(eq));
    }
  }
  // Zero arcs: s (D_k(to) - D_k(from)) > 0, as rows over the free unknowns.
  std::vector<Lin> rows;
  std::vector<int> row_arc;
  auto form = [&](int x) {
    Lin out;
    for (const auto& [v, c] : element(x)) add_scaled(out, elim.value(v), c);
    return out;
  };
  for (int a = 0; a < mc.n_arcs(); ++a) {
    if (length[a] != 0) continue;
    for (std::size_t i = 0; i < mc.arcs[a].wedges.size(); ++i) {
      const Dir d = mc.arcs[a].wedges[i].dir;
      const int k = dir_axis(d);
      Lin r = form(3 * ends[a][i].to + k);
      add_scaled(r, form(3 * ends[a][i].from + k), Rational(-1));
      if (dir_sign(d) < 0) add_scaled(r, Lin(r), Rational(-2));
      if (r.empty()) {
        return make_error(ErrorCode::StageFailed,
                          "the plan's equations leave zero arc " + std::to_string(a) +
                              arc_kind(mc.arcs[a]) + " at length 0",
                          {a});
      }
      rows.push_back(std::move(r));
      row_arc.push_back(a);
    }
  }
  std::map<int, int> column;
  std::vector<double> y;
  const double margin = max_margin(rows, column, y);
  if (!(margin > 1e-9)) {
    const std::vector<int> conflict = conflicting_arcs(rows, row_arc);
    std::string names;
    for (std::size_t i = 0; i < conflict.size() && i < 12; ++i)
      names += (i ? ", " : "") + std::to_string(conflict[i]) + arc_kind(mc.arcs[conflict[i]]);
    if (conflict.size() > 12) names += ", ...";
    return make_error(ErrorCode::StageFailed,
                      "the strict inequalities of zero arcs " + names +
                          " have no common solution (a minimal conflicting set; at least one of "
                          "them needs length >= 1)",
                      conflict);
  }
  // Exact: the free unknowns are the LP's doubles; check every row exactly.
  std::map<int, Rational> free_value;
  for (const auto& [v, col] : column) free_value[v] = Rational(y[col]);
  auto eval = [&](const Lin& f) {
    Rational s(0);
    for (const auto& [v, c] : f) {
      const auto it = free_value.find(v);
      if (it != free_value.end()) s += c * it->second;
    }
    return s;
  };
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (sgn(eval(rows[r])) <= 0) {
      return make_error(ErrorCode::StageFailed,
                        "the affine plan's solution does not hold exactly at zero arc " +
                            std::to_string(row_arc[r]),
                        {row_arc[r]});
    }
  }
  std::vector<Rational> d(n_elements, Rational(0));
  for (int x = 0; x < n_elements; ++x) d[x] = eval(form(x));
  return d;
}

}  // namespace hexquant::blockwise::detail
