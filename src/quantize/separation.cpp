// SPDX-License-Identifier: MIT
// Critical-path discovery (paper Sec. 5.4): for every critical entity c and every direction d
// perpendicular to it, a Dijkstra forest of weakly d-monotone arc paths (never walking in -d),
// rooted at the nodes of c (walking along c itself is free), restricted to the blocks at zero
// q-distance from c (R0(c)). The first critical element c' reached whose q-box meets I(c) in the
// common q-chart yields constraint (11) over the path's arcs perpendicular to c and c'.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <set>

#include "quantize/linear_form.h"
#include "quantize/separation.h"

namespace hexquant::quantize_detail {
namespace {

// A search state: a node sector with the rotation from its block chart into the start chart and
// the node's q-position in the start chart.
struct State {
  int node = -1, sector = -1;
  Rotation rot;
  IVec delta{0, 0, 0};
  double dist = 0;
  int pred = -1;      // previous state
  int arc = -1;       // arc walked from pred (-1: sector move or root)
  Dir dir = kNoDir;   // its direction in the start chart
  bool free = false;  // arc of c itself
};

struct StartBox {
  IBox box;
  int axis_mask = 0;  // axes along which c extends (for rho-perp)
  // Where the box comes from, to rebuild it as linear forms: an arc of c walked from `state` in
  // direction `dir`, a patch `hp` of c in the block of `state`, or the node of `state`.
  int state = -1;
  int arc = -1;
  Dir dir = kNoDir;
  HalfPatchId hp;
};

// The box of a critical element at a search state, as the checker of a conflict sees it: an arc
// walked from the state's node in direction dir, or a patch in the state's block.
struct ElementAt {
  int state = -1;
  int arc = -1;
  Dir dir = kNoDir;
  HalfPatchId hp;
};

class Forest {
 public:
  Forest(const McIndex& ix, const EntityIndex& ent, const QCharts& q,
         const std::vector<std::int64_t>& len, BlockForms& forms, int entity, Dir d, int root_node,
         int root_sector)
      : ix_(ix), mc_(ix.mc), ent_(ent), q_(q), len_(len), forms_(forms), c_(entity), d_(d) {
    for (HalfArcId ha : ent.entities[c_].halfarcs) own_arcs_.insert(ha.arc().idx);
    for (PatchId p : ent.entities[c_].patches)
      for (const auto& loop : mc_.patch(p).loops)
        for (HalfArcId ha : loop) own_arcs_.insert(ha.arc().idx);
    State s;
    s.node = root_node;
    s.sector = root_sector;
    roots_.push_back(s);
  }

  /// Runs the search; returns true and fills `row` on the first violation.
  bool run(LazyRow& row);

 private:
  bool on_c(int node) const {
    const auto& e = ent_.node_entities[node];
    return std::find(e.begin(), e.end(), c_) != e.end();
  }
  bool terminal(int node) const {
    if (on_c(node)) return false;
    for (int e : ent_.node_entities[node])
      if (ent_.entities[e].kind == Entity::Kind::Link) return true;
    return false;
  }
  BlockId block_of(const State& s) const {
    return mc_.node(NodeId(s.node)).sectors[s.sector].block;
  }
  int occurrence(const State& s) const { return ix_.sector_occurrence[s.node][s.sector]; }
  // Block-chart q-coordinates -> start chart, for the block of s.
  IBox to_start(const State& s, const IBox& b) const {
    const IVec origin = q_.blocks[block_of(s).idx].node_position[occurrence(s)];
    return b.moved(IVec{-origin[0], -origin[1], -origin[2]}).rotated(s.rot).moved(s.delta);
  }
  IBox block_box(const State& s) const {
    const IVec e = q_.blocks[block_of(s).idx].extent;
    return to_start(s, IBox{{0, 0, 0}, e});
  }
  bool in_r0(const State& s) const {
    const IBox b = block_box(s);
    if (!b.intersects(hull_)) return false;
    for (const StartBox& sb : start_boxes_)
      if (sb.box.intersects(b)) return true;
    return false;
  }
  // Sector moves at the node of s (zero cost). At nodes of c, crossing a patch whose normal is
  // parallel to d would lead around c (behind it); that is the -d side and is not allowed.
  template <class F>
  void for_sector_moves(const State& s, F&& f) const;
  template <class F>
  void for_arc_moves(const State& s, F&& f) const;
  std::vector<int> settle_node(int state, bool restrict_r0);
  void collect_start();
  bool check_conflicts(int state, LazyRow& row) const;
  std::vector<IBox> shared_boxes(int other) const;
  bool make_row(int state, int other_entity, int other_axis_mask, const ElementAt& tip,
                const std::vector<int>& start_boxes, LazyRow& row) const;
  LinVec delta_form(int state) const;
  std::optional<Disjunction> exact_separation(const ElementAt& tip,
                                              const std::vector<int>& start_boxes) const;
  LinBox element_form(const ElementAt& e) const;

  const McIndex& ix_;
  const MotorcycleComplex& mc_;
  const EntityIndex& ent_;
  const QCharts& q_;
  const std::vector<std::int64_t>& len_;
  BlockForms& forms_;
  int c_;
  Dir d_;
  std::set<int> own_arcs_;
  std::vector<State> roots_;
  std::vector<State> states_;
  std::vector<int> root_states_;
  // Every arc of c walked while collecting I(c), with its box in the start chart (a node or arc
  // of c can occur at several places of the start chart: cyclic links, regions around a handle).
  std::vector<std::pair<int, IBox>> own_arc_boxes_;
  std::vector<StartBox> start_boxes_;
  IBox hull_;
};

template <class F>
void Forest::for_sector_moves(const State& s, F&& f) const {
  const Node& node = mc_.node(NodeId(s.node));
  const bool at_c = on_c(s.node);
  // Arcs of other links at this node: the search passes along other links but not around them
  // (going around a singular link has no consistent chart).
  std::vector<int> link_arcs;
  if (!at_c) {
    for (HalfArcId ha : node.outgoing)
      if (ent_.arc_link[ha.arc().idx] >= 0) link_arcs.push_back(ha.arc().idx);
  }
  for (const NodeSectorLink& l : node.links) {
    if (l.b < 0) continue;
    if (l.a != s.sector && l.b != s.sector) continue;
    const Transition t = halfpatch_transition(mc_, l.halfpatch);  // chart(a) -> chart(b)
    const bool forward = l.a == s.sector;
    const int other = forward ? l.b : l.a;
    const Rotation rot = forward ? s.rot * t.rotation.inverse() : s.rot * t.rotation;
    if (at_c) {
      // At nodes of c, crossing a patch whose normal is parallel to d would lead around c
      // (behind it): that is the -d side.
      const Dir n = rotate_dir(forward ? s.rot : rot, halfpatch_normal(mc_, l.halfpatch));
      if (dir_axis(n) == dir_axis(d_)) continue;
    } else if (!link_arcs.empty()) {
      bool around = false;
      for (const auto& loop : mc_.patch(l.halfpatch.patch()).loops)
        for (HalfArcId ha : loop)
          around = around ||
                   std::find(link_arcs.begin(), link_arcs.end(), ha.arc().idx) != link_arcs.end();
      if (around) continue;
    }
    f(other, rot);
  }
}

template <class F>
void Forest::for_arc_moves(const State& s, F&& f) const {
  const BlockId b = block_of(s);
  const int o = occurrence(s);
  if (o < 0) return;
  const Block& blk = mc_.block(b);
  for (auto [k, end] : ix_.occurrence_arcs[b.idx][o]) {
    const BlockArc& ba = blk.arcs[k];
    const Dir local = end == 0 ? ba.dir : negate_dir(ba.dir);
    const Dir dir = rotate_dir(s.rot, local);
    const int other = ix_.arc_ends[b.idx][k][1 - end];
    if (other < 0) continue;
    const int sector = ix_.occurrence_sector[b.idx][other];
    if (sector < 0) continue;
    f(ba.arc.idx, dir, blk.nodes[other].node.idx, sector);
  }
}

// All sectors of s's node reachable by allowed sector moves (zero cost), as new states.
std::vector<int> Forest::settle_node(int si, bool restrict_r0) {
  std::vector<int> out{si};
  std::set<int> seen{states_[si].sector};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const State s = states_[out[i]];
    const int from = out[i];
    for_sector_moves(s, [&](int sector, Rotation rot) {
      if (!seen.insert(sector).second) return;
      State n = s;
      n.sector = sector;
      n.rot = rot;
      n.arc = -1;
      n.free = false;
      n.pred = from;
      if (restrict_r0 && !in_r0(n)) return;
      states_.push_back(n);
      out.push_back(static_cast<int>(states_.size()) - 1);
    });
  }
  return out;
}

void Forest::collect_start() {
  // Flood along c at zero cost, settling every node of c once; collect I(c) as boxes in the start
  // chart.
  const Entity& e = ent_.entities[c_];
  std::set<int> settled;
  std::vector<int> stack;
  for (State r : roots_) {
    states_.push_back(r);
    stack.push_back(static_cast<int>(states_.size()) - 1);
  }
  while (!stack.empty()) {
    const int si = stack.back();
    stack.pop_back();
    if (!settled.insert(states_[si].node).second) continue;
    for (int ti : settle_node(si, false)) {
      root_states_.push_back(ti);
      const State s = states_[ti];
      for_arc_moves(s, [&](int arc, Dir dir, int node, int sector) {
        if (!own_arcs_.count(arc) || dir == negate_dir(d_)) return;
        State n = s;
        n.node = node;
        n.sector = sector;
        n.delta = s.delta + scaled_dir(dir, len_[arc]);
        n.arc = arc;
        n.dir = dir;
        n.free = true;
        n.pred = ti;
        own_arc_boxes_.push_back({arc, IBox::span(s.delta, n.delta)});
        if (e.kind == Entity::Kind::Link && ent_.arc_link[arc] == c_) {
          start_boxes_.push_back(
              {IBox::span(s.delta, n.delta), 1 << dir_axis(dir), ti, arc, dir, {}});
        }
        if (settled.count(node)) return;
        states_.push_back(n);
        stack.push_back(static_cast<int>(states_.size()) - 1);
      });
      if (e.kind == Entity::Kind::Region) {
        // Patches of c on the block of this sector, containing the node.
        const BlockId b = block_of(s);
        const Block& blk = mc_.block(b);
        const IVec here = q_.blocks[b.idx].node_position[occurrence(s)];
        for (int side = 0; side < 6; ++side) {
          for (HalfPatchId hp : blk.sides[side]) {
            if (ent_.patch_region[hp.patch().idx] != c_) continue;
            const IBox pb = patch_qbox(mc_, ix_.positions, q_, hp);
            if (!pb.intersects(IBox::point(here))) continue;
            start_boxes_.push_back({to_start(s, pb), 7 & ~(1 << dir_axis(d_)), ti, -1, kNoDir, hp});
          }
        }
      }
    }
  }
  if (start_boxes_.empty()) {
    for (int ti : root_states_)
      start_boxes_.push_back({IBox::point(states_[ti].delta), 0, ti, -1, kNoDir, {}});
  }
  hull_ = start_boxes_[0].box;
  for (const StartBox& b : start_boxes_) {
    for (int i = 0; i < 3; ++i) {
      hull_.lo[i] = std::min(hull_.lo[i], b.box.lo[i]);
      hull_.hi[i] = std::max(hull_.hi[i], b.box.hi[i]);
    }
  }
}

LinVec Forest::delta_form(int state) const {
  LinVec f;
  for (int s = state; s >= 0; s = states_[s].pred)
    if (states_[s].arc >= 0) f += LinVec::step(states_[s].dir, states_[s].arc);
  return f;
}

LinBox Forest::element_form(const ElementAt& e) const {
  const State& s = states_[e.state];
  const LinVec here = delta_form(e.state);
  if (e.arc >= 0) {
    const LinVec there = here + LinVec::step(e.dir, e.arc);
    return dir_sign(e.dir) > 0 ? LinBox{here, there} : LinBox{there, here};
  }
  if (!e.hp.is_valid()) return {here, here};
  // to_start of the patch's box: move the state's node occurrence to the origin, rotate, move.
  const LinVec origin = forms_.of(block_of(s))[occurrence(s)];
  const LinBox pb = forms_.patch_box(e.hp);
  return LinBox{pb.lo - origin, pb.hi - origin}.rotated(s.rot).moved(here);
}

// The exact version of (11) for one conflict: the elements of c met and the tip's element are
// disjoint boxes (as linear forms along this path) in some axis. Row (11) implies it (both boxes
// are points along rho-perp there); it also admits separation along the entities' own axes past
// their ends, and the reversed orientation. None if it is not violated now (the forms assume the
// orientation of the input map).
std::optional<Disjunction> Forest::exact_separation(const ElementAt& tip,
                                                    const std::vector<int>& start_boxes) const {
  // The elements of c met form one box: their hull, with each face taken from the element that
  // is outermost now (for consecutive arcs of a straight link this is their union).
  const LinBox t = element_form(tip);
  LinBox c;
  for (int k = 0; k < 3; ++k) {
    std::int64_t lo = 0, hi = 0;
    bool first = true;
    for (int b : start_boxes) {
      const StartBox& sb = start_boxes_[b];
      const LinBox e = element_form({sb.state, sb.arc, sb.dir, sb.hp});
      const std::int64_t l = e.lo.v[k].eval(len_), h = e.hi.v[k].eval(len_);
      if (first || l < lo) {
        lo = l;
        c.lo.v[k] = e.lo.v[k];
      }
      if (first || h > hi) {
        hi = h;
        c.hi.v[k] = e.hi.v[k];
      }
      first = false;
    }
  }
  // Alternatives the current lengths miss by more than one unit (a face of one box deep inside
  // the other) are left out: the perpendicular ones of (11) and separation past an end where
  // the boxes merely touch are all at distance one, and in every dataset result a unit
  // alternative was the one used even when the deep ones were allowed.
  Disjunction d;
  for (const Row& r : separation_alternatives(c, t)) {
    std::int64_t v = 0;
    for (std::size_t i = 0; i < r.vars.size(); ++i) v += r.coeffs[i] * len_[r.vars[i]];
    if (v >= r.rhs) return std::nullopt;
    if (v == r.rhs - 1) d.alternatives.push_back(r);
  }
  if (d.alternatives.empty()) return std::nullopt;
  return d;
}

bool Forest::make_row(int state, int other_entity, int other_axis_mask, const ElementAt& tip,
                      const std::vector<int>& start_boxes, LazyRow& row) const {
  int c_mask = 0;
  for (const StartBox& b : start_boxes_) c_mask |= b.axis_mask;
  const int perp = 7 & ~(c_mask | other_axis_mask);
  if (perp == 0) return false;
  // Walk back along the path; keep the non-free arcs perpendicular to both entities.
  std::map<int, int> dir_of_arc;  // arc -> direction
  for (int s = state; s >= 0; s = states_[s].pred) {
    const State& st = states_[s];
    if (st.arc >= 0 && !st.free && (perp >> dir_axis(st.dir)) & 1) dir_of_arc[st.arc] = st.dir;
  }
  // Dominant orientation per axis by exact input length (Fig. 10); ties choose +.
  Rational plus[3], minus[3];
  for (auto [a, dir] : dir_of_arc)
    (dir_sign(dir) > 0 ? plus : minus)[dir_axis(dir)] += mc_.arc(ArcId(a)).length;
  bool separated_in_input = false;
  for (int k = 0; k < 3; ++k) separated_in_input |= ((perp >> k) & 1) && plus[k] != minus[k];
  if (!separated_in_input) return false;  // the entities touch in the input map: D1 u D2
  row.row = Row{};
  row.row.rhs = 1;
  for (auto [a, dir] : dir_of_arc) {
    const int k = dir_axis(dir);
    const bool dominant_plus = plus[k] >= minus[k];
    row.row.vars.push_back(a);
    row.row.coeffs.push_back((dir_sign(dir) > 0) == dominant_plus ? 1 : -1);
  }
  row.what = ent_.entities[c_].name + " / " + ent_.entities[other_entity].name + " along " +
             std::to_string(dir_of_arc.size()) + " arcs";
  if (auto d = exact_separation(tip, start_boxes)) row.exact.push_back(std::move(*d));
  if (std::getenv("HEXQUANT_DEBUG_ROWS")) {
    row.what += " [d " + std::string(dir_name(d_)) + "; path";
    for (int s = state; s >= 0; s = states_[s].pred) {
      const State& st = states_[s];
      if (st.arc < 0) continue;
      row.what += " a" + std::to_string(st.arc) + (st.free ? "f" : "") + dir_name(st.dir) + "=" +
                  std::to_string(len_[st.arc]) + "(n" + std::to_string(st.node) + ")";
    }
    row.what += "; at node " + std::to_string(states_[state].node) + "]";
  }
  return true;
}

// Where c and c' meet in the complex (shared nodes, arcs of c lying on c'), in the start chart: a
// contact inside these is an incidence of the complex, not a collapse (paper Sec. 5.3.2, D1 u D2).
std::vector<IBox> Forest::shared_boxes(int other) const {
  std::vector<IBox> out;
  for (int ti : root_states_) {
    const auto& es = ent_.node_entities[states_[ti].node];
    if (std::find(es.begin(), es.end(), other) != es.end())
      out.push_back(IBox::point(states_[ti].delta));
  }
  const Entity& o = ent_.entities[other];
  for (const auto& [a, box] : own_arc_boxes_) {
    bool on_other = ent_.arc_link[a] == other;
    if (o.kind == Entity::Kind::Region)
      for (PatchId p : mc_.arc(ArcId(a)).patches)
        on_other = on_other || ent_.patch_region[p.idx] == other;
    if (on_other) out.push_back(box);
  }
  return out;
}

bool Forest::check_conflicts(int si, LazyRow& row) const {
  const State& s = states_[si];
  const BlockId b = block_of(s);
  const Block& blk = mc_.block(b);
  const int o = occurrence(s);
  if (o < 0) return false;
  // The elements of c whose box meets `box` (an element of c') outside the places where c and c'
  // meet in the complex, i.e. outside the image of c n c' (empty: no conflict; paper Sec. 5.3.2:
  // a contact inside D1 u D2 is a legitimate collapse).
  auto meets_c = [&](const IBox& box, int other) {
    std::vector<int> met;
    if (!box.intersects(hull_)) return met;
    std::vector<IBox> shared;
    bool have_shared = false;
    for (int i = 0; i < static_cast<int>(start_boxes_.size()); ++i) {
      const StartBox& sb = start_boxes_[i];
      if (!sb.box.intersects(box)) continue;
      if (!have_shared) {
        shared = shared_boxes(other);
        have_shared = true;
      }
      const IBox s = sb.box.intersection(box);
      bool explained = false;
      for (const IBox& sh : shared) explained = explained || sh.contains(s);
      if (!explained) met.push_back(i);
    }
    return met;
  };
  // Arcs of other links at this node, not parallel to d.
  for (auto [k, end] : ix_.occurrence_arcs[b.idx][o]) {
    const BlockArc& ba = blk.arcs[k];
    const int e = ent_.arc_link[ba.arc.idx];
    if (e < 0 || e == c_) continue;
    const Dir dir = rotate_dir(s.rot, end == 0 ? ba.dir : negate_dir(ba.dir));
    if (dir_axis(dir) == dir_axis(d_)) continue;
    const IBox box = IBox::span(s.delta, s.delta + scaled_dir(dir, len_[ba.arc.idx]));
    const std::vector<int> met = meets_c(box, e);
    if (!met.empty() && make_row(si, e, 1 << dir_axis(dir), {si, ba.arc.idx, dir, {}}, met, row))
      return true;
  }
  // Patches of other regions through this node whose normal is parallel to d.
  const IVec here = q_.blocks[b.idx].node_position[o];
  for (int side = 0; side < 6; ++side) {
    if (dir_axis(rotate_dir(s.rot, side)) != dir_axis(d_)) continue;
    for (HalfPatchId hp : blk.sides[side]) {
      const int e = ent_.patch_region[hp.patch().idx];
      if (e < 0 || e == c_) continue;
      const IBox pb = patch_qbox(mc_, ix_.positions, q_, hp);
      if (!pb.intersects(IBox::point(here))) continue;
      const std::vector<int> met = meets_c(to_start(s, pb), e);
      if (!met.empty() && make_row(si, e, 7 & ~(1 << dir_axis(d_)), {si, -1, kNoDir, hp}, met, row))
        return true;
    }
  }
  return false;
}

bool Forest::run(LazyRow& row) {
  collect_start();
  if (start_boxes_.empty()) return false;
  struct Item {
    double dist;
    int seq, state;
    bool operator>(const Item& o) const { return dist != o.dist ? dist > o.dist : seq > o.seq; }
  };
  // Dijkstra over nodes: every node is settled once, together with all its sectors reachable by
  // allowed sector moves from the sector it is first reached in (walking out and back along an
  // arc must not reach other sectors of a node).
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  std::vector<char> settled(mc_.n_nodes(), 0);
  std::vector<double> best(mc_.n_nodes(), std::numeric_limits<double>::infinity());
  int seq = 0;
  for (int ti : root_states_) settled[states_[ti].node] = 1;
  std::vector<int> frontier = root_states_;
  auto expand = [&](const std::vector<int>& sector_states) {
    for (int ti : sector_states) {
      const State s = states_[ti];
      for_arc_moves(s, [&](int arc, Dir dir, int node, int sector) {
        if (dir == negate_dir(d_) || settled[node]) return;  // weakly d-monotone
        State n = s;
        n.node = node;
        n.sector = sector;
        n.arc = arc;
        n.dir = dir;
        n.free = own_arcs_.count(arc) > 0;
        n.delta = s.delta + scaled_dir(dir, len_[arc]);
        n.dist = s.dist + (n.free ? 0.0 : mc_.arc(ArcId(arc)).length_d);
        n.pred = ti;
        if (n.dist >= best[node] || !in_r0(n)) return;
        best[node] = n.dist;
        states_.push_back(n);
        queue.push({n.dist, seq++, static_cast<int>(states_.size()) - 1});
      });
    }
  };
  for (int ti : root_states_)
    if (check_conflicts(ti, row)) return true;
  expand(root_states_);
  while (!queue.empty()) {
    const Item it = queue.top();
    queue.pop();
    const int node = states_[it.state].node;
    if (settled[node]) continue;
    settled[node] = 1;
    const std::vector<int> sector_states = settle_node(it.state, true);
    if (std::getenv("HEXQUANT_DEBUG_FOREST")) {
      const State& st = states_[it.state];
      std::fprintf(stderr,
                   "  FOREST c=%d d=%s settle node %d arc %d dir %s delta (%ld,%ld,%ld) sectors "
                   "%zu terminal %d\n",
                   c_, dir_name(d_), node, st.arc, st.dir >= 0 ? dir_name(st.dir) : "-",
                   (long)st.delta[0], (long)st.delta[1], (long)st.delta[2], sector_states.size(),
                   (int)terminal(node));
    }
    for (int ti : sector_states)
      if (check_conflicts(ti, row)) return true;
    expand(sector_states);
  }
  return false;
}

// Directions d perpendicular to a link at its first arc: one per patch around the arc, pointing
// from the arc into the patch, expressed in the chart of an adjacent wedge (with its root sector).
struct Start {
  Dir d;
  int node, sector;
};

int sector_at(const McIndex& ix, NodeId n, BlockId b, const Vec3Q& pos) {
  const int o = ix.positions.find(b, pos);
  if (o < 0) return -1;
  const int s = ix.occurrence_sector[b.idx][o];
  if (s < 0 || ix.mc.node(n).sectors[s].block != b) return -1;
  return s;
}

std::vector<Start> link_starts(const McIndex& ix, const Entity& e) {
  std::vector<Start> out;
  const MotorcycleComplex& mc = ix.mc;
  const HalfArcId first = e.halfarcs.front();
  const Arc& arc = mc.arc(first.arc());
  const NodeId root = halfarc_from(mc, first);
  std::set<int> done;
  for (const ArcWedge& w : arc.wedges) {
    Vec3Q pos = w.from;  // arc's `from` in the wedge's chart
    if (first.side() == 1) {
      if (dir_sign(w.dir) > 0) {
        pos[dir_axis(w.dir)] += arc.length;
      } else {
        pos[dir_axis(w.dir)] -= arc.length;
      }
    }
    const int sector = sector_at(ix, root, w.block, pos);
    if (sector < 0) continue;
    const int k = dir_axis(w.dir);
    for (HalfPatchId hp : {w.first, w.last}) {
      if (!hp.is_valid() || !done.insert(hp.patch().idx).second) continue;
      // The patch's box in the wedge's chart tells on which side of the arc it extends.
      const Patch& p = mc.patch(hp.patch());
      Vec3Q lo = p.lo, hi = p.hi;
      if (p.blocks[0] != w.block) {
        const Vec3Q a = p.transition.apply(p.lo), c = p.transition.apply(p.hi);
        for (int i = 0; i < 3; ++i) {
          lo[i] = cmp(a[i], c[i]) < 0 ? a[i] : c[i];
          hi[i] = cmp(a[i], c[i]) < 0 ? c[i] : a[i];
        }
      }
      for (int j = 0; j < 3; ++j) {
        if (j == k || lo[j] == hi[j]) continue;  // the arc axis, or the patch's normal axis
        const bool plus = cmp(hi[j], w.from[j]) > 0;
        out.push_back({make_dir(j, plus ? 1 : -1), root.idx, sector});
      }
    }
  }
  return out;
}

std::vector<Start> region_starts(const McIndex& ix, const Entity& e) {
  const MotorcycleComplex& mc = ix.mc;
  const Patch& p = mc.patch(e.patches.front());
  const BlockId b = p.blocks[0];
  const int o = ix.positions.find(b, p.lo);
  if (o < 0) return {};
  const NodeId n = mc.block(b).nodes[o].node;
  const int sector = ix.occurrence_sector[b.idx][o];
  if (sector < 0) return {};
  return {{negate_dir(p.side[0]), n.idx, sector}};
}

}  // namespace

std::vector<LazyRow> find_separation_violations(const McIndex& index, const EntityIndex& entities,
                                                const QCharts& q,
                                                const std::vector<std::int64_t>& length) {
  std::vector<LazyRow> rows;
  BlockForms forms(index);
  for (int c = 0; c < static_cast<int>(entities.entities.size()); ++c) {
    const Entity& e = entities.entities[c];
    if (e.kind == Entity::Kind::Link && e.halfarcs.empty()) continue;
    if (e.kind == Entity::Kind::Region && e.patches.empty()) continue;
    const auto starts =
        e.kind == Entity::Kind::Link ? link_starts(index, e) : region_starts(index, e);
    for (const Start& st : starts) {
      if (std::getenv("HEXQUANT_DEBUG_FOREST"))
        std::fprintf(stderr, "FOREST %s d=%s root n%d s%d\n", e.name.c_str(), dir_name(st.d),
                     st.node, st.sector);
      Forest forest(index, entities, q, length, forms, c, st.d, st.node, st.sector);
      LazyRow row;
      if (forest.run(row)) rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace hexquant::quantize_detail
