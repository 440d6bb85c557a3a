// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>

#include "quantize/integer_program.h"

namespace hexquant::quantize_detail {
namespace {

IntegerProgram free_program(std::vector<double> targets) {
  IntegerProgram p;
  p.target = std::move(targets);
  p.weight.assign(p.target.size(), 1.0);
  p.lower.assign(p.target.size(), -IntegerProgram::kUnbounded);
  p.upper.assign(p.target.size(), IntegerProgram::kUnbounded);
  return p;
}

TEST(IntegerProgram, UnconstrainedRoundsToNearest) {
  const auto p = free_program({3.4, 2.2, 1.7, -0.6, 7.0});
  const auto r = solve_iqp(p, {});
  ASSERT_TRUE(r.feasible) << r.status;
  EXPECT_TRUE(r.optimal);
  EXPECT_EQ(r.x, (std::vector<std::int64_t>{3, 2, 2, -1, 7}));
}

TEST(IntegerProgram, TargetsFarOutsideTheWindowAreReached) {
  // The initial secant window is centred on the targets; the solution is forced far away.
  auto p = free_program({0.3, 0.2});
  p.rows.push_back({{0, 1}, {1, 1}, false, 40});  // x0 + x1 >= 40
  const auto r = solve_iqp(p, {});
  ASSERT_TRUE(r.feasible);
  EXPECT_TRUE(r.optimal);
  EXPECT_EQ(r.x[0] + r.x[1], 40);
  EXPECT_NEAR(r.objective, iqp_objective(p, r.x), 1e-9);
  EXPECT_LE(std::abs(r.x[0] - r.x[1]), 1);
  EXPECT_GT(r.milp_solves, 1);
}

// Brute force over a small box confirms optimality on random instances with equalities.
TEST(IntegerProgram, MatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> t(-2.5, 2.5);
  for (int trial = 0; trial < 30; ++trial) {
    auto p = free_program({t(rng), t(rng), t(rng), t(rng)});
    for (auto& b : p.lower) b = -3;
    for (auto& b : p.upper) b = 3;
    p.rows.push_back({{0, 1, 2}, {1, 1, -1}, true, 0});  // x0 + x1 = x2
    p.rows.push_back({{2, 3}, {1, -1}, false, 1});       // x2 - x3 >= 1
    const auto r = solve_iqp(p, {});
    ASSERT_TRUE(r.feasible);
    double best = 1e300;
    std::vector<std::int64_t> x(4);
    for (x[0] = -3; x[0] <= 3; ++x[0])
      for (x[1] = -3; x[1] <= 3; ++x[1])
        for (x[2] = -3; x[2] <= 3; ++x[2])
          for (x[3] = -3; x[3] <= 3; ++x[3])
            if (iqp_feasible(p, x)) best = std::min(best, iqp_objective(p, x));
    EXPECT_NEAR(r.objective, best, 1e-9) << "trial " << trial;
    EXPECT_TRUE(iqp_feasible(p, r.x));
  }
}

TEST(IntegerProgram, ReportsInfeasibility) {
  auto p = free_program({0, 0});
  p.rows.push_back({{0, 1}, {1, 1}, true, 1});
  p.rows.push_back({{0, 1}, {1, 1}, false, 2});
  const auto r = solve_iqp(p, {});
  EXPECT_FALSE(r.feasible);
}

}  // namespace
}  // namespace hexquant::quantize_detail
