// SPDX-License-Identifier: MIT
// Incidences in block charts (mc.md §5.6): the block sectors around every arc and node, the sides,
// edges, corners, arcs and nodes of every block.
#include <algorithm>
#include <tuple>

#include "mc/build_detail.h"

namespace hexquant::mc_detail {
namespace {

// Location of an arc in a wedge: flat (side), convex 90 degrees (block edge) or neither.
BoxLocation wedge_location(const BuildContext& c, const Wedge& w, int e) {
  const TetMesh& m = c.mesh();
  const Dir n1 = c.hf_normal[w.h_start], n2 = c.hf_normal[w.h_end];
  if (n1 == kNoDir || n2 == kNoDir) return {};
  if (n1 == n2) return {2, n1};
  if (dir_axis(n1) == dir_axis(n2)) return {};
  // Convex iff the far vertex of the end face lies inside the start face's plane.
  const int t_end = m.halfface_tet(w.h_end);
  const auto& ev = m.edge_vertices(e);
  int z = -1;
  for (int v : m.face_vertices(w.h_end >> 1))
    if (v != ev[0] && v != ev[1]) z = v;
  const int k = dir_axis(n1);
  const Rational& plane = block_param_of(c.mc, m, m.halfface_tet(w.h_start), ev[0])[k];
  const int side = cmp(block_param_of(c.mc, m, t_end, z)[k], plane) * dir_sign(n1);
  if (side >= 0) return {};
  return {1, block_edge_index(n1, n2)};
}

void build_arc_wedges(BuildContext& c) {
  const TetMesh& m = c.mesh();
  MotorcycleComplex& mc = c.mc;
  for (int a = 0; a < mc.n_arcs(); ++a) {
    Arc& arc = mc.arcs[a];
    const int he = arc.halfedges[0];
    const int e = he >> 1;
    const int x = halfedge_tail(m, he), y = halfedge_head(m, he);
    const auto tets = m.edge_tets(e);
    for (const Wedge& w : edge_wedges(m, c.bb, e)) {
      ArcWedge aw;
      aw.tet = tets[w.k0];
      aw.block = mc.tet_block[aw.tet];
      aw.from = block_param_of(mc, m, aw.tet, x);
      aw.dir = difference_dir(aw.from, block_param_of(mc, m, aw.tet, y));
      aw.location = wedge_location(c, w, e);
      aw.first = mc.halfface_halfpatch[w.h_start];
      aw.last = mc.halfface_halfpatch[w.h_end];
      arc.wedges.push_back(std::move(aw));
    }
    if (he & 1) {  // edge_tets run counter-clockwise around edge_vertices[0] -> [1]
      std::reverse(arc.wedges.begin(), arc.wedges.end());
      for (ArcWedge& aw : arc.wedges) std::swap(aw.first, aw.last);
    }
  }
}

void build_node_sectors(BuildContext& c) {
  const TetMesh& m = c.mesh();
  MotorcycleComplex& mc = c.mc;
  std::vector<int> sector_of(m.n_tets(), -1);
  std::vector<int> queue;
  for (Node& node : mc.nodes) {
    const int v = node.vertex;
    const auto star = m.vertex_tets(v);
    for (int t0 : star) {
      if (sector_of[t0] >= 0) continue;
      const int s = static_cast<int>(node.sectors.size());
      queue.assign(1, t0);
      sector_of[t0] = s;
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const int t = queue[qi];
        const int lv = m.local_vertex(t, v);
        for (int i = 0; i < 4; ++i) {
          if (i == lv) continue;
          const int h = m.tet_halfface(t, i);
          if (c.bb[h >> 1]) continue;
          const int t2 = m.halfface_tet(h ^ 1);
          if (sector_of[t2] >= 0) continue;
          sector_of[t2] = s;
          queue.push_back(t2);
        }
      }
      NodeSector sec;
      sec.tet = t0;
      sec.block = mc.tet_block[t0];
      sec.position = block_param_of(mc, m, t0, v);
      const Block& b = mc.blocks[sec.block.idx];
      sec.location = locate_in_box(sec.position, b.lo, b.hi);
      node.t_junction = node.t_junction || sec.location.dim != 0;
      node.sectors.push_back(std::move(sec));
    }
    for (int t : star) {
      const int lv = m.local_vertex(t, v);
      for (int i = 0; i < 4; ++i) {
        if (i == lv) continue;
        const int h = m.tet_halfface(t, i);
        if (!c.bb[h >> 1]) continue;
        const int t2 = m.halfface_tet(h ^ 1);
        node.links.push_back({sector_of[t], t2 < 0 ? -1 : sector_of[t2], mc.halfface_halfpatch[h]});
      }
    }
    auto key = [](const NodeSectorLink& l) { return std::tuple(l.a, l.b, l.halfpatch.idx); };
    std::sort(node.links.begin(), node.links.end(),
              [&](const auto& x, const auto& y) { return key(x) < key(y); });
    node.links.erase(std::unique(node.links.begin(), node.links.end(),
                                 [&](const auto& x, const auto& y) { return key(x) == key(y); }),
                     node.links.end());
    for (int t : star) sector_of[t] = -1;
  }
}

}  // namespace

void build_incidences(BuildContext& c) {
  MotorcycleComplex& mc = c.mc;
  build_arc_wedges(c);
  build_node_sectors(c);

  for (int p = 0; p < mc.n_patches(); ++p) {
    const Patch& patch = mc.patches[p];
    for (int s = 0; s < 2; ++s) {
      if (!patch.blocks[s].is_valid() || patch.side[s] == kNoDir) continue;
      mc.blocks[patch.blocks[s].idx].sides[patch.side[s]].push_back(HalfPatchId(PatchId(p), s));
    }
    if (patch.self_adjacent()) mc.blocks[patch.blocks[0].idx].self_adjacent = true;
  }

  // Block arcs and edges (sorted along the edge axis by the lower end of each arc).
  std::vector<std::array<std::vector<std::pair<Rational, HalfArcId>>, 12>> edge_arcs(mc.n_blocks());
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    for (std::size_t i = 0; i < arc.wedges.size(); ++i) {
      const ArcWedge& w = arc.wedges[i];
      Block& b = mc.blocks[w.block.idx];
      for (std::size_t j = 0; j < i; ++j)
        if (arc.wedges[j].block == w.block) b.self_adjacent = true;
      b.arcs.push_back(BlockArc{ArcId(a), w.dir, w.from, w.location});
      if (w.location.dim != 1 || w.dir == kNoDir) continue;
      const int k = dir_axis(w.dir);
      const bool plus = dir_sign(w.dir) > 0;
      Rational lower = plus ? w.from[k] : Rational(w.from[k] - arc.length);
      edge_arcs[w.block.idx][w.location.index].emplace_back(std::move(lower),
                                                            HalfArcId(ArcId(a), plus ? 0 : 1));
    }
  }
  for (int bi = 0; bi < mc.n_blocks(); ++bi) {
    Block& b = mc.blocks[bi];
    for (int e = 0; e < 12; ++e) {
      auto& list = edge_arcs[bi][e];
      std::sort(list.begin(), list.end(),
                [](const auto& x, const auto& y) { return x.first < y.first; });
      for (auto& [key, ha] : list) b.edges[e].push_back(ha);
      if (b.edges[e].empty()) continue;
      const auto corners = block_edge_corners(e);
      if (!b.corners[corners[0]].is_valid())
        b.corners[corners[0]] = halfarc_from(mc, b.edges[e].front());
      if (!b.corners[corners[1]].is_valid())
        b.corners[corners[1]] = halfarc_to(mc, b.edges[e].back());
    }
  }

  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    for (std::size_t i = 0; i < node.sectors.size(); ++i) {
      const NodeSector& s = node.sectors[i];
      Block& b = mc.blocks[s.block.idx];
      for (std::size_t j = 0; j < i; ++j)
        if (node.sectors[j].block == s.block) b.self_adjacent = true;
      b.nodes.push_back(BlockNode{NodeId(n), s.position, s.location});
    }
  }
}

}  // namespace hexquant::mc_detail
