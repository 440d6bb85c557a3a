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
#include <limits>
#include <map>
#include <set>

#include "quantize/entities.h"
#include "quantize/linear_form.h"
#include "quantize/quantize.h"
#include "quantize/separation.h"

namespace hexquant {
namespace {

using namespace quantize_detail;

struct Element {
  int entity = -1;
  int block_arc = -1;  // for arcs of links: index into Block::arcs
  HalfPatchId hp;      // for patches of regions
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
        el.hp = hp;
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

// One contact found by the flood: element x's zero-distance region, carried through the patches
// `hops` (in order, starting in x's block), meets element y.
struct Contact {
  const Element* x = nullptr;
  const Element* y = nullptr;
  std::vector<HalfPatchId> hops;
};

class ContactSearch {
 public:
  ContactSearch(const McIndex& ix, const EntityIndex& ent, const QCharts& q,
                const std::vector<std::int64_t>& len)
      : ix_(ix),
        mc_(ix.mc),
        ent_(ent),
        q_(q),
        len_(len),
        elements_(collect_elements(ix, ent, q, len)),
        lp_(link_params(mc_, ent, len)) {
    in_block_.resize(mc_.n_blocks());
    for (int i = 0; i < static_cast<int>(elements_.size()); ++i)
      in_block_[elements_[i].block.idx].push_back(i);
  }
  /// Calls f(contact) for every contact not explained by shared elements; stops when f returns
  /// false.
  template <class F>
  void run(F&& f) const;

 private:
  bool legit(const Element& x, const Element& y, const IBox& here, const QMap& map) const;

  const McIndex& ix_;
  const MotorcycleComplex& mc_;
  const EntityIndex& ent_;
  const QCharts& q_;
  const std::vector<std::int64_t>& len_;
  std::vector<Element> elements_;
  std::vector<LinkParam> lp_;
  std::vector<std::vector<int>> in_block_;
};

bool ContactSearch::legit(const Element& x, const Element& y, const IBox& here,
                          const QMap& map) const {
  const IBox back = map.inverse().apply(here);
  const int common_x = x.axes & rotate_mask(map.inverse().r, y.axes);
  const int common_y = y.axes & rotate_mask(map.r, x.axes);
  for (const IVec& p : shared_points(ix_, ent_, q_, lp_, x, y.entity))
    if (in_span(back, p, common_x)) return true;
  for (const IVec& p : shared_points(ix_, ent_, q_, lp_, y, x.entity))
    if (in_span(here, p, common_y)) return true;
  return false;
}

template <class F>
void ContactSearch::run(F&& f) const {
  struct Item {
    BlockId block;
    IBox box;
    QMap map;
    std::vector<HalfPatchId> hops;
  };
  for (const Element& x : elements_) {
    std::set<std::pair<int, IBox>> seen{{x.block.idx, x.box}};
    std::vector<Item> stack{{x.block, x.box, QMap{}, {}}};
    while (!stack.empty()) {
      const Item it = std::move(stack.back());
      stack.pop_back();
      for (int yi : in_block_[it.block.idx]) {
        const Element& y = elements_[yi];
        if (y.entity == x.entity || !y.box.intersects(it.box)) continue;
        if (legit(x, y, y.box.intersection(it.box), it.map)) continue;
        if (!f(Contact{&x, &y, it.hops})) return;
      }
      const Block& blk = mc_.block(it.block);
      for (int side = 0; side < 6; ++side) {
        for (HalfPatchId hp : blk.sides[side]) {
          const BlockId nb = halfpatch_block(mc_, hp.opposite());
          if (!nb.is_valid()) continue;
          const IBox pr = patch_qbox(mc_, ix_.positions, q_, hp);
          if (!pr.intersects(it.box)) continue;
          const QTransition t = patch_qtransition(mc_, ix_.positions, q_, hp);
          const IBox nf = pr.intersection(it.box).rotated(t.rotation).moved(t.translation);
          if (!seen.insert({nb.idx, nf}).second) continue;
          Item next{nb, nf, it.map.then(t), it.hops};
          next.hops.push_back(hp);
          stack.push_back(std::move(next));
        }
      }
    }
  }
}

// The exact cut for one contact: the boxes the flood intersected (x's element, every patch it
// passed, y's element), brought into x's block chart as linear forms, must have an empty common
// intersection; for axis-aligned boxes that is "some box ends below another one in some axis".
// Alternatives the current lengths miss by more than one unit are left out unless none is at
// one unit (as for the discovery's disjunctions).
Disjunction contact_cut(const McIndex& ix, BlockForms& forms, const Contact& c,
                        const std::vector<std::int64_t>& len, bool all_alternatives) {
  const MotorcycleComplex& mc = ix.mc;
  auto element_box = [&](const Element& e) {
    if (e.hp.is_valid()) return forms.patch_box(e.hp);
    const BlockArc& ba = mc.block(e.block).arcs[e.block_arc];
    const LinVec from = forms.of(e.block)[ix.arc_ends[e.block.idx][e.block_arc][0]];
    const LinVec to = from + LinVec::step(ba.dir, ba.arc.idx);
    return dir_sign(ba.dir) > 0 ? LinBox{from, to} : LinBox{to, from};
  };
  Rotation r;  // accumulated map x's chart -> current block's chart: p -> r p + t
  LinVec t;
  auto back = [&](const LinBox& b) {  // current block chart -> x's chart
    LinVec mt;
    mt -= t;
    return b.moved(mt).rotated(r.inverse());
  };
  std::vector<LinBox> boxes{element_box(*c.x)};
  BlockId b = c.x->block;
  for (HalfPatchId hp : c.hops) {
    boxes.push_back(back(forms.patch_box(hp)));
    const Transition tr = halfpatch_transition(mc, hp);
    BlockId pb;
    Vec3Q lo, hi;
    patch_box_in_block(mc, hp, pb, lo, hi);
    const BlockId nb = halfpatch_block(mc, hp.opposite());
    const int o0 = ix.positions.find(pb, lo), o1 = ix.positions.find(nb, tr.apply(lo));
    LinVec step;
    if (o0 >= 0 && o1 >= 0) step = forms.of(nb)[o1] - rotate(tr.rotation, forms.of(pb)[o0]);
    t = rotate(tr.rotation, t) + step;
    r = tr.rotation * r;
    b = nb;
  }
  boxes.push_back(back(element_box(*c.y)));
  std::vector<std::pair<std::int64_t, Row>> alts;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = 0; j < boxes.size(); ++j) {
      if (i == j) continue;
      for (int k = 0; k < 3; ++k) {
        const LinForm f = boxes[i].lo.v[k] - boxes[j].hi.v[k];  // box i above box j: f >= 1
        if (f.is_zero()) continue;
        Row row;
        row.rhs = 1;
        for (const auto& [a, coef] : f.c) {
          row.vars.push_back(a);
          row.coeffs.push_back(static_cast<int>(coef));
        }
        alts.push_back({f.eval(len), std::move(row)});
      }
    }
  std::int64_t best = std::numeric_limits<std::int64_t>::min();
  for (const auto& [v, row] : alts) best = std::max(best, v);
  Disjunction d;
  if (best >= 1) return d;  // the forms disagree with the flood: no cut (reported by the caller)
  const std::int64_t keep = best == 0 ? 0 : best;
  std::set<std::pair<std::vector<int>, std::vector<int>>> seen;
  for (auto& [v, row] : alts)
    if ((all_alternatives || v == keep) && seen.insert({row.vars, row.coeffs}).second)
      d.alternatives.push_back(std::move(row));
  return d;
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
  // Every singular or feature arc of the complex belongs to a critical link, read from the arc
  // flags themselves (not from how the entities were formed): an arc left out would escape
  // conditions (i) and (ii) in the checker and in the discovery alike.
  for (int a = 0; a < mc.n_arcs(); ++a) {
    if ((mc.arcs[a].singular || mc.arcs[a].feature) && ent.arc_link[a] < 0) {
      valid = false;
      fail("arc " + std::to_string(a) + (mc.arcs[a].singular ? " (singular)" : " (feature)") +
           " is on no critical link");
    }
  }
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
  std::set<std::pair<int, int>> reported;
  ContactSearch(ix, ent, q, len).run([&](const Contact& c) {
    valid = false;
    const auto key = std::minmax(c.x->entity, c.y->entity);
    if (reported.insert(key).second) fail(c.x->name + " and " + c.y->name + " coincide (type ii)");
    return true;
  });
  // (iii), (iv) generator cycles (12).
  for (const LazyRow& r : find_topology_violations(mc, generator_cycles(ix, ent), len)) {
    valid = false;
    fail(r.what + " collapses (type iii/iv)");
  }
  out.valid = valid;
  return out;
}

namespace quantize_detail {

std::vector<LazyRow> find_checker_violations(const McIndex& ix, const EntityIndex& ent,
                                             const QCharts& q,
                                             const std::vector<std::int64_t>& length, int max_rows,
                                             bool all_alternatives) {
  std::vector<LazyRow> out;
  BlockForms forms(ix);
  std::set<std::pair<int, int>> pairs;
  ContactSearch(ix, ent, q, length).run([&](const Contact& c) {
    if (!pairs.insert(std::minmax(c.x->entity, c.y->entity)).second) return true;
    LazyRow row;
    row.what = c.x->name + " / " + c.y->name + " (found by the checker after " +
               std::to_string(c.hops.size()) + " patches)";
    row.exact.push_back(contact_cut(ix, forms, c, length, all_alternatives));
    out.push_back(std::move(row));
    return static_cast<int>(out.size()) < max_rows;
  });
  return out;
}

}  // namespace quantize_detail
}  // namespace hexquant
