// SPDX-License-Identifier: MIT
// Singular links (Def. 5), boundary regions (Def. 6) and critical entities (Sec. 5.1, mc.md §5.7).
#include <algorithm>
#include <map>

#include "mc/build_detail.h"

namespace hexquant::mc_detail {
namespace {

void build_links(MotorcycleComplex& mc) {
  std::vector<char> used(mc.n_arcs(), 0);
  auto next_singular = [&](NodeId n, ArcId except) {
    for (HalfArcId ha : mc.nodes[n.idx].outgoing) {
      if (mc.arcs[ha.arc().idx].singular && !used[ha.arc().idx] && ha.arc() != except) return ha;
    }
    return HalfArcId();
  };
  auto walk = [&](HalfArcId start) {
    SingularLink link;
    link.nodes.push_back(halfarc_from(mc, start));
    link.boundary = true;
    HalfArcId ha = start;
    while (ha.is_valid()) {
      used[ha.arc().idx] = 1;
      link.halfarcs.push_back(ha);
      link.boundary = link.boundary && mc.arcs[ha.arc().idx].boundary;
      const NodeId n = halfarc_to(mc, ha);
      link.nodes.push_back(n);
      if (mc.nodes[n.idx].n_singular_arcs != 2) break;
      ha = next_singular(n, ha.arc());
    }
    link.cyclic = link.nodes.front() == link.nodes.back() &&
                  mc.nodes[link.nodes.front().idx].n_singular_arcs == 2;
    mc.singular_links.push_back(std::move(link));
  };
  for (int n = 0; n < mc.n_nodes(); ++n) {
    if (mc.nodes[n].n_singular_arcs == 2) continue;
    for (HalfArcId ha : mc.nodes[n].outgoing)
      if (mc.arcs[ha.arc().idx].singular && !used[ha.arc().idx]) walk(ha);
  }
  for (int a = 0; a < mc.n_arcs(); ++a)
    if (mc.arcs[a].singular && !used[a]) walk(HalfArcId(ArcId(a), 0));
}

void build_regions(MotorcycleComplex& mc) {
  // Occurrence of each halfarc in the loops of boundary patches (halfpatch 0).
  struct Pos {
    int patch, loop, index;
  };
  std::map<int, Pos> where;
  for (int p = 0; p < mc.n_patches(); ++p) {
    const Patch& patch = mc.patches[p];
    if (!patch.boundary) continue;
    for (int l = 0; l < static_cast<int>(patch.loops.size()); ++l)
      for (int i = 0; i < static_cast<int>(patch.loops[l].size()); ++i)
        where.emplace(patch.loops[l][i].idx, Pos{p, l, i});
  }
  auto regular_boundary_arc = [&](HalfArcId ha) {
    const Arc& a = mc.arcs[ha.arc().idx];
    return !a.singular && where.count(ha.opposite().idx) != 0;
  };

  std::vector<int> region_of(mc.n_patches(), -1);
  for (int seed = 0; seed < mc.n_patches(); ++seed) {
    if (!mc.patches[seed].boundary || region_of[seed] >= 0) continue;
    const int r = static_cast<int>(mc.boundary_regions.size());
    BoundaryRegion region;
    region_of[seed] = r;
    region.patches.push_back(PatchId(seed));
    for (std::size_t i = 0; i < region.patches.size(); ++i) {
      for (const auto& loop : mc.patches[region.patches[i].idx].loops) {
        for (HalfArcId ha : loop) {
          if (!regular_boundary_arc(ha)) continue;
          const int q = where.at(ha.opposite().idx).patch;
          if (region_of[q] < 0) {
            region_of[q] = r;
            region.patches.push_back(PatchId(q));
          }
        }
      }
    }
    // Loops of region-boundary halfarcs: after each one, follow the patch loop; a regular arc
    // hands over to the loop of the patch on its other side.
    std::map<int, char> visited;
    for (PatchId pid : region.patches) {
      for (const auto& loop : mc.patches[pid.idx].loops) {
        for (HalfArcId start : loop) {
          if (regular_boundary_arc(start) || visited.count(start.idx)) continue;
          std::vector<HalfArcId> out;
          HalfArcId ha = start;
          for (std::size_t guard = 0; guard <= where.size() && !visited.count(ha.idx); ++guard) {
            visited[ha.idx] = 1;
            out.push_back(ha);
            Pos pos = where.at(ha.idx);
            // Turning around the end node within the region ends at the next singular arc; the
            // guard only protects against a non-manifold boundary.
            for (std::size_t turn = 0; turn <= where.size(); ++turn) {
              const auto& lp = mc.patches[pos.patch].loops[pos.loop];
              const HalfArcId nx = lp[(pos.index + 1) % lp.size()];
              if (!regular_boundary_arc(nx)) {
                ha = nx;
                break;
              }
              pos = where.at(nx.opposite().idx);
            }
          }
          region.loops.push_back(std::move(out));
        }
      }
    }
    region.annular = region.loops.size() > 1;
    for (PatchId pid : region.patches)
      for (const auto& loop : mc.patches[pid.idx].loops)
        for (HalfArcId ha : loop) region.nodes.push_back(halfarc_from(mc, ha));
    std::sort(region.nodes.begin(), region.nodes.end());
    region.nodes.erase(std::unique(region.nodes.begin(), region.nodes.end()), region.nodes.end());
    mc.boundary_regions.push_back(std::move(region));
  }
}

}  // namespace

void build_critical(BuildContext& c) {
  MotorcycleComplex& mc = c.mc;
  const bool features = c.options.features && c.pm.has_features;
  build_links(mc);
  build_regions(mc);

  CriticalEntities& ce = mc.critical;
  for (int a = 0; a < mc.n_arcs(); ++a) {
    Arc& arc = mc.arcs[a];
    arc.critical = arc.singular || (features && arc.feature);
    if (features && arc.feature) ce.feature_arcs.push_back(ArcId(a));
  }
  for (int p = 0; p < mc.n_patches(); ++p) {
    Patch& patch = mc.patches[p];
    patch.critical = patch.boundary || (features && patch.feature);
    if (features && patch.feature) ce.feature_patches.push_back(PatchId(p));
  }
  for (int n = 0; n < mc.n_nodes(); ++n) {
    Node& node = mc.nodes[n];
    const bool crease_branch =
        node.n_boundary_singular_arcs != 0 && node.n_boundary_singular_arcs != 2;
    bool feature_node = false;
    if (features) {
      // A feature vertex, a feature curve ending or branching, or a feature leaving a
      // singularity.
      int shared = 0;
      for (HalfArcId ha : node.outgoing) {
        const Arc& a = mc.arcs[ha.arc().idx];
        shared += a.feature && a.singular;
      }
      feature_node = node.feature || (node.n_feature_arcs != 0 && node.n_feature_arcs != 2) ||
                     (node.n_feature_arcs > 0 && node.n_singular_arcs > 0 &&
                      (shared != node.n_feature_arcs || shared != node.n_singular_arcs));
    }
    node.critical = node.singular || crease_branch || feature_node;
    if (node.critical) ce.nodes.push_back(NodeId(n));
  }
  for (int l = 0; l < static_cast<int>(mc.singular_links.size()); ++l) ce.links.push_back(l);
  for (int r = 0; r < static_cast<int>(mc.boundary_regions.size()); ++r) ce.regions.push_back(r);
}

}  // namespace hexquant::mc_detail
