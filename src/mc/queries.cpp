// SPDX-License-Identifier: MIT
// Direction and box helpers, and the adjacency queries of mc.h.
#include <algorithm>

#include "mc/mc.h"

namespace hexquant {

Dir rotate_dir(Rotation r, Dir d) {
  if (d == kNoDir) return kNoDir;
  int sign = 1;
  const int slot = r.image_of_axis(dir_axis(d), sign);
  return make_dir(slot, sign * dir_sign(d));
}

Dir cross_dir(Dir n, Dir d) {
  const int a = dir_axis(n), b = dir_axis(d);
  if (a == b || n == kNoDir || d == kNoDir) return kNoDir;
  // e_a x e_b = +e_c for (a, b, c) cyclic, -e_c otherwise.
  const int c = 3 - a - b;
  const int orient = ((a + 1) % 3 == b) ? 1 : -1;
  return make_dir(c, orient * dir_sign(n) * dir_sign(d));
}

const char* dir_name(Dir d) {
  static const char* names[] = {"+U", "-U", "+V", "-V", "+W", "-W"};
  return d >= 0 && d < 6 ? names[d] : "none";
}

int block_edge_index(Dir d1, Dir d2) {
  if (d1 == kNoDir || d2 == kNoDir) return -1;
  const int a1 = dir_axis(d1), a2 = dir_axis(d2);
  if (a1 == a2) return -1;
  if (a1 > a2) return block_edge_index(d2, d1);
  const int run = 3 - a1 - a2;
  return 4 * run + 2 * (dir_sign(d1) > 0) + (dir_sign(d2) > 0);
}

std::array<Dir, 2> block_edge_sides(int edge) {
  const int run = block_edge_axis(edge);
  const int b = run == 0 ? 1 : 0, c = run == 2 ? 1 : 2;
  return {make_dir(b, (edge & 2) ? 1 : -1), make_dir(c, (edge & 1) ? 1 : -1)};
}

std::array<int, 2> block_edge_corners(int edge) {
  const int run = block_edge_axis(edge);
  const auto sides = block_edge_sides(edge);
  std::array<bool, 3> hi{};
  for (Dir s : sides) hi[dir_axis(s)] = dir_sign(s) > 0;
  std::array<int, 2> out{};
  for (int end = 0; end < 2; ++end) {
    hi[run] = end == 1;
    out[end] = corner_index(hi[0], hi[1], hi[2]);
  }
  return out;
}

BoxLocation locate_in_box(const Vec3Q& p, const Vec3Q& lo, const Vec3Q& hi) {
  int on = 0;
  std::array<int, 3> where{};  // -1 lo, +1 hi, 0 strictly between
  for (int k = 0; k < 3; ++k) {
    if (p[k] < lo[k] || p[k] > hi[k]) return {};
    where[k] = p[k] == lo[k] ? -1 : (p[k] == hi[k] ? 1 : 0);
    on += where[k] != 0;
  }
  switch (on) {
    case 3:
      return {0, corner_index(where[0] > 0, where[1] > 0, where[2] > 0)};
    case 2: {
      Dir d[2];
      int n = 0;
      for (int k = 0; k < 3; ++k)
        if (where[k] != 0) d[n++] = make_dir(k, where[k]);
      return {1, block_edge_index(d[0], d[1])};
    }
    case 1:
      for (int k = 0; k < 3; ++k)
        if (where[k] != 0) return {2, make_dir(k, where[k])};
      return {};
    default:
      return {3, 0};
  }
}

NodeId halfarc_from(const MotorcycleComplex& mc, HalfArcId ha) {
  const Arc& a = mc.arcs[ha.arc().idx];
  return ha.side() == 0 ? a.from : a.to;
}
NodeId halfarc_to(const MotorcycleComplex& mc, HalfArcId ha) {
  const Arc& a = mc.arcs[ha.arc().idx];
  return ha.side() == 0 ? a.to : a.from;
}

Dir halfarc_direction(const MotorcycleComplex& mc, HalfArcId ha, BlockId b) {
  Dir d = kNoDir;
  for (const ArcWedge& w : mc.arcs[ha.arc().idx].wedges) {
    if (w.block != b) continue;
    if (d != kNoDir && d != w.dir) return kNoDir;
    d = w.dir;
  }
  return ha.side() == 0 || d == kNoDir ? d : negate_dir(d);
}

BlockId halfpatch_block(const MotorcycleComplex& mc, HalfPatchId hp) {
  return mc.patches[hp.patch().idx].blocks[hp.side()];
}

Dir halfpatch_normal(const MotorcycleComplex& mc, HalfPatchId hp) {
  const Patch& p = mc.patches[hp.patch().idx];
  if (hp.side() == 1 && p.boundary) return negate_dir(p.side[0]);
  return p.side[hp.side()];
}

Transition halfpatch_transition(const MotorcycleComplex& mc, HalfPatchId hp) {
  const Patch& p = mc.patches[hp.patch().idx];
  if (p.boundary) return Transition::identity();
  return hp.side() == 0 ? p.transition : p.transition.inverse();
}

std::vector<PatchSide> halfpatch_sides(const MotorcycleComplex& mc, HalfPatchId hp) {
  const Patch& p = mc.patches[hp.patch().idx];
  if (hp.side() == 0) return p.sides;
  // The opposite side runs the loop backwards with opposite halfarcs; directions are those of
  // the reversed halfarcs, mapped into the chart of blocks[1] (the inner block on the boundary).
  const Rotation r = p.boundary ? Rotation::identity() : p.transition.rotation;
  std::vector<PatchSide> out;
  for (auto it = p.sides.rbegin(); it != p.sides.rend(); ++it) {
    PatchSide s;
    s.dir = it->dir == kNoDir ? kNoDir : rotate_dir(r, negate_dir(it->dir));
    for (auto h = it->halfarcs.rbegin(); h != it->halfarcs.rend(); ++h)
      s.halfarcs.push_back(h->opposite());
    out.push_back(std::move(s));
  }
  return out;
}

std::array<NodeId, 4> patch_corners(const MotorcycleComplex& mc, HalfPatchId hp) {
  std::array<NodeId, 4> out{};
  const auto sides = halfpatch_sides(mc, hp);
  if (sides.size() != 4) return out;
  for (int i = 0; i < 4; ++i) out[i] = halfarc_from(mc, sides[i].halfarcs.front());
  return out;
}

std::optional<Vec3Q> node_position(const MotorcycleComplex& mc, NodeId n, BlockId b) {
  std::optional<Vec3Q> out;
  for (const NodeSector& s : mc.nodes[n.idx].sectors) {
    if (s.block != b) continue;
    if (out && !(*out == s.position)) return std::nullopt;
    out = s.position;
  }
  return out;
}

bool is_flat_in_block(const MotorcycleComplex& mc, ArcId a, BlockId b) {
  bool any = false;
  for (const ArcWedge& w : mc.arcs[a.idx].wedges) {
    if (w.block != b) continue;
    if (w.location.dim != 2) return false;
    any = true;
  }
  return any;
}

bool is_flat_arc(const MotorcycleComplex& mc, ArcId a) {
  const auto& wedges = mc.arcs[a.idx].wedges;
  return !wedges.empty() && std::all_of(wedges.begin(), wedges.end(),
                                        [](const ArcWedge& w) { return w.location.dim == 2; });
}

std::vector<BlockInChart> blocks_around_node(const MotorcycleComplex& mc, NodeId n) {
  const Node& node = mc.nodes[n.idx];
  std::vector<BlockInChart> out;
  if (node.sectors.empty()) return out;
  std::vector<int> seen(node.sectors.size(), 0);
  out.push_back({node.sectors[0].block, 0, Transition::identity()});
  seen[0] = 1;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int s = out[i].occurrence;
    for (const NodeSectorLink& l : node.links) {
      if (l.a != s || l.b < 0 || seen[l.b]) continue;
      seen[l.b] = 1;
      out.push_back({node.sectors[l.b].block, l.b,
                     out[i].from_reference.then(halfpatch_transition(mc, l.halfpatch))});
    }
  }
  return out;
}

std::vector<BlockInChart> blocks_around_arc(const MotorcycleComplex& mc, ArcId a) {
  const Arc& arc = mc.arcs[a.idx];
  std::vector<BlockInChart> out;
  Transition acc = Transition::identity();
  for (std::size_t i = 0; i < arc.wedges.size(); ++i) {
    if (i > 0) acc = acc.then(halfpatch_transition(mc, arc.wedges[i - 1].last));
    out.push_back({arc.wedges[i].block, static_cast<int>(i), acc});
  }
  return out;
}

long euler_characteristic(const MotorcycleComplex& mc) {
  return static_cast<long>(mc.n_nodes()) - mc.n_arcs() + mc.n_patches() - mc.n_blocks();
}

long euler_characteristic(const TetMesh& m) {
  return static_cast<long>(m.n_vertices() - m.n_unused_vertices()) - m.n_edges() + m.n_faces() -
         m.n_tets();
}

}  // namespace hexquant
