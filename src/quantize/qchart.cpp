// SPDX-License-Identifier: MIT
#include "quantize/qchart.h"

#include <algorithm>
#include <queue>

namespace hexquant::quantize_detail {

IBox IBox::span(const IVec& a, const IVec& b) {
  IBox r;
  for (int i = 0; i < 3; ++i) {
    r.lo[i] = std::min(a[i], b[i]);
    r.hi[i] = std::max(a[i], b[i]);
  }
  return r;
}

bool IBox::intersects(const IBox& o) const {
  for (int i = 0; i < 3; ++i) {
    if (hi[i] < o.lo[i] || o.hi[i] < lo[i]) return false;
  }
  return true;
}

IBox IBox::intersection(const IBox& o) const {
  IBox r;
  for (int i = 0; i < 3; ++i) {
    r.lo[i] = std::max(lo[i], o.lo[i]);
    r.hi[i] = std::min(hi[i], o.hi[i]);
  }
  return r;
}

bool IBox::contains(const IBox& o) const {
  for (int i = 0; i < 3; ++i) {
    if (o.lo[i] < lo[i] || o.hi[i] > hi[i]) return false;
  }
  return true;
}

IBox IBox::rotated(Rotation r) const {
  return span(rotate(r, lo), rotate(r, hi));
}

bool PositionIndex::Less::operator()(const Vec3Q& a, const Vec3Q& b) const {
  for (int i = 0; i < 3; ++i) {
    const int c = cmp(a[i], b[i]);
    if (c != 0) return c < 0;
  }
  return false;
}

PositionIndex::PositionIndex(const MotorcycleComplex& mc) : per_block_(mc.n_blocks()) {
  for (int b = 0; b < mc.n_blocks(); ++b) {
    const auto& nodes = mc.blocks[b].nodes;
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
      per_block_[b].emplace(nodes[i].position, i);
  }
}

int PositionIndex::find(BlockId b, const Vec3Q& p) const {
  const auto& m = per_block_[b.idx];
  const auto it = m.find(p);
  return it == m.end() ? -1 : it->second;
}

namespace {

Vec3Q arc_to_position(const BlockArc& ba, const Rational& length) {
  Vec3Q p = ba.from;
  const int axis = dir_axis(ba.dir);
  if (dir_sign(ba.dir) > 0) {
    p[axis] += length;
  } else {
    p[axis] -= length;
  }
  return p;
}

}  // namespace

std::int64_t QCharts::hexes() const {
  std::int64_t n = 0;
  for (const auto& b : blocks) n += b.extent[0] * b.extent[1] * b.extent[2];
  return n;
}

QCharts build_qcharts(const MotorcycleComplex& mc, const PositionIndex& index,
                      const std::vector<std::int64_t>& length) {
  QCharts q;
  q.blocks.resize(mc.n_blocks());
  std::vector<std::vector<std::pair<int, int>>> adj;  // occurrence -> (block arc, end)
  for (int bi = 0; bi < mc.n_blocks(); ++bi) {
    const Block& b = mc.blocks[bi];
    BlockQChart& qc = q.blocks[bi];
    for (int axis = 0; axis < 3; ++axis) {
      std::int64_t e = 0;
      for (HalfArcId ha : b.edges[4 * axis]) e += length[ha.arc().idx];
      qc.extent[axis] = e;
    }
    const int n_occ = static_cast<int>(b.nodes.size());
    adj.assign(n_occ, {});
    std::vector<std::array<int, 2>> ends(b.arcs.size(), {-1, -1});
    for (int k = 0; k < static_cast<int>(b.arcs.size()); ++k) {
      const BlockArc& ba = b.arcs[k];
      ends[k][0] = index.find(BlockId(bi), ba.from);
      ends[k][1] = index.find(BlockId(bi), arc_to_position(ba, mc.arc(ba.arc).length));
      if (ends[k][0] < 0 || ends[k][1] < 0) {
        qc.consistent = false;
        continue;
      }
      adj[ends[k][0]].push_back({k, 0});
      adj[ends[k][1]].push_back({k, 1});
    }
    qc.node_position.assign(n_occ, IVec{0, 0, 0});
    std::vector<char> seen(n_occ, 0);
    // Start at the lo corner (q-position 0); a boundary sphere is connected, but scan all
    // occurrences in case a block boundary has several components (it would be reported anyway).
    int start = index.find(BlockId(bi), b.lo);
    for (int s = 0; s < n_occ; ++s) {
      const int root = (s == 0 && start >= 0) ? start : s;
      if (seen[root]) continue;
      seen[root] = 1;
      std::queue<int> queue;
      queue.push(root);
      while (!queue.empty()) {
        const int o = queue.front();
        queue.pop();
        for (auto [k, end] : adj[o]) {
          const BlockArc& ba = b.arcs[k];
          const IVec step = scaled_dir(ba.dir, length[ba.arc.idx]);
          const int other = ends[k][1 - end];
          const IVec p = end == 0 ? qc.node_position[o] + step : qc.node_position[o] - step;
          if (!seen[other]) {
            seen[other] = 1;
            qc.node_position[other] = p;
            queue.push(other);
          } else if (qc.node_position[other] != p) {
            qc.consistent = false;
          }
        }
      }
    }
    qc.arc_from.resize(b.arcs.size());
    for (int k = 0; k < static_cast<int>(b.arcs.size()); ++k) {
      qc.arc_from[k] = ends[k][0] >= 0 ? qc.node_position[ends[k][0]] : IVec{0, 0, 0};
    }
    q.consistent = q.consistent && qc.consistent;
  }
  return q;
}

// Box of halfpatch hp in the input chart of block b = halfpatch_block(hp) (inner block for the
// outside of a boundary patch).
void patch_box_in_block(const MotorcycleComplex& mc, HalfPatchId hp, BlockId& b, Vec3Q& lo,
                        Vec3Q& hi) {
  const Patch& p = mc.patch(hp.patch());
  const bool other_side = hp.side() == 1 && p.blocks[1].is_valid();
  b = other_side ? p.blocks[1] : p.blocks[0];
  lo = p.lo;
  hi = p.hi;
  if (other_side) {
    const Vec3Q a = p.transition.apply(p.lo), c = p.transition.apply(p.hi);
    for (int i = 0; i < 3; ++i) {
      lo[i] = cmp(a[i], c[i]) < 0 ? a[i] : c[i];
      hi[i] = cmp(a[i], c[i]) < 0 ? c[i] : a[i];
    }
  }
}

IBox patch_qbox(const MotorcycleComplex& mc, const PositionIndex& index, const QCharts& q,
                HalfPatchId hp) {
  BlockId b;
  Vec3Q lo, hi;
  patch_box_in_block(mc, hp, b, lo, hi);
  const auto& qc = q.blocks[b.idx];
  IBox box;
  bool first = true;
  for (int corner = 0; corner < 8; ++corner) {
    Vec3Q p;
    for (int i = 0; i < 3; ++i) p[i] = (corner >> i) & 1 ? hi[i] : lo[i];
    const int o = index.find(b, p);
    if (o < 0) continue;  // off-plane combinations of a degenerate box repeat the same corners
    const IVec x = qc.node_position[o];
    if (first) {
      box = IBox::point(x);
      first = false;
    } else {
      box = IBox::span(
          IVec{std::min(box.lo[0], x[0]), std::min(box.lo[1], x[1]), std::min(box.lo[2], x[2])},
          IVec{std::max(box.hi[0], x[0]), std::max(box.hi[1], x[1]), std::max(box.hi[2], x[2])});
    }
  }
  return box;
}

QTransition patch_qtransition(const MotorcycleComplex& mc, const PositionIndex& index,
                              const QCharts& q, HalfPatchId hp) {
  QTransition t;
  const Transition tr = halfpatch_transition(mc, hp);
  t.rotation = tr.rotation;
  BlockId b;
  Vec3Q lo, hi;
  patch_box_in_block(mc, hp, b, lo, hi);
  const BlockId other = halfpatch_block(mc, hp.opposite());
  if (!other.is_valid()) return t;
  const int o0 = index.find(b, lo);
  const int o1 = index.find(other, tr.apply(lo));
  if (o0 < 0 || o1 < 0) return t;
  t.translation =
      q.blocks[other.idx].node_position[o1] - rotate(t.rotation, q.blocks[b.idx].node_position[o0]);
  return t;
}

}  // namespace hexquant::quantize_detail
