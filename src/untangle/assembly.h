// SPDX-License-Identifier: MIT
// Assembly of the reduced Hessian L^T (sum_t H_t) L and gradient L^T (sum_t g_t) for per-simplex
// 12x12 blocks (corner i, coordinate k at 3i+k). The pattern (lower triangle) and a scatter slot
// per (simplex, entry pair) are computed once, so the matrix pattern never changes and one
// symbolic factorization serves every Newton step. Internal to the untangle stage.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <vector>

#include "untangle/untangle.h"

namespace hexquant::untangle_detail {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

class ReducedAssembler {
 public:
  /// `active`: the simplices that carry energy, in assembly order.
  ReducedAssembler(const SimplexSet& simplices, const AffineMap& map, std::vector<int> active);
  /// local(t, h, g) fills the 12x12 block h (zeroed, symmetric) and g (zeroed) of simplex t; it
  /// is called concurrently for different simplices. The sums are accumulated serially in the
  /// order of `active`, so the result is bit-identical whatever the thread count.
  using Local = std::function<void(int t, Mat12& h, Vec12& g)>;
  void assemble(const Local& local);
  /// Lower triangle of L^T H L (column-major, compressed, fixed pattern incl. the diagonal).
  SpdSolver::Matrix& matrix() { return h_; }
  const Eigen::VectorXd& gradient() const { return g_; }
  /// Adds `delta` to every diagonal entry.
  void shift_diagonal(double delta);
  double mean_diagonal() const;
  int n() const { return static_cast<int>(g_.size()); }

 private:
  // Visits the (local index, unknown, coefficient) entries of simplex t's 12 coordinates.
  template <class F>
  void for_each_entry(int t, F&& f) const;
  void build_pattern();
  void build_slots();

  const SimplexSet& simplices_;
  const AffineMap& map_;
  std::vector<int> active_;
  SpdSolver::Matrix h_;
  Eigen::VectorXd g_;
  std::vector<std::size_t> slot_begin_;  // per active simplex
  std::vector<int> slot_;                // value index per entry pair with row >= column
  std::vector<int> diag_;                // value index of each diagonal entry
};

}  // namespace hexquant::untangle_detail
