// SPDX-License-Identifier: MIT
#include "quantize/entities.h"

#include <algorithm>
#include <set>

namespace hexquant::quantize_detail {
namespace {

Vec3Q arc_to(const BlockArc& ba, const Rational& len) {
  Vec3Q p = ba.from;
  if (dir_sign(ba.dir) > 0) {
    p[dir_axis(ba.dir)] += len;
  } else {
    p[dir_axis(ba.dir)] -= len;
  }
  return p;
}

void patch_nodes(const MotorcycleComplex& mc, PatchId p, std::set<int>& out) {
  for (const auto& loop : mc.patch(p).loops)
    for (HalfArcId ha : loop) {
      out.insert(halfarc_from(mc, ha).idx);
      out.insert(halfarc_to(mc, ha).idx);
    }
}

// Chains of the marked arcs through nodes where exactly two marked arcs meet (like Def. 5).
void chain_arcs(const MotorcycleComplex& mc, const std::vector<char>& marked, const char* label,
                std::vector<Entity>& out) {
  std::vector<int> degree(mc.n_nodes(), 0);
  for (int a = 0; a < mc.n_arcs(); ++a) {
    if (!marked[a]) continue;
    ++degree[mc.arcs[a].from.idx];
    ++degree[mc.arcs[a].to.idx];
  }
  std::vector<char> used(mc.n_arcs(), 0);
  int count = 0;
  auto walk = [&](NodeId start, HalfArcId first) {
    Entity e;
    e.kind = Entity::Kind::Link;
    NodeId n = start;
    HalfArcId ha = first;
    while (true) {
      used[ha.arc().idx] = 1;
      e.halfarcs.push_back(ha);
      n = halfarc_to(mc, ha);
      if (degree[n.idx] != 2) break;
      HalfArcId next;
      for (HalfArcId o : mc.node(n).outgoing) {
        if (marked[o.arc().idx] && !used[o.arc().idx]) next = o;
      }
      if (!next.is_valid()) {
        e.cyclic = n == start;
        break;
      }
      ha = next;
    }
    e.name = std::string(label) + " " + std::to_string(count++);
    out.push_back(std::move(e));
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (int n = 0; n < mc.n_nodes(); ++n) {
      if (pass == 0 && degree[n] == 2) continue;  // start at chain ends first
      for (HalfArcId o : mc.nodes[n].outgoing) {
        if (marked[o.arc().idx] && !used[o.arc().idx]) walk(NodeId(n), o);
      }
    }
  }
}

}  // namespace

EntityIndex collect_entities(const MotorcycleComplex& mc) {
  EntityIndex ix;
  for (std::size_t l = 0; l < mc.singular_links.size(); ++l) {
    Entity e;
    e.kind = Entity::Kind::Link;
    e.halfarcs = mc.singular_links[l].halfarcs;
    e.cyclic = mc.singular_links[l].cyclic;
    e.name = "singular link " + std::to_string(l);
    ix.entities.push_back(std::move(e));
  }
  for (std::size_t r = 0; r < mc.boundary_regions.size(); ++r) {
    Entity e;
    e.kind = Entity::Kind::Region;
    e.patches = mc.boundary_regions[r].patches;
    e.name = "boundary region " + std::to_string(r);
    ix.entities.push_back(std::move(e));
  }
  // Feature curves that are not already singular links are critical links of their own, on the
  // boundary as well as inside: the integer-grid map keeps every feature curve on a grid line
  // (paper Sec. 6.1, constraints (13) for features), so two feature curves, or a feature curve
  // and a singular link or a boundary region it does not lie on, must be separated like singular
  // arcs are (condition (ii), eq. 11). A feature curve inside a boundary region is contained in
  // that region, so contacts with the region along it stay legitimate (D1 u D2 of Sec. 5.3.2).
  std::vector<char> feature_arc(mc.n_arcs(), 0);
  for (int a = 0; a < mc.n_arcs(); ++a) feature_arc[a] = mc.arcs[a].feature && !mc.arcs[a].singular;
  chain_arcs(mc, feature_arc, "feature link", ix.entities);
  {
    std::vector<char> seen(mc.n_patches(), 0);
    int count = 0;
    for (int p = 0; p < mc.n_patches(); ++p) {
      if (seen[p] || !mc.patches[p].feature || mc.patches[p].boundary) continue;
      Entity e;
      e.kind = Entity::Kind::Region;
      std::vector<int> stack{p};
      seen[p] = 1;
      while (!stack.empty()) {
        const int q = stack.back();
        stack.pop_back();
        e.patches.push_back(PatchId(q));
        for (const auto& loop : mc.patches[q].loops)
          for (HalfArcId ha : loop) {
            const Arc& arc = mc.arc(ha.arc());
            if (arc.feature || arc.singular) continue;  // feature curves bound feature regions
            for (PatchId o : arc.patches) {
              if (!seen[o.idx] && mc.patch(o).feature && !mc.patch(o).boundary) {
                seen[o.idx] = 1;
                stack.push_back(o.idx);
              }
            }
          }
      }
      e.name = "feature region " + std::to_string(count++);
      ix.entities.push_back(std::move(e));
    }
  }

  ix.arc_link.assign(mc.n_arcs(), -1);
  ix.patch_region.assign(mc.n_patches(), -1);
  ix.node_on_link.assign(mc.n_nodes(), 0);
  ix.node_entities.assign(mc.n_nodes(), {});
  for (int i = 0; i < static_cast<int>(ix.entities.size()); ++i) {
    const Entity& e = ix.entities[i];
    std::set<int> nodes;
    if (e.kind == Entity::Kind::Link) {
      for (HalfArcId ha : e.halfarcs) {
        ix.arc_link[ha.arc().idx] = i;
        nodes.insert(halfarc_from(mc, ha).idx);
        nodes.insert(halfarc_to(mc, ha).idx);
      }
      for (int n : nodes) ix.node_on_link[n] = 1;
    } else {
      for (PatchId p : e.patches) {
        ix.patch_region[p.idx] = i;
        patch_nodes(mc, p, nodes);
      }
    }
    for (int n : nodes) ix.node_entities[n].push_back(i);
  }
  return ix;
}

McIndex::McIndex(const MotorcycleComplex& m) : mc(m), positions(m) {
  const int nb = mc.n_blocks();
  occurrence_arcs.resize(nb);
  arc_ends.resize(nb);
  occurrence_sector.resize(nb);
  for (int b = 0; b < nb; ++b) {
    const Block& blk = mc.blocks[b];
    occurrence_arcs[b].assign(blk.nodes.size(), {});
    occurrence_sector[b].assign(blk.nodes.size(), -1);
    arc_ends[b].assign(blk.arcs.size(), {-1, -1});
    for (int k = 0; k < static_cast<int>(blk.arcs.size()); ++k) {
      const BlockArc& ba = blk.arcs[k];
      const int o0 = positions.find(BlockId(b), ba.from);
      const int o1 = positions.find(BlockId(b), arc_to(ba, mc.arc(ba.arc).length));
      arc_ends[b][k] = {o0, o1};
      if (o0 >= 0) occurrence_arcs[b][o0].push_back({k, 0});
      if (o1 >= 0) occurrence_arcs[b][o1].push_back({k, 1});
    }
  }
  sector_occurrence.resize(mc.n_nodes());
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const auto& sectors = mc.nodes[n].sectors;
    sector_occurrence[n].assign(sectors.size(), -1);
    for (int s = 0; s < static_cast<int>(sectors.size()); ++s) {
      const int o = positions.find(sectors[s].block, sectors[s].position);
      sector_occurrence[n][s] = o;
      if (o >= 0 && occurrence_sector[sectors[s].block.idx][o] < 0)
        occurrence_sector[sectors[s].block.idx][o] = s;
    }
  }
}

}  // namespace hexquant::quantize_detail
