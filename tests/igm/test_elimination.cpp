// SPDX-License-Identifier: MIT
// Exact sparse elimination: X = P z + q reproduces every row exactly; redundant and
// inconsistent rows are recognized; pivot classes steer which variables stay free.
#include <gtest/gtest.h>

#include <random>

#include "igm/elimination.h"

namespace hexquant::igm {
namespace {

using Row = std::vector<std::pair<int, std::int64_t>>;

Rational eval(const Eliminator& e, int var, const std::vector<Rational>& z) {
  const LinearExpr x = e.resolved(var);
  Rational s = x.constant;
  for (const Term& t : x.terms) {
    EXPECT_FALSE(e.is_eliminated(t.var));
    s += t.coef * z[t.var];
  }
  return s;
}

TEST(Elimination, ChainsAndCycles) {
  Eliminator e(4);
  EXPECT_EQ(e.add_row(Row{{0, 1}, {1, -1}}, Rational(2)), Eliminator::RowStatus::Independent);
  EXPECT_EQ(e.add_row(Row{{1, 1}, {2, -1}}, Rational(3)), Eliminator::RowStatus::Independent);
  // x0 - x2 = 5 follows from the two rows above.
  EXPECT_EQ(e.add_row(Row{{0, 1}, {2, -1}}, Rational(5)), Eliminator::RowStatus::Redundant);
  EXPECT_EQ(e.add_row(Row{{0, 1}, {2, -1}}, Rational(6)), Eliminator::RowStatus::Inconsistent);
  EXPECT_EQ(e.add_row(Row{{0, 2}, {3, 2}}, Rational(1)), Eliminator::RowStatus::Independent);
  EXPECT_EQ(e.n_eliminated(), 3);
  std::vector<Rational> z(4, Rational(7, 3));
  EXPECT_EQ(eval(e, 0, z) - eval(e, 1, z), 2);
  EXPECT_EQ(eval(e, 1, z) - eval(e, 2, z), 3);
  EXPECT_EQ(2 * eval(e, 0, z) + 2 * eval(e, 3, z), 1);
}

TEST(Elimination, PivotClassesKeepPreferredVariablesFree) {
  Eliminator e(3);
  e.set_pivot_class(0, 2);  // an "integer" variable: pivot only if nothing else is left
  e.set_pivot_class(1, 0);
  e.set_pivot_class(2, 0);
  ASSERT_EQ(e.add_row(Row{{0, 1}, {1, -1}}, Rational(0)), Eliminator::RowStatus::Independent);
  EXPECT_FALSE(e.is_eliminated(0));
  EXPECT_TRUE(e.is_eliminated(1));
}

// Random sparse systems with a known solution: every row holds exactly for any free values.
TEST(Elimination, RandomSystemsHoldExactly) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 30;
    std::vector<Rational> x0(n);
    for (auto& v : x0)
      v = Rational(static_cast<long>(rng() % 21) - 10, static_cast<long>(rng() % 4) + 1),
      v.canonicalize();
    Eliminator e(n);
    std::vector<std::pair<Row, Rational>> rows;
    for (int r = 0; r < 40; ++r) {
      Row row;
      Rational rhs;
      for (int k = 0; k < 3; ++k) {
        const int v = static_cast<int>(rng() % n);
        const std::int64_t c = static_cast<std::int64_t>(rng() % 5) - 2;
        row.push_back({v, c});
        rhs += Rational(static_cast<long>(c)) * x0[v];
      }
      const auto st = e.add_row(row, rhs);
      EXPECT_NE(st, Eliminator::RowStatus::Inconsistent);  // x0 satisfies every row
      rows.push_back({row, rhs});
    }
    std::vector<Rational> z(n);
    for (auto& v : z) v = Rational(static_cast<long>(rng() % 100) - 50, 7), v.canonicalize();
    for (const auto& [row, rhs] : rows) {
      Rational lhs;
      for (const auto& [v, c] : row) lhs += Rational(static_cast<long>(c)) * eval(e, v, z);
      EXPECT_EQ(lhs, rhs);
    }
  }
}

}  // namespace
}  // namespace hexquant::igm
