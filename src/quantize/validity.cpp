// SPDX-License-Identifier: MIT
// Independent validity check of a quantization (paper Sec. 5.3, conditions i-iv). It shares no
// search code with the constraint discovery: instead of monotone arc paths it floods, for every
// element x of a critical entity, the zero-distance region of x through the blocks (a box in each
// block's q-chart, passed on through every patch whose q-rectangle it touches, Sec. 5.1's
// zero-block picture) and reports every contact with an element of another critical entity that
// is not explained by elements the two share in the complex.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "quantize/entities.h"
#include "quantize/quantize.h"
#include "quantize/separation.h"

namespace hexquant {
namespace {

using namespace quantize_detail;

struct Element {
  int entity = -1;
  int block_arc = -1;  // for arcs of links: index into Block::arcs
  BlockId block;
  IBox box;             // in the block's q-chart
  std::set<int> nodes;  // MC nodes of the element
  std::set<int> arcs;   // MC arcs of the element (the arc itself, or the patch boundary)
  int axes = 0;         // axes along which it extends (bit mask)
  std::string name;
};

// Affine map of q-charts: x -> R x + t.
struct QMap {
  Rotation r;
  IVec t{0, 0, 0};
  IVec apply(const IVec& x) const { return rotate(r, x) + t; }
  IBox apply(const IBox& b) const { return b.rotated(r).moved(t); }
  QMap then(const QTransition& s) const {
    return {s.rotation * r, rotate(s.rotation, t) + s.translation};
  }
  QMap inverse() const {
    const Rotation ri = r.inverse();
    const IVec m = rotate(ri, t);
    return {ri, {-m[0], -m[1], -m[2]}};
  }
};

// The elements of every critical entity, per block occurrence.
std::vector<Element> collect_elements(const McIndex& ix, const EntityIndex& ent, const QCharts& q,
                                      const std::vector<std::int64_t>& len) {
  const MotorcycleComplex& mc = ix.mc;
  std::vector<Element> out;
  for (int b = 0; b < mc.n_blocks(); ++b) {
    const Block& blk = mc.blocks[b];
    for (int k = 0; k < static_cast<int>(blk.arcs.size()); ++k) {
      const BlockArc& ba = blk.arcs[k];
      const int e = ent.arc_link[ba.arc.idx];
      if (e < 0) continue;
      Element el;
      el.entity = e;
      el.block = BlockId(b);
      el.block_arc = k;
      const IVec from = q.blocks[b].arc_from[k];
      el.box = IBox::span(from, from + scaled_dir(ba.dir, len[ba.arc.idx]));
      el.nodes = {mc.arc(ba.arc).from.idx, mc.arc(ba.arc).to.idx};
      el.axes = 1 << dir_axis(ba.dir);
      el.arcs = {ba.arc.idx};
      el.name = "arc " + std::to_string(ba.arc.idx) + " of " + ent.entities[e].name;
      out.push_back(std::move(el));
    }
    for (int side = 0; side < 6; ++side) {
      for (HalfPatchId hp : blk.sides[side]) {
        const int e = ent.patch_region[hp.patch().idx];
        if (e < 0) continue;
        Element el;
        el.entity = e;
        el.block = BlockId(b);
        el.box = patch_qbox(mc, ix.positions, q, hp);
        el.axes = 7 & ~(1 << dir_axis(side));
        for (const auto& loop : mc.patch(hp.patch()).loops)
          for (HalfArcId ha : loop) {
            el.arcs.insert(ha.arc().idx);
            el.nodes.insert(halfarc_from(mc, ha).idx);
          }
        el.name = "patch " + std::to_string(hp.patch().idx) + " of " + ent.entities[e].name;
        out.push_back(std::move(el));
      }
    }
  }
  return out;
}

// Zero-length paths inside D1 u D2 (paper Sec. 5.3.2): two entities may touch where they meet in
// the complex, and along their common directions from there (two links through a shared node
// along their common line, a link on a region plane, two regions along their common line). The
// candidates are the nodes shared by both entities: the ones on x itself, and, for an arc of a
// (straight) link, its shared nodes carried along the link by the link's arc lengths.
struct LinkParam {
  std::map<int, std::int64_t> t;  // node -> parameter along the link (cyclic links skipped)
  std::map<int, int> index;       // arc -> position in the link
};

std::vector<LinkParam> link_params(const MotorcycleComplex& mc, const EntityIndex& ent,
                                   const std::vector<std::int64_t>& len) {
  std::vector<LinkParam> out(ent.entities.size());
  for (std::size_t e = 0; e < ent.entities.size(); ++e) {
    const Entity& en = ent.entities[e];
    if (en.kind != Entity::Kind::Link || en.cyclic) continue;
    std::int64_t t = 0;
    for (std::size_t i = 0; i < en.halfarcs.size(); ++i) {
      const HalfArcId ha = en.halfarcs[i];
      out[e].t.emplace(halfarc_from(mc, ha).idx, t);
      out[e].index.emplace(ha.arc().idx, static_cast<int>(i));
      t += len[ha.arc().idx];
      out[e].t.emplace(halfarc_to(mc, ha).idx, t);
    }
  }
  return out;
}

bool in_entity(const EntityIndex& ent, int node, int entity) {
  const auto& es = ent.node_entities[node];
  return std::find(es.begin(), es.end(), entity) != es.end();
}

std::vector<IVec> shared_points(const McIndex& ix, const EntityIndex& ent, const QCharts& q,
                                const std::vector<LinkParam>& lp, const Element& x, int other) {
  std::vector<IVec> out;
  const MotorcycleComplex& mc = ix.mc;
  const Block& blk = mc.block(x.block);
  for (int o = 0; o < static_cast<int>(blk.nodes.size()); ++o) {
    const int n = blk.nodes[o].node.idx;
    if (!x.nodes.count(n) || !in_entity(ent, n, other)) continue;
    const IVec p = q.blocks[x.block.idx].node_position[o];
    if (x.box.contains(IBox::point(p))) out.push_back(p);
  }
  if (x.block_arc >= 0 && !lp[x.entity].t.empty()) {
    const LinkParam& p = lp[x.entity];
    const BlockArc& ba = blk.arcs[x.block_arc];
    const auto it = p.index.find(ba.arc.idx);
    if (it != p.index.end()) {
      const HalfArcId ha = ent.entities[x.entity].halfarcs[it->second];
      const Dir u = ha.side() == 0 ? ba.dir : negate_dir(ba.dir);
      const std::int64_t t_from = p.t.at(mc.arc(ba.arc).from.idx);
      const IVec q_from = q.blocks[x.block.idx].arc_from[x.block_arc];
      for (const auto& [node, t] : p.t)
        if (in_entity(ent, node, other)) out.push_back(q_from + scaled_dir(u, t - t_from));
    }
  }
  return out;
}

int rotate_mask(Rotation r, int mask) {
  int out = 0;
  for (int k = 0; k < 3; ++k) {
    int sign = 0;
    if ((mask >> k) & 1) out |= 1 << r.image_of_axis(k, sign);
  }
  return out;
}

// S lies in the affine subspace through p spanned by `axes`.
bool in_span(const IBox& s, const IVec& p, int axes) {
  for (int k = 0; k < 3; ++k) {
    if ((axes >> k) & 1) continue;
    if (s.lo[k] != p[k] || s.hi[k] != p[k]) return false;
  }
  return true;
}

}  // namespace

std::int64_t quantized_hexes(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length) {
  std::int64_t n = 0;
  for (const Block& b : mc.blocks) {
    std::int64_t e[3] = {0, 0, 0};
    for (int axis = 0; axis < 3; ++axis)
      for (HalfArcId ha : b.edges[4 * axis]) e[axis] += length[ha.arc().idx];
    n += e[0] * e[1] * e[2];
  }
  return n;
}

QuantizationCheck check_quantization(const MotorcycleComplex& mc,
                                     const std::vector<std::int64_t>& len) {
  QuantizationCheck out;
  auto fail = [&](std::string s) {
    if (out.violations.size() < 50) out.violations.push_back(std::move(s));
  };
  if (static_cast<int>(len.size()) != mc.n_arcs()) {
    fail("expected one length per arc");
    return out;
  }
  // Consistency (7): opposite sides of every patch; (8): every block edge.
  bool consistent = true;
  for (int p = 0; p < mc.n_patches(); ++p) {
    const auto sides = halfpatch_sides(mc, HalfPatchId(PatchId(p), 0));
    if (sides.size() != 4) {
      consistent = false;
      fail("patch " + std::to_string(p) + " does not have four sides");
      continue;
    }
    for (int i = 0; i < 2; ++i) {
      std::int64_t a = 0, b = 0;
      for (HalfArcId ha : sides[i].halfarcs) a += len[ha.arc().idx];
      for (HalfArcId ha : sides[i + 2].halfarcs) b += len[ha.arc().idx];
      if (a != b) {
        consistent = false;
        fail("patch " + std::to_string(p) + " is not rectangular (eq. 7): sides " +
             std::to_string(a) + " and " + std::to_string(b));
      }
    }
  }
  for (int b = 0; b < mc.n_blocks(); ++b) {
    for (int e = 0; e < 12; ++e) {
      std::int64_t s = 0;
      for (HalfArcId ha : mc.blocks[b].edges[e]) s += len[ha.arc().idx];
      if (s < 0) {
        consistent = false;
        fail("block " + std::to_string(b) + " has negative extent on edge " + std::to_string(e) +
             " (eq. 8)");
      }
    }
  }
  out.consistent = consistent;
  if (!consistent) return out;

  const McIndex ix(mc);
  const EntityIndex ent = collect_entities(mc);
  const QCharts q = build_qcharts(mc, ix.positions, len);
  if (!q.consistent) {
    out.consistent = false;
    fail("q-charts are not path independent");
    return out;
  }
  bool valid = true;
  // (i) links must not collapse (10).
  for (const Entity& e : ent.entities) {
    if (e.kind != Entity::Kind::Link) continue;
    std::int64_t s = 0;
    for (HalfArcId ha : e.halfarcs) s += len[ha.arc().idx];
    if (s <= 0) {
      valid = false;
      fail(e.name + " collapses (sum of its arc lengths " + std::to_string(s) + ")");
    }
  }
  // (ii) contacts between distinct critical entities in the zero-distance regions.
  const std::vector<Element> elements = collect_elements(ix, ent, q, len);
  std::vector<std::vector<int>> elements_in_block(mc.n_blocks());
  for (int i = 0; i < static_cast<int>(elements.size()); ++i)
    elements_in_block[elements[i].block.idx].push_back(i);
  const std::vector<LinkParam> lp = link_params(mc, ent, len);
  std::set<std::pair<int, int>> reported;
  for (int xi = 0; xi < static_cast<int>(elements.size()); ++xi) {
    const Element& x = elements[xi];
    std::set<std::pair<int, IBox>> seen;
    std::vector<std::tuple<BlockId, IBox, QMap, std::string>> stack{
        {x.block, x.box, QMap{}, std::to_string(x.block.idx)}};
    seen.insert({x.block.idx, x.box});
    while (!stack.empty()) {
      auto [b, f, map, chain] = stack.back();
      stack.pop_back();
      for (int yi : elements_in_block[b.idx]) {
        const Element& y = elements[yi];
        if (y.entity == x.entity || !y.box.intersects(f)) continue;
        const IBox here = y.box.intersection(f);
        const IBox back = map.inverse().apply(here);
        const int common_x = x.axes & rotate_mask(map.inverse().r, y.axes);
        const int common_y = y.axes & rotate_mask(map.r, x.axes);
        bool legit = false;
        for (const IVec& p : shared_points(ix, ent, q, lp, x, y.entity))
          legit = legit || in_span(back, p, common_x);
        for (const IVec& p : shared_points(ix, ent, q, lp, y, x.entity))
          legit = legit || in_span(here, p, common_y);
        if (legit) continue;
        if (std::getenv("HEXQUANT_DEBUG_CHECK")) {
          auto bs = [](const IBox& b) {
            return "[" + std::to_string(b.lo[0]) + "," + std::to_string(b.lo[1]) + "," +
                   std::to_string(b.lo[2]) + " .. " + std::to_string(b.hi[0]) + "," +
                   std::to_string(b.hi[1]) + "," + std::to_string(b.hi[2]) + "]";
          };
          std::string sh;
          for (const IVec& p : shared_points(ix, ent, q, lp, x, y.entity)) sh += bs(IBox::point(p));
          std::fprintf(stderr,
                       "DBG %s (block %d box %s) vs %s (block %d box %s) here %s back %s shared %s "
                       "chain %s\n",
                       x.name.c_str(), x.block.idx, bs(x.box).c_str(), y.name.c_str(), b.idx,
                       bs(y.box).c_str(), bs(here).c_str(), bs(back).c_str(), sh.c_str(),
                       chain.c_str());
        }
        valid = false;
        const auto key = std::minmax(x.entity, y.entity);
        if (reported.insert(key).second) fail(x.name + " and " + y.name + " coincide (type ii)");
      }
      const Block& blk = mc.block(b);
      for (int side = 0; side < 6; ++side) {
        for (HalfPatchId hp : blk.sides[side]) {
          const BlockId nb = halfpatch_block(mc, hp.opposite());
          if (!nb.is_valid()) continue;
          const IBox pr = patch_qbox(mc, ix.positions, q, hp);
          if (!pr.intersects(f)) continue;
          const QTransition t = patch_qtransition(mc, ix.positions, q, hp);
          const IBox nf = pr.intersection(f).rotated(t.rotation).moved(t.translation);
          if (seen.insert({nb.idx, nf}).second)
            stack.push_back(
                {nb, nf, map.then(t),
                 chain + " -p" + std::to_string(hp.patch().idx) + "-> " + std::to_string(nb.idx)});
        }
      }
    }
  }
  // (iii), (iv) generator cycles (12).
  for (const LazyRow& r : find_topology_violations(mc, generator_cycles(ix, ent), len)) {
    valid = false;
    fail(r.what + " collapses (type iii/iv)");
  }
  out.valid = valid;
  return out;
}

}  // namespace hexquant
