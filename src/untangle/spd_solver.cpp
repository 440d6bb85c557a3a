// SPDX-License-Identifier: MIT
// The project's one CHOLMOD wrapper (issue 12 item 1): trivial empty systems, every status
// checked, and no CHOLMOD output on stdout (print level 0; messages are kept for error()).
#include <cholmod.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "untangle/untangle.h"

namespace hexquant {
namespace {

// CHOLMOD's error handler has no user pointer: the message of the last failing call of this
// thread is kept here and copied into the solver's error string right after the call.
thread_local std::string t_cholmod_message;

void record_cholmod_error(int status, const char* file, int line, const char* message) {
  t_cholmod_message = std::string(status < 0 ? "error" : "warning") + " " + std::to_string(status) +
                      ": " + (message ? message : "") + " (" + (file ? file : "?") + ":" +
                      std::to_string(line) + ")";
}

}  // namespace

struct SpdSolver::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  bool factored = false;
  int n = -1;
  // The pattern of the analyzed matrix, in CHOLMOD's index type.
  std::vector<SuiteSparse_long> col_ptr, row_idx;
  mutable std::string error;

  Impl() {
    cholmod_l_start(&common);
    common.print = 0;  // never print (stdout belongs to the CLI's JSON)
    common.error_handler = record_cholmod_error;
    common.supernodal = CHOLMOD_SUPERNODAL;
    common.quick_return_if_not_posdef = 1;
  }
  ~Impl() {
    if (factor) cholmod_l_free_factor(&factor, &common);
    cholmod_l_finish(&common);
  }
  bool fail(const std::string& what) const {
    error = what + (t_cholmod_message.empty() ? "" : " (CHOLMOD " + t_cholmod_message + ")");
    t_cholmod_message.clear();
    return false;
  }
  // A CHOLMOD view of the lower triangle of `a` (values shared with `a`).
  cholmod_sparse view(const Matrix& a) {
    cholmod_sparse s;
    std::memset(&s, 0, sizeof(s));
    s.nrow = s.ncol = static_cast<std::size_t>(a.rows());
    s.nzmax = static_cast<std::size_t>(a.nonZeros());
    s.p = col_ptr.data();
    s.i = row_idx.data();
    s.x = const_cast<double*>(a.valuePtr());
    s.stype = -1;  // symmetric, lower triangle stored
    s.itype = CHOLMOD_LONG;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
};

SpdSolver::SpdSolver() : impl_(std::make_unique<Impl>()) {}
SpdSolver::~SpdSolver() = default;

int SpdSolver::size() const {
  return impl_->n < 0 ? 0 : impl_->n;
}
const std::string& SpdSolver::error() const {
  return impl_->error;
}

bool SpdSolver::factorize(const Matrix& a, bool new_pattern) {
  Impl& m = *impl_;
  m.factored = false;
  m.error.clear();
  t_cholmod_message.clear();
  if (a.rows() != a.cols()) return m.fail("the matrix is not square");
  if (!a.isCompressed()) return m.fail("the matrix is not compressed");
  const int n = static_cast<int>(a.rows());
  if (n == 0) {  // every unknown determined: nothing to factorize
    m.n = 0;
    m.factored = true;
    return true;
  }
  // The pattern is compared, not trusted: a stale symbolic factorization would be wrong silently.
  const bool analyze =
      new_pattern || m.factor == nullptr || m.n != n ||
      static_cast<std::size_t>(a.nonZeros()) != m.row_idx.size() ||
      !std::equal(a.outerIndexPtr(), a.outerIndexPtr() + n + 1, m.col_ptr.begin()) ||
      !std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), m.row_idx.begin());
  if (analyze) {
    if (m.factor) cholmod_l_free_factor(&m.factor, &m.common);
    m.col_ptr.assign(a.outerIndexPtr(), a.outerIndexPtr() + n + 1);
    m.row_idx.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
    m.n = n;
    cholmod_sparse s = m.view(a);
    m.factor = cholmod_l_analyze(&s, &m.common);
    if (m.factor == nullptr || m.common.status < CHOLMOD_OK)
      return m.fail("the symbolic analysis failed");
  }
  cholmod_sparse s = m.view(a);
  const int ok = cholmod_l_factorize(&s, m.factor, &m.common);
  if (!ok || m.common.status < CHOLMOD_OK) return m.fail("the numeric factorization failed");
  if (m.common.status == CHOLMOD_NOT_POSDEF ||
      m.factor->minor < static_cast<std::size_t>(m.factor->n))
    return m.fail("the matrix is not positive definite (column " + std::to_string(m.factor->minor) +
                  ")");
  t_cholmod_message.clear();  // warnings that did not make the factorization fail
  m.factored = true;
  return true;
}

bool SpdSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  Impl& m = *impl_;
  t_cholmod_message.clear();
  if (!m.factored) return m.fail("solve without a successful factorization");
  if (b.size() != m.n) return m.fail("right-hand side of the wrong size");
  if (m.n == 0) {
    x.resize(0);
    return true;
  }
  cholmod_dense rhs;
  std::memset(&rhs, 0, sizeof(rhs));
  rhs.nrow = static_cast<std::size_t>(m.n);
  rhs.ncol = 1;
  rhs.nzmax = rhs.nrow;
  rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(b.data());
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* sol = cholmod_l_solve(CHOLMOD_A, m.factor, &rhs, &m.common);
  if (sol == nullptr || m.common.status < CHOLMOD_OK) {
    if (sol) cholmod_l_free_dense(&sol, &m.common);
    return m.fail("the triangular solves failed");
  }
  x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(sol->x), m.n);
  cholmod_l_free_dense(&sol, &m.common);
  if (!x.allFinite()) return m.fail("the solution is not finite");
  return true;
}

Eigen::VectorXd SpdSolver::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x;
  if (!solve(b, x)) x.resize(0);
  return x;
}

}  // namespace hexquant
