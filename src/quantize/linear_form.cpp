// SPDX-License-Identifier: MIT
#include "quantize/linear_form.h"

#include <queue>

#include "quantize/qchart.h"

namespace hexquant::quantize_detail {

void LinForm::add(int arc, std::int64_t k) {
  if (k == 0) return;
  const auto [it, inserted] = c.emplace(arc, k);
  if (!inserted && (it->second += k) == 0) c.erase(it);
}

LinForm& LinForm::operator+=(const LinForm& o) {
  for (const auto& [a, k] : o.c) add(a, k);
  return *this;
}

LinForm& LinForm::operator-=(const LinForm& o) {
  for (const auto& [a, k] : o.c) add(a, -k);
  return *this;
}

LinForm LinForm::operator-() const {
  LinForm r;
  for (const auto& [a, k] : c) r.c.emplace(a, -k);
  return r;
}

std::int64_t LinForm::eval(const std::vector<std::int64_t>& length) const {
  std::int64_t s = 0;
  for (const auto& [a, k] : c) s += k * length[a];
  return s;
}

LinVec& LinVec::operator+=(const LinVec& o) {
  for (int i = 0; i < 3; ++i) v[i] += o.v[i];
  return *this;
}

LinVec& LinVec::operator-=(const LinVec& o) {
  for (int i = 0; i < 3; ++i) v[i] -= o.v[i];
  return *this;
}

LinVec LinVec::step(Dir d, int arc) {
  LinVec r;
  r.v[dir_axis(d)].add(arc, dir_sign(d));
  return r;
}

LinVec rotate(Rotation r, const LinVec& x) {
  LinVec out;
  for (int i = 0; i < 3; ++i) out.v[i] = r.sign(i) > 0 ? x.v[r.axis(i)] : -x.v[r.axis(i)];
  return out;
}

LinBox LinBox::rotated(Rotation r) const {
  LinBox b{rotate(r, lo), rotate(r, hi)};
  for (int i = 0; i < 3; ++i)
    if (r.sign(i) < 0) std::swap(b.lo.v[i], b.hi.v[i]);
  return b;
}

std::vector<Row> separation_alternatives(const LinBox& a, const LinBox& b) {
  std::vector<Row> out;
  auto push = [&](const LinForm& f) {  // f >= 1
    if (f.is_zero()) return;
    Row r;
    r.rhs = 1;
    for (const auto& [arc, k] : f.c) {
      r.vars.push_back(arc);
      r.coeffs.push_back(static_cast<int>(k));
    }
    out.push_back(std::move(r));
  };
  for (int k = 0; k < 3; ++k) {
    push(b.lo.v[k] - a.hi.v[k]);
    push(a.lo.v[k] - b.hi.v[k]);
  }
  return out;
}

const std::vector<LinVec>& BlockForms::of(BlockId b) {
  if (done_[b.idx]) return cache_[b.idx];
  done_[b.idx] = 1;
  const Block& blk = ix_.mc.block(b);
  std::vector<LinVec>& pos = cache_[b.idx];
  pos.assign(blk.nodes.size(), LinVec{});
  std::vector<char> seen(blk.nodes.size(), 0);
  const int start = ix_.positions.find(b, blk.lo);
  for (int s = 0; s < static_cast<int>(blk.nodes.size()); ++s) {
    const int root = (s == 0 && start >= 0) ? start : s;
    if (seen[root]) continue;
    seen[root] = 1;
    std::queue<int> queue;
    queue.push(root);
    while (!queue.empty()) {
      const int o = queue.front();
      queue.pop();
      for (auto [k, end] : ix_.occurrence_arcs[b.idx][o]) {
        const BlockArc& ba = blk.arcs[k];
        const int other = ix_.arc_ends[b.idx][k][1 - end];
        if (other < 0 || seen[other]) continue;
        seen[other] = 1;
        const LinVec step = LinVec::step(ba.dir, ba.arc.idx);
        pos[other] = end == 0 ? pos[o] + step : pos[o] - step;
        queue.push(other);
      }
    }
  }
  return pos;
}

LinBox BlockForms::patch_box(HalfPatchId hp) {
  BlockId b;
  Vec3Q lo, hi;
  patch_box_in_block(ix_.mc, hp, b, lo, hi);
  const std::vector<LinVec>& pos = of(b);
  const int o_lo = ix_.positions.find(b, lo), o_hi = ix_.positions.find(b, hi);
  LinBox box;
  if (o_lo >= 0) box.lo = pos[o_lo];
  if (o_hi >= 0) box.hi = pos[o_hi];
  return box;
}

}  // namespace hexquant::quantize_detail
