// SPDX-License-Identifier: MIT
// Node occurrences and half-patch boundary loops in block charts (layout.h).
#include "blockwise/layout.h"

namespace hexquant::blockwise {

int find_sector(const MotorcycleComplex& mc, NodeId n, BlockId b, const Vec3Q& p) {
  const auto& sectors = mc.nodes[n.idx].sectors;
  for (std::size_t s = 0; s < sectors.size(); ++s)
    if (sectors[s].block == b && sectors[s].position == p) return static_cast<int>(s);
  return -1;
}

Result<std::vector<LoopNode>> halfpatch_loop(const MotorcycleComplex& mc, const Occurrences& occ,
                                             HalfPatchId hp) {
  const Patch& patch = mc.patches[hp.patch().idx];
  const BlockId b = halfpatch_block(mc, hp);
  const std::vector<PatchSide> runs = halfpatch_sides(mc, hp);
  auto fail = [&](const std::string& why) {
    return make_error(ErrorCode::StageFailed,
                      "blockwise: patch " + std::to_string(hp.patch().idx) + " " + why,
                      {hp.patch().idx});
  };
  if (!b.is_valid() || runs.size() != 4) return fail("is not a rectangle of four sides");
  // The rectangle in the chart of b; the loop starts at the corner from which run 0 goes along
  // its direction and run 1 along its own.
  Vec3Q lo = patch.lo, hi = patch.hi;
  if (hp.side() == 1 && !patch.boundary) {
    const Vec3Q a = patch.transition.apply(patch.lo), c = patch.transition.apply(patch.hi);
    for (int k = 0; k < 3; ++k) {
      lo[k] = a[k] < c[k] ? a[k] : c[k];
      hi[k] = a[k] < c[k] ? c[k] : a[k];
    }
  }
  Vec3Q p = lo;
  for (int r = 0; r < 2; ++r) {
    const Dir d = runs[r].dir;
    if (d == kNoDir) return fail("has a side without direction");
    p[dir_axis(d)] = dir_sign(d) > 0 ? lo[dir_axis(d)] : hi[dir_axis(d)];
  }
  std::vector<LoopNode> out;
  for (int r = 0; r < 4; ++r) {
    for (HalfArcId ha : runs[r].halfarcs) {
      const NodeId n = halfarc_from(mc, ha);
      const int s = find_sector(mc, n, b, p);
      if (s < 0) return fail("has a node without a sector in block " + std::to_string(b.idx));
      out.push_back({n, occ.of(n, s), r, p});
      const Rational& len = mc.arcs[ha.arc().idx].length;
      const Dir d = runs[r].dir;
      p[dir_axis(d)] += dir_sign(d) > 0 ? len : Rational(-len);
    }
  }
  if (!(p == out.front().position)) return fail("does not close its boundary loop");
  return out;
}

}  // namespace hexquant::blockwise
