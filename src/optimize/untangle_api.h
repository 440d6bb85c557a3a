// SPDX-License-Identifier: MIT
// TEMPORARY: the agreed interface of src/untangle (/work/wt/UNTANGLE_API.md), served by a
// throwaway stand-in (untangle_standin.cpp) until the untangle module lands on main; then this
// file becomes `#include "untangle/untangle.h"` and the stand-in is deleted.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/log.h"

namespace hexquant {

struct AffineMap {
  int n_unknowns = 0;
  std::vector<std::size_t> row_begin;  // size 3P+1
  std::vector<int> col;
  std::vector<double> coef;
  std::vector<double> constant;  // size 3P
  static AffineMap identity(int n_points);
};

struct SimplexSet {
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<double, 9>> ref_inv;  // column-major 3x3
  std::vector<double> weight;                  // empty = all equal
};

struct UntangleOptions {
  double theta = 0.5;
  int max_outer = 200;
  int newton_steps = 8;
  double min_det = 0;
  int stall_rounds = 20;
  double time_limit_seconds = 60;
  bool improve_after_untangled = true;
  Logger logger;
};

struct UntangleReport {
  bool untangled = false;
  int inverted_before = 0, inverted = 0;
  int forced = 0;
  double min_det_before = 0, min_det = 0;
  int outer_iterations = 0, newton_iterations = 0;
  std::vector<double> eps_schedule;
  std::vector<int> stalled;
  std::string stop_reason;
  double seconds = 0;
};

UntangleReport untangle(const SimplexSet& simplices, const AffineMap& map, std::vector<double>& y,
                        const UntangleOptions& options = {});

}  // namespace hexquant
