// SPDX-License-Identifier: MIT
#include "untangle/assembly.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <climits>
#include <stdexcept>

namespace hexquant::untangle_detail {

template <class F>
void ReducedAssembler::for_each_entry(int t, F&& f) const {
  const auto& tet = simplices_.tets[t];
  for (int a = 0; a < 12; ++a) {
    const std::size_t row = 3 * static_cast<std::size_t>(tet[a / 3]) + a % 3;
    for (std::size_t e = map_.row_begin[row]; e < map_.row_begin[row + 1]; ++e)
      f(a, map_.col[e], map_.coef[e]);
  }
}

ReducedAssembler::ReducedAssembler(const SimplexSet& simplices, const AffineMap& map,
                                   std::vector<int> active)
    : simplices_(simplices), map_(map), active_(std::move(active)) {
  build_pattern();
  build_slots();
  g_ = Eigen::VectorXd::Zero(map_.n_unknowns);
}

void ReducedAssembler::build_pattern() {
  const int n = map_.n_unknowns;
  const int na = static_cast<int>(active_.size());
  // The unknowns of every active simplex (sorted, unique), then the simplices of every unknown.
  std::vector<std::size_t> unk_begin(na + 1, 0);
  std::vector<std::vector<int>> unk_of(na);
  tbb::parallel_for(tbb::blocked_range<int>(0, na, 256), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k < r.end(); ++k) {
      std::vector<int>& u = unk_of[k];
      for_each_entry(active_[k], [&](int, int col, double) { u.push_back(col); });
      std::sort(u.begin(), u.end());
      u.erase(std::unique(u.begin(), u.end()), u.end());
    }
  });
  std::vector<std::size_t> inc_begin(n + 1, 0);
  for (int k = 0; k < na; ++k)
    for (int u : unk_of[k]) ++inc_begin[u + 1];
  for (int u = 0; u < n; ++u) inc_begin[u + 1] += inc_begin[u];
  std::vector<int> inc(inc_begin[n]);
  {
    std::vector<std::size_t> fill(inc_begin.begin(), inc_begin.end() - 1);
    for (int k = 0; k < na; ++k)
      for (int u : unk_of[k]) inc[fill[u]++] = k;
  }
  // Column c of the lower triangle: c and every larger unknown sharing a simplex with c.
  std::vector<std::vector<int>> rows(n);
  tbb::enumerable_thread_specific<std::vector<int>> markers(std::vector<int>(n, -1));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256), [&](const tbb::blocked_range<int>& r) {
    std::vector<int>& mark = markers.local();
    for (int c = r.begin(); c < r.end(); ++c) {
      std::vector<int>& rc = rows[c];
      rc.push_back(c);
      mark[c] = c;
      for (std::size_t i = inc_begin[c]; i < inc_begin[c + 1]; ++i)
        for (int u : unk_of[inc[i]])
          if (u > c && mark[u] != c) {
            mark[u] = c;
            rc.push_back(u);
          }
      std::sort(rc.begin(), rc.end());
    }
  });
  std::size_t nnz = 0;
  for (const auto& rc : rows) nnz += rc.size();
  if (nnz > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("untangle: the reduced Hessian has more than 2^31 entries");
  h_.resize(n, n);
  h_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = h_.outerIndexPtr();
  int* inner = h_.innerIndexPtr();
  outer[0] = 0;
  for (int c = 0; c < n; ++c) {
    std::copy(rows[c].begin(), rows[c].end(), inner + outer[c]);
    outer[c + 1] = outer[c] + static_cast<int>(rows[c].size());
  }
  std::fill(h_.valuePtr(), h_.valuePtr() + nnz, 0.0);
  diag_.resize(n);
  for (int c = 0; c < n; ++c) diag_[c] = outer[c];  // the smallest row of column c is c
}

void ReducedAssembler::build_slots() {
  const int na = static_cast<int>(active_.size());
  const int* outer = h_.outerIndexPtr();
  const int* inner = h_.innerIndexPtr();
  auto find = [&](int r, int c) {
    return static_cast<int>(std::lower_bound(inner + outer[c], inner + outer[c + 1], r) - inner);
  };
  // The entry pairs of a simplex in canonical order (entry a, entry b, row = col(a) >= col(b)).
  struct Entry {
    int a, col;
  };
  auto entries = [&](int t, std::vector<Entry>& out) {
    out.clear();
    for_each_entry(t, [&](int a, int col, double) { out.push_back({a, col}); });
  };
  std::vector<std::size_t> count(na + 1, 0);
  tbb::enumerable_thread_specific<std::vector<Entry>> scratch;
  tbb::parallel_for(tbb::blocked_range<int>(0, na, 256), [&](const tbb::blocked_range<int>& r) {
    std::vector<Entry>& e = scratch.local();
    for (int k = r.begin(); k < r.end(); ++k) {
      entries(active_[k], e);
      std::size_t c = 0;
      for (const Entry& p : e)
        for (const Entry& q : e) c += p.col >= q.col;
      count[k + 1] = c;
    }
  });
  slot_begin_.assign(na + 1, 0);
  for (int k = 0; k < na; ++k) slot_begin_[k + 1] = slot_begin_[k] + count[k + 1];
  slot_.resize(slot_begin_[na]);
  tbb::parallel_for(tbb::blocked_range<int>(0, na, 256), [&](const tbb::blocked_range<int>& r) {
    std::vector<Entry>& e = scratch.local();
    for (int k = r.begin(); k < r.end(); ++k) {
      entries(active_[k], e);
      std::size_t s = slot_begin_[k];
      for (const Entry& p : e)
        for (const Entry& q : e)
          if (p.col >= q.col) slot_[s++] = find(p.col, q.col);
    }
  });
}

void ReducedAssembler::assemble(const Local& local) {
  double* val = h_.valuePtr();
  std::fill(val, val + h_.nonZeros(), 0.0);
  g_.setZero();
  const int na = static_cast<int>(active_.size());
  constexpr int kChunk = 256;
  constexpr int kTokens = 8;
  struct Buffer {
    int begin = 0, end = 0;
    std::vector<Mat12, Eigen::aligned_allocator<Mat12>> h{kChunk};
    std::vector<Vec12, Eigen::aligned_allocator<Vec12>> g{kChunk};
  };
  std::vector<Buffer> buffers(kTokens);
  int next = 0, chunk = 0;
  // Tokens finish in order (the last filter is serial in order), so at most kTokens consecutive
  // chunks are alive and chunk i may reuse the buffer of chunk i - kTokens.
  tbb::parallel_pipeline(
      kTokens,
      tbb::make_filter<void, Buffer*>(tbb::filter_mode::serial_in_order,
                                      [&](tbb::flow_control& fc) -> Buffer* {
                                        if (next >= na) {
                                          fc.stop();
                                          return nullptr;
                                        }
                                        Buffer* b = &buffers[chunk++ % kTokens];
                                        b->begin = next;
                                        b->end = std::min(na, next + kChunk);
                                        next = b->end;
                                        return b;
                                      }) &
          tbb::make_filter<Buffer*, Buffer*>(tbb::filter_mode::parallel,
                                             [&](Buffer* b) {
                                               for (int k = b->begin; k < b->end; ++k) {
                                                 Mat12& h = b->h[k - b->begin];
                                                 Vec12& g = b->g[k - b->begin];
                                                 h.setZero();
                                                 g.setZero();
                                                 local(active_[k], h, g);
                                               }
                                               return b;
                                             }) &
          tbb::make_filter<Buffer*, void>(tbb::filter_mode::serial_in_order, [&](Buffer* b) {
            struct Entry {
              int a, col;
              double coef;
            };
            Entry e[64];
            for (int k = b->begin; k < b->end; ++k) {
              const Mat12& h = b->h[k - b->begin];
              const Vec12& g = b->g[k - b->begin];
              int ne = 0;
              std::vector<Entry> big;
              for_each_entry(active_[k], [&](int a, int col, double coef) {
                if (ne < 64) {
                  e[ne++] = {a, col, coef};
                } else {
                  if (big.empty()) big.assign(e, e + 64);
                  big.push_back({a, col, coef});
                  ++ne;
                }
              });
              const Entry* es = big.empty() ? e : big.data();
              std::size_t s = slot_begin_[k];
              for (int p = 0; p < ne; ++p) {
                g_[es[p].col] += es[p].coef * g[es[p].a];
                for (int q = 0; q < ne; ++q)
                  if (es[p].col >= es[q].col)
                    val[slot_[s++]] += es[p].coef * es[q].coef * h(es[p].a, es[q].a);
              }
            }
          }));
}

void ReducedAssembler::shift_diagonal(double delta) {
  double* val = h_.valuePtr();
  for (int d : diag_) val[d] += delta;
}

double ReducedAssembler::mean_diagonal() const {
  if (diag_.empty()) return 0;
  double s = 0;
  const double* val = h_.valuePtr();
  for (int d : diag_) s += val[d];
  return s / static_cast<double>(diag_.size());
}

}  // namespace hexquant::untangle_detail
