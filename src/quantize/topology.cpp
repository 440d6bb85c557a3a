// SPDX-License-Identifier: MIT
// Homotopy generator cycles (paper Sec. 5.3.3/5.3.4): a spanning tree of the arc graph, the
// fundamental cycles of the non-tree arcs, and Z2 elimination against the patch boundaries; the
// fundamental cycles of the non-pivot arcs generate H1 of the complex (volume) or of a boundary
// region (restricted to its patches).
#include <algorithm>
#include <cstdint>
#include <map>
#include <queue>
#include <set>

#include "quantize/separation.h"

namespace hexquant::quantize_detail {
namespace {

using Bits = std::vector<std::uint64_t>;

void flip(Bits& b, int i) {
  b[i >> 6] ^= std::uint64_t{1} << (i & 63);
}
bool test(const Bits& b, int i) {
  return (b[i >> 6] >> (i & 63)) & 1;
}

// Generators of H1(Z2) of the 2-complex formed by `arcs` (the graph) and `patches` (2-cells).
std::vector<std::vector<HalfArcId>> homology_generators(const MotorcycleComplex& mc,
                                                        const std::vector<int>& arcs,
                                                        const std::vector<int>& patches) {
  std::map<int, std::vector<HalfArcId>> adj;  // node -> outgoing halfarcs within `arcs`
  for (int a : arcs) {
    adj[mc.arcs[a].from.idx].push_back(HalfArcId(ArcId(a), 0));
    adj[mc.arcs[a].to.idx].push_back(HalfArcId(ArcId(a), 1));
  }
  std::map<int, HalfArcId> parent;  // node -> halfarc from its parent
  std::set<int> tree_arcs;
  for (auto& [root, out] : adj) {
    if (parent.count(root)) continue;
    parent[root] = HalfArcId();
    std::queue<int> queue;
    queue.push(root);
    while (!queue.empty()) {
      const int n = queue.front();
      queue.pop();
      for (HalfArcId ha : adj[n]) {
        const int m = halfarc_to(mc, ha).idx;
        if (parent.count(m)) continue;
        parent[m] = ha;
        tree_arcs.insert(ha.arc().idx);
        queue.push(m);
      }
    }
  }
  std::vector<int> non_tree;
  std::map<int, int> column;
  for (int a : arcs) {
    if (!tree_arcs.count(a) && !column.count(a)) {
      column[a] = static_cast<int>(non_tree.size());
      non_tree.push_back(a);
    }
  }
  const int n_cols = static_cast<int>(non_tree.size());
  if (n_cols == 0) return {};
  const int words = (n_cols + 63) / 64;
  std::vector<Bits> rows;
  for (int p : patches) {
    Bits row(words, 0);
    for (const auto& loop : mc.patches[p].loops)
      for (HalfArcId ha : loop) {
        const auto it = column.find(ha.arc().idx);
        if (it != column.end()) flip(row, it->second);
      }
    rows.push_back(std::move(row));
  }
  std::vector<char> pivot(n_cols, 0);
  int r = 0;
  for (int col = 0; col < n_cols && r < static_cast<int>(rows.size()); ++col) {
    int sel = -1;
    for (int i = r; i < static_cast<int>(rows.size()); ++i)
      if (test(rows[i], col)) sel = i;
    if (sel < 0) continue;
    std::swap(rows[r], rows[sel]);
    for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
      if (i != r && test(rows[i], col))
        for (int w = 0; w < words; ++w) rows[i][w] ^= rows[r][w];
    }
    pivot[col] = 1;
    ++r;
  }
  std::vector<std::vector<HalfArcId>> out;
  auto path_to_root = [&](int n) {
    std::vector<HalfArcId> up;  // halfarcs walking from n towards the root
    while (parent.at(n).is_valid()) {
      const HalfArcId ha = parent.at(n);
      up.push_back(ha.opposite());
      n = halfarc_from(mc, ha).idx;
    }
    return up;
  };
  for (int col = 0; col < n_cols; ++col) {
    if (pivot[col]) continue;
    const HalfArcId g(ArcId(non_tree[col]), 0);
    // Cycle: g, then from g's end back to the root, then from the root to g's start.
    std::vector<HalfArcId> a = path_to_root(halfarc_to(mc, g).idx);
    std::vector<HalfArcId> b = path_to_root(halfarc_from(mc, g).idx);
    // Drop the common part near the root.
    while (!a.empty() && !b.empty() && a.back() == b.back()) {
      a.pop_back();
      b.pop_back();
    }
    std::vector<HalfArcId> cycle{g};
    cycle.insert(cycle.end(), a.begin(), a.end());
    for (auto it = b.rbegin(); it != b.rend(); ++it) cycle.push_back(it->opposite());
    out.push_back(std::move(cycle));
  }
  return out;
}

// Directions of the cycle's arcs in the chart of the block where it starts, transporting the
// chart through the sectors at every node (first sector path found).
bool transport(const McIndex& ix, const std::vector<HalfArcId>& cycle, GeneratorCycle& out) {
  const MotorcycleComplex& mc = ix.mc;
  const Arc& first = mc.arc(cycle[0].arc());
  if (first.wedges.empty()) return false;
  BlockId block = first.wedges[0].block;
  Rotation rot = Rotation::identity();
  NodeId node = halfarc_from(mc, cycle[0]);
  for (HalfArcId ha : cycle) {
    // Search the sectors of `node` (from the current block) for one whose block holds ha.
    const Node& nd = mc.node(node);
    int start = -1;
    for (int s = 0; s < static_cast<int>(nd.sectors.size()); ++s)
      if (nd.sectors[s].block == block) start = s;
    if (start < 0) return false;
    std::map<int, Rotation> reach{{start, rot}};
    std::queue<int> queue;
    queue.push(start);
    int found = -1, found_k = -1;
    while (!queue.empty() && found < 0) {
      const int s = queue.front();
      queue.pop();
      const BlockId b = nd.sectors[s].block;
      const int o = ix.sector_occurrence[node.idx][s];
      if (o >= 0) {
        for (auto [k, end] : ix.occurrence_arcs[b.idx][o]) {
          if (mc.block(b).arcs[k].arc == ha.arc() && end == ha.side()) {
            found = s;
            found_k = k;
          }
        }
      }
      if (found >= 0) break;
      for (const NodeSectorLink& l : nd.links) {
        if (l.b < 0 || (l.a != s && l.b != s)) continue;
        const Transition t = halfpatch_transition(mc, l.halfpatch);
        const bool forward = l.a == s;
        const int other = forward ? l.b : l.a;
        if (reach.count(other)) continue;
        reach[other] = forward ? reach[s] * t.rotation.inverse() : reach[s] * t.rotation;
        queue.push(other);
      }
    }
    if (found < 0) return false;
    block = nd.sectors[found].block;
    rot = reach[found];
    const BlockArc& ba = mc.block(block).arcs[found_k];
    const Dir local = ha.side() == 0 ? ba.dir : negate_dir(ba.dir);
    out.halfarcs.push_back(ha);
    out.arcs.push_back(ha.arc().idx);
    out.dirs.push_back(rotate_dir(rot, local));
    node = halfarc_to(mc, ha);
  }
  return true;
}

}  // namespace

std::vector<GeneratorCycle> generator_cycles(const McIndex& ix, const EntityIndex& entities) {
  const MotorcycleComplex& mc = ix.mc;
  std::vector<GeneratorCycle> out;
  std::vector<int> all_arcs(mc.n_arcs()), all_patches(mc.n_patches());
  for (int a = 0; a < mc.n_arcs(); ++a) all_arcs[a] = a;
  for (int p = 0; p < mc.n_patches(); ++p) all_patches[p] = p;
  // Volume (type iv). Block 3-cells do not change H1, patches do.
  int count = 0;
  for (const auto& cycle : homology_generators(mc, all_arcs, all_patches)) {
    GeneratorCycle g;
    g.what = "volume cycle " + std::to_string(count++);
    g.volume = true;
    if (transport(ix, cycle, g)) out.push_back(std::move(g));
  }
  // Boundary regions that are not disks (type iii).
  for (const Entity& e : entities.entities) {
    if (e.kind != Entity::Kind::Region) continue;
    std::set<int> arcs;
    std::vector<int> patches;
    for (PatchId p : e.patches) {
      patches.push_back(p.idx);
      for (const auto& loop : mc.patch(p).loops)
        for (HalfArcId ha : loop) arcs.insert(ha.arc().idx);
    }
    int k = 0;
    for (const auto& cycle :
         homology_generators(mc, std::vector<int>(arcs.begin(), arcs.end()), patches)) {
      GeneratorCycle g;
      g.what = e.name + " cycle " + std::to_string(k++);
      if (transport(ix, cycle, g)) out.push_back(std::move(g));
    }
  }
  return out;
}

std::vector<LazyRow> find_topology_violations(const MotorcycleComplex& mc,
                                              const std::vector<GeneratorCycle>& cycles,
                                              const std::vector<std::int64_t>& length) {
  std::vector<LazyRow> rows;
  for (const GeneratorCycle& g : cycles) {
    for (int k = 0; k < 3; ++k) {
      Rational plus, minus;
      for (std::size_t i = 0; i < g.arcs.size(); ++i) {
        if (dir_axis(g.dirs[i]) != k) continue;
        (dir_sign(g.dirs[i]) > 0 ? plus : minus) += mc.arcs[g.arcs[i]].length;
      }
      if (plus == minus)
        continue;  // degenerate in this dimension in the input: no separation needed
      const int dominant = plus > minus ? 1 : -1;
      std::map<int, int> coeff;
      for (std::size_t i = 0; i < g.arcs.size(); ++i) {
        if (dir_axis(g.dirs[i]) != k) continue;
        coeff[g.arcs[i]] += dir_sign(g.dirs[i]) == dominant ? 1 : -1;
      }
      std::int64_t value = 0;
      LazyRow row;
      row.row.rhs = 1;
      for (auto [a, c] : coeff) {
        if (c == 0) continue;
        row.row.vars.push_back(a);
        row.row.coeffs.push_back(c);
        value += c * length[a];
      }
      if (row.row.vars.empty() || value >= 1) continue;
      row.what = g.what + " axis " + std::string(1, static_cast<char>('u' + k));
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace hexquant::quantize_detail
