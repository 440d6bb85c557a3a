// SPDX-License-Identifier: MIT
// Independent exact checks of a layout (layout.h check_layout): they re-derive every occurrence
// from the public complex data and test the claims of the collapse plan one by one.
#include <map>
#include <string>

#include "blockwise/layout.h"

namespace hexquant::blockwise {
namespace {

bool is_integer(const Rational& q) {
  return q.get_den() == 1;
}

Error failure(const std::string& what) {
  return make_error(ErrorCode::CheckFailed, "blockwise layout: " + what);
}

std::string vec(const Vec3Q& v) {
  return "(" + to_string(v[0]) + ", " + to_string(v[1]) + ", " + to_string(v[2]) + ")";
}

Result<bool> check_arcs(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length,
                        const Layout& lay) {
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    for (const ArcWedge& w : arc.wedges) {
      Vec3Q to = w.from;
      const int k = dir_axis(w.dir);
      to[k] += dir_sign(w.dir) > 0 ? arc.length : Rational(-arc.length);
      const int sf = find_sector(mc, arc.from, w.block, w.from);
      const int st = find_sector(mc, arc.to, w.block, to);
      if (sf < 0 || st < 0) return failure("arc " + std::to_string(a) + " has no end occurrence");
      const int of = lay.occ.of(arc.from, sf), ot = lay.occ.of(arc.to, st);
      const Vec3Q& x0 = lay.position[of];
      const Vec3Q& x1 = lay.position[ot];
      for (int j = 0; j < 3; ++j) {
        const std::int64_t dq = lay.quantized[ot][j] - lay.quantized[of][j];
        const std::int64_t want = j == k ? dir_sign(w.dir) * length[a] : 0;
        if (dq != want) return failure("arc " + std::to_string(a) + " does not have its length");
        if (j != k && length[a] == 0 && x0[j] != x1[j])
          return failure("zero arc " + std::to_string(a) + " is not axis-aligned in the layout");
      }
      const Rational len = dir_sign(w.dir) > 0 ? Rational(x1[k] - x0[k]) : Rational(x0[k] - x1[k]);
      if (sgn(len) <= 0) {
        return failure("arc " + std::to_string(a) + " (length " + std::to_string(length[a]) +
                       ") has layout length " + to_string(len) + " <= 0");
      }
      if (arc.singular || arc.feature) {
        for (int j = 0; j < 3; ++j) {
          if (j != k && (!is_integer(x0[j]) || x0[j] != x1[j])) {
            return failure(std::string(arc.singular ? "singular" : "feature") + " arc " +
                           std::to_string(a) + " is not on an integer line: " + vec(x0) + " " +
                           vec(x1));
          }
        }
      }
    }
  }
  return true;
}

// Each node occurrence on a side of its block box in the seamless chart stays on that side of the
// quantized box (a node inside may reach a side through zero arcs).
Result<bool> check_blocks(const MotorcycleComplex& mc, const Layout& lay) {
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    for (std::size_t s = 0; s < node.sectors.size(); ++s) {
      const NodeSector& sec = node.sectors[s];
      const int o = lay.occ.of(NodeId(n), static_cast<int>(s));
      const Vec3i& q = lay.quantized[o];
      const int b = sec.block.idx;
      const Block& block = mc.blocks[b];
      for (int k = 0; k < 3; ++k) {
        if (lay.qbox_lo[b][k] == lay.qbox_hi[b][k]) continue;
        const bool lo = sec.position[k] == block.lo[k], hi = sec.position[k] == block.hi[k];
        if ((lo && q[k] != lay.qbox_lo[b][k]) || (hi && q[k] != lay.qbox_hi[b][k])) {
          return failure("node " + std::to_string(n) + " moves to another side of block " +
                         std::to_string(b) + "'s box (axis " + std::to_string(k) + ": seamless " +
                         to_string(sec.position[k]) + " in [" + to_string(block.lo[k]) + ", " +
                         to_string(block.hi[k]) + "], quantized " + std::to_string(q[k]) + " in [" +
                         std::to_string(lay.qbox_lo[b][k]) + ", " +
                         std::to_string(lay.qbox_hi[b][k]) + "])");
        }
      }
      const Vec3Q& x = lay.position[o];
      if (node.feature && !(is_integer(x[0]) && is_integer(x[1]) && is_integer(x[2])))
        return failure("feature node " + std::to_string(n) + " is not on an integer point");
    }
  }
  return true;
}

Result<bool> check_patches(const MotorcycleComplex& mc, const Layout& lay) {
  std::map<int, Vec3Q> translation;  // per halfpatch
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    for (const NodeSectorLink& l : node.links) {
      const Vec3Q& xa = lay.position[lay.occ.of(NodeId(n), l.a)];
      const Patch& patch = mc.patches[l.halfpatch.patch().idx];
      const int normal = dir_axis(halfpatch_normal(mc, l.halfpatch));
      if ((l.b < 0 || patch.feature) && !is_integer(xa[normal])) {
        return failure(std::string(l.b < 0 ? "boundary" : "feature") + " patch " +
                       std::to_string(l.halfpatch.patch().idx) + " is not on an integer plane");
      }
      if (l.b < 0) continue;
      const Vec3Q& xb = lay.position[lay.occ.of(NodeId(n), l.b)];
      const Transition tr = halfpatch_transition(mc, l.halfpatch);
      const Vec3Q t = xb - tr.rotation.apply(xa);
      for (int k = 0; k < 3; ++k) {
        if (!is_integer(t[k]))
          return failure("the translation across patch " + std::to_string(l.halfpatch.patch().idx) +
                         " is not integer: " + vec(t));
      }
      const auto [it, fresh] = translation.emplace(l.halfpatch.idx, t);
      if (!fresh && !(it->second == t)) {
        return failure("the nodes of patch " + std::to_string(l.halfpatch.patch().idx) +
                       " disagree on its translation");
      }
    }
  }
  return true;
}

}  // namespace

Result<bool> check_layout(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length,
                          const Layout& lay) {
  if (static_cast<int>(lay.position.size()) != lay.occ.count())
    return failure("wrong number of node occurrences");
  auto r = check_arcs(mc, length, lay);
  if (!r) return r;
  r = check_blocks(mc, lay);
  if (!r) return r;
  return check_patches(mc, lay);
}

}  // namespace hexquant::blockwise
