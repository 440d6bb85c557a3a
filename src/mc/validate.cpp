// SPDX-License-Identifier: MIT
// Independent validator, part 1: ids, blocks (partition, own block charts, cuboids, regularity)
// and patches (coverage, planes, transitions, rectangles, eq. 7).
#include <algorithm>
#include <map>

#include "core/predicates.h"
#include "mc/validate_detail.h"

namespace hexquant {
namespace mc_validate {

std::string name_block(const MotorcycleComplex& mc, int b) {
  const auto& tets = mc.blocks[b].tets;
  return "block " + std::to_string(b) +
         (tets.empty() ? "" : " (tet " + std::to_string(tets[0]) + ")");
}
std::string name_patch(const MotorcycleComplex& mc, int p) {
  const auto& hf = mc.patches[p].halffaces;
  return "patch " + std::to_string(p) +
         (hf.empty() ? "" : " (face " + std::to_string(hf[0] >> 1) + ")");
}
std::string name_arc(const MotorcycleComplex& mc, const TetMesh& m, int a) {
  const auto& he = mc.arcs[a].halfedges;
  if (he.empty()) return "arc " + std::to_string(a);
  const auto& ev = m.edge_vertices(he[0] >> 1);
  return "arc " + std::to_string(a) + " (edge " + std::to_string(ev[0]) + "-" +
         std::to_string(ev[1]) + ")";
}
std::string name_node(const MotorcycleComplex& mc, int n) {
  return "node " + std::to_string(n) + " (vertex " + std::to_string(mc.nodes[n].vertex) + ")";
}
std::string text(const Vec3Q& x) {
  return "(" + to_string(x[0]) + ", " + to_string(x[1]) + ", " + to_string(x[2]) + ")";
}
Dir axis_dir(const Vec3Q& a, const Vec3Q& b) {
  int axis = -1, s = 0;
  for (int k = 0; k < 3; ++k) {
    const int c = cmp(b[k], a[k]);
    if (c == 0) continue;
    if (axis >= 0) return kNoDir;
    axis = k;
    s = c;
  }
  return axis < 0 ? kNoDir : make_dir(axis, s);
}

bool check_ids(Checker& c) {
  const MotorcycleComplex& mc = c.mc;
  const TetMesh& m = c.mesh();
  const int before = c.out.n_failures;
  auto size_is = [&](std::size_t got, std::size_t want, const char* what) {
    if (got != want) {
      c.fail(std::string("embedding: ") + what + " has " + std::to_string(got) +
             " entries, the mesh needs " + std::to_string(want));
    }
  };
  size_is(mc.tet_block.size(), m.n_tets(), "tet_block");
  size_is(mc.tet_transition.size(), m.n_tets(), "tet_transition");
  size_is(mc.block_chart.size(), 4 * static_cast<std::size_t>(m.n_tets()), "block_chart");
  size_is(mc.halfface_halfpatch.size(), m.n_halffaces(), "halfface_halfpatch");
  size_is(mc.edge_arc.size(), m.n_edges(), "edge_arc");
  size_is(mc.vertex_node.size(), m.n_vertices(), "vertex_node");
  if (c.out.n_failures != before) return false;
  auto in = [](int i, int n) { return i >= 0 && i < n; };
  for (BlockId b : mc.tet_block)
    if (!in(b.idx, mc.n_blocks())) c.fail("embedding: a tet has no valid block");
  for (HalfPatchId hp : mc.halfface_halfpatch)
    if (hp.is_valid() && !in(hp.patch().idx, mc.n_patches())) c.fail("embedding: bad halfpatch id");
  for (ArcId a : mc.edge_arc)
    if (a.is_valid() && !in(a.idx, mc.n_arcs())) c.fail("embedding: bad arc id");
  for (NodeId n : mc.vertex_node)
    if (n.is_valid() && !in(n.idx, mc.n_nodes())) c.fail("embedding: bad node id");
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    if (!in(node.vertex, m.n_vertices())) c.fail("node " + std::to_string(n) + ": bad vertex");
    for (HalfArcId ha : node.outgoing)
      if (!in(ha.arc().idx, mc.n_arcs())) c.fail("node " + std::to_string(n) + ": bad halfarc");
    for (const NodeSector& s : node.sectors)
      if (!in(s.block.idx, mc.n_blocks()) || !in(s.tet, m.n_tets()))
        c.fail("node " + std::to_string(n) + ": bad sector");
  }
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    if (!in(arc.from.idx, mc.n_nodes()) || !in(arc.to.idx, mc.n_nodes()) || arc.halfedges.empty())
      c.fail("arc " + std::to_string(a) + ": bad end nodes or no edges");
    for (int he : arc.halfedges)
      if (!in(he, 2 * m.n_edges())) c.fail("arc " + std::to_string(a) + ": bad halfedge");
    for (const ArcWedge& w : arc.wedges)
      if (!in(w.block.idx, mc.n_blocks()) || !in(w.tet, m.n_tets()) || w.dir < kNoDir || w.dir > 5)
        c.fail("arc " + std::to_string(a) + ": bad wedge");
    for (PatchId p : arc.patches)
      if (!in(p.idx, mc.n_patches())) c.fail("arc " + std::to_string(a) + ": bad patch id");
  }
  for (int p = 0; p < mc.n_patches(); ++p) {
    const Patch& patch = mc.patches[p];
    if (!in(patch.blocks[0].idx, mc.n_blocks()) ||
        (patch.blocks[1].is_valid() && !in(patch.blocks[1].idx, mc.n_blocks())) ||
        patch.halffaces.empty())
      c.fail("patch " + std::to_string(p) + ": bad blocks or no faces");
    for (int h : patch.halffaces)
      if (!in(h, m.n_halffaces())) c.fail("patch " + std::to_string(p) + ": bad half-face");
    for (Dir d : patch.side)
      if (d < kNoDir || d > 5) c.fail("patch " + std::to_string(p) + ": bad side direction");
    for (const PatchSide& side : patch.sides)
      if (side.dir < kNoDir || side.dir > 5)
        c.fail("patch " + std::to_string(p) + ": bad run direction");
    for (const auto& loop : patch.loops)
      for (HalfArcId ha : loop)
        if (!in(ha.arc().idx, mc.n_arcs())) c.fail("patch " + std::to_string(p) + ": bad halfarc");
  }
  for (int b = 0; b < mc.n_blocks(); ++b) {
    const Block& block = mc.blocks[b];
    if (block.tets.empty()) c.fail("block " + std::to_string(b) + ": no tets");
    for (int t : block.tets)
      if (!in(t, m.n_tets())) c.fail("block " + std::to_string(b) + ": bad tet");
    for (const auto& side : block.sides)
      for (HalfPatchId hp : side)
        if (!in(hp.patch().idx, mc.n_patches()))
          c.fail("block " + std::to_string(b) + ": bad halfpatch");
    for (const auto& edge : block.edges)
      for (HalfArcId ha : edge)
        if (!in(ha.arc().idx, mc.n_arcs())) c.fail("block " + std::to_string(b) + ": bad halfarc");
    for (NodeId n : block.corners)
      if (n.is_valid() && !in(n.idx, mc.n_nodes()))
        c.fail("block " + std::to_string(b) + ": bad corner");
  }
  for (const SingularLink& l : mc.singular_links)
    for (HalfArcId ha : l.halfarcs)
      if (!in(ha.arc().idx, mc.n_arcs())) c.fail("singular link: bad halfarc");
  for (const BoundaryRegion& r : mc.boundary_regions) {
    for (PatchId p : r.patches)
      if (!in(p.idx, mc.n_patches())) c.fail("boundary region: bad patch");
    for (const auto& loop : r.loops)
      for (HalfArcId ha : loop)
        if (!in(ha.arc().idx, mc.n_arcs())) c.fail("boundary region: bad halfarc");
  }
  return c.out.n_failures == before;
}

void check_blocks(Checker& c) {
  const MotorcycleComplex& mc = c.mc;
  const TetMesh& m = c.mesh();
  const int nt = m.n_tets();
  c.bb.assign(m.n_faces(), 0);
  for (int f = 0; f < m.n_faces(); ++f)
    c.bb[f] = m.is_boundary_face(f) || (c.pm.has_walls && c.pm.wall_face[f]);
  c.edge_bb.assign(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e)
    for (int f : m.edge_faces(e)) c.edge_bb[e] += c.bb[f];

  std::vector<int> listed(nt, 0);
  for (int b = 0; b < mc.n_blocks(); ++b)
    for (int t : mc.blocks[b].tets) {
      ++listed[t];
      if (mc.tet_block[t].idx != b)
        c.fail("tet " + std::to_string(t) + " is listed in " + name_block(mc, b) +
               " but mapped to another block");
    }
  for (int t = 0; t < nt; ++t)
    if (listed[t] != 1)
      c.fail("tet " + std::to_string(t) + " is listed in " + std::to_string(listed[t]) + " blocks");

  // Own flood: the block chart is the input chart of tets[0].
  c.to_block.assign(nt, Transition::identity());
  c.chart.assign(4 * static_cast<std::size_t>(nt), Vec3Q());
  c.chart_ok.assign(mc.n_blocks(), 1);
  std::vector<char> reached(nt, 0);
  std::vector<int> queue;
  for (int b = 0; b < mc.n_blocks(); ++b) {
    const Block& block = mc.blocks[b];
    queue.assign(1, block.tets[0]);
    reached[block.tets[0]] = 1;
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const int t = queue[qi];
      for (int i = 0; i < 4; ++i) {
        const int h = m.tet_halfface(t, i);
        if (c.bb[h >> 1]) continue;
        const int t2 = m.halfface_tet(h ^ 1);
        if (mc.tet_block[t2].idx != b) {
          c.fail("face " + std::to_string(h >> 1) + " is not a wall but separates " +
                 name_block(mc, b) + " and " + name_block(mc, mc.tet_block[t2].idx));
          c.chart_ok[b] = 0;
          continue;
        }
        if (reached[t2]) continue;
        reached[t2] = 1;
        c.to_block[t2] = c.pa.transition(h ^ 1).then(c.to_block[t]);
        queue.push_back(t2);
      }
    }
    if (queue.size() != block.tets.size()) {
      c.fail(name_block(mc, b) + " is not connected through non-wall faces (" +
             std::to_string(queue.size()) + " of " + std::to_string(block.tets.size()) +
             " tets reached)");
      c.chart_ok[b] = 0;
    }
  }
  for (int t = 0; t < nt; ++t) {
    for (int i = 0; i < 4; ++i) c.chart[4 * t + i] = c.to_block[t].apply(c.pm.param(t, i));
    if (!(c.to_block[t] == mc.tet_transition[t]))
      c.fail("tet " + std::to_string(t) + ": stored transition into the chart of " +
             name_block(mc, mc.tet_block[t].idx) + " differs from the recomputed one");
    for (int i = 0; i < 4; ++i)
      if (!(c.chart[4 * t + i] == mc.block_chart[4 * t + i])) {
        c.fail("tet " + std::to_string(t) + ": stored block chart differs from the recomputed one");
        break;
      }
  }
  // Holonomy inside blocks.
  for (int f = 0; f < m.n_faces(); ++f) {
    if (c.bb[f]) continue;
    const int ta = m.halfface_tet(2 * f), tb = m.halfface_tet(2 * f + 1);
    if (mc.tet_block[ta] != mc.tet_block[tb]) continue;
    for (int v : m.face_vertices(f)) {
      if (!(c.at(ta, v) == c.at(tb, v))) {
        c.fail(name_block(mc, mc.tet_block[ta].idx) + " has holonomy across face " +
               std::to_string(f) + " (its tets disagree on vertex " + std::to_string(v) +
               "): not transition-free");
        c.chart_ok[mc.tet_block[ta].idx] = 0;
        break;
      }
    }
  }

  // Cuboids: box, corners inside, bb half-faces on the box planes, exact volume.
  for (int b = 0; b < mc.n_blocks(); ++b) {
    if (!c.chart_ok[b]) continue;
    const Block& block = mc.blocks[b];
    Vec3Q lo = c.chart[4 * block.tets[0]], hi = lo;
    Rational volume6 = 0;
    for (int t : block.tets) {
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) {
          const Rational& x = c.chart[4 * t + i][k];
          if (x < lo[k]) lo[k] = x;
          if (x > hi[k]) hi[k] = x;
        }
      const Rational d =
          det3(c.chart[4 * t], c.chart[4 * t + 1], c.chart[4 * t + 2], c.chart[4 * t + 3]);
      if (sgn(d) <= 0)
        c.fail("tet " + std::to_string(t) + " of " + name_block(mc, b) +
               " is not positively oriented");
      volume6 += d;
    }
    if (!(lo == block.lo) || !(hi == block.hi))
      c.fail(name_block(mc, b) + ": stored box " + text(block.lo) + "-" + text(block.hi) +
             " differs from the tets' box " + text(lo) + "-" + text(hi));
    bool proper = true;
    for (int k = 0; k < 3; ++k) proper = proper && lo[k] < hi[k];
    if (!proper) {
      c.fail(name_block(mc, b) + ": its box " + text(lo) + "-" + text(hi) + " is flat");
      continue;
    }
    const Rational box6 = Rational(6) * (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    if (volume6 != box6)
      c.fail(name_block(mc, b) + " is not a cuboid: its tets' volume " +
             to_string(Rational(volume6 / 6)) + " differs from its box volume " +
             to_string(Rational(box6 / 6)));
    for (int t : block.tets) {
      for (int i = 0; i < 4; ++i) {
        const int h = m.tet_halfface(t, i);
        if (!c.bb[h >> 1]) continue;
        // The face must lie in a box plane, with the block on the inner side.
        const Vec3Q& opp = c.chart[4 * t + i];
        bool on_plane = false;
        for (int k = 0; k < 3 && !on_plane; ++k) {
          for (int s = 0; s < 2 && !on_plane; ++s) {
            const Rational& plane = s ? hi[k] : lo[k];
            bool all = true;
            for (int j = 0; j < 4; ++j)
              if (j != i) all = all && c.chart[4 * t + j][k] == plane;
            on_plane = all && opp[k] != plane;
          }
        }
        if (!on_plane)
          c.fail("wall face " + std::to_string(h >> 1) + " of " + name_block(mc, b) +
                 " does not lie on the block's box boundary");
      }
    }
  }

  // Regular inside: edges without block-boundary faces are not singular.
  for (int e = 0; e < m.n_edges(); ++e) {
    bool on_wall = false;
    for (int f : m.edge_faces(e)) on_wall = on_wall || c.bb[f];
    if (!on_wall && c.pa.edges[e].singular)
      c.fail("singular edge " + std::to_string(e) + " lies inside " +
             name_block(mc, mc.tet_block[m.edge_tets(e)[0]].idx));
  }
}

namespace {

// Outward normal of half-face h (with tet) in the recomputed block chart.
Dir normal_of(const Checker& c, int h) {
  const TetMesh& m = c.mesh();
  const int t = m.halfface_tet(h), l = m.halfface_local(h);
  for (int k = 0; k < 3; ++k) {
    bool constant = true;
    const Rational* ref = nullptr;
    for (int j = 0; j < 4; ++j) {
      if (j == l) continue;
      if (!ref) ref = &c.chart[4 * t + j][k];
      constant = constant && c.chart[4 * t + j][k] == *ref;
    }
    if (constant) {
      const int s = cmp(c.chart[4 * t + l][k], *ref);
      return s == 0 ? kNoDir : make_dir(k, -s);
    }
  }
  return kNoDir;
}

void check_patch_rectangle(Checker& c, int p) {
  const MotorcycleComplex& mc = c.mc;
  const TetMesh& m = c.mesh();
  const Patch& patch = mc.patches[p];
  const std::string name = name_patch(mc, p);
  if (patch.loops.size() != 1) {
    c.fail(name + " has " + std::to_string(patch.loops.size()) +
           " boundary loops (a rectangle has one)");
    return;
  }
  const Dir n = patch.side[0];
  if (n == kNoDir) return;
  // Directed edges of the triangles with their coordinates in the chart of blocks[0] (a patch
  // touching itself, e.g. the cut of a ring, has vertices at two positions: use the triangle's).
  struct Occ {
    int count = 0;
    const Vec3Q* x = nullptr;
    const Vec3Q* y = nullptr;
  };
  std::map<std::pair<int, int>, Occ> directed;
  Vec3Q lo = c.at(m.halfface_tet(patch.halffaces[0]), m.halfface_vertices(patch.halffaces[0])[0]),
        hi = lo;
  for (int h : patch.halffaces) {
    const int t = m.halfface_tet(h);
    const auto v = m.halfface_vertices(h);
    for (int k = 0; k < 3; ++k) {
      Occ& o = directed[{v[k], v[(k + 1) % 3]}];
      ++o.count;
      o.x = &c.at(t, v[k]);
      o.y = &c.at(t, v[(k + 1) % 3]);
      for (int j = 0; j < 3; ++j) {
        if ((*o.x)[j] < lo[j]) lo[j] = (*o.x)[j];
        if ((*o.x)[j] > hi[j]) hi[j] = (*o.x)[j];
      }
    }
  }
  if (!(lo == patch.lo) || !(hi == patch.hi)) c.fail(name + ": stored bounding box is wrong");
  // Interior edges: the surface continues across them (exactly two wall faces there, both in the
  // patch); every other triangle edge is on the patch boundary.
  auto interior = [&](int x, int y) {
    return c.edge_bb[m.find_edge(x, y)] == 2 && directed.count({y, x}) != 0;
  };
  std::size_t n_boundary = 0;
  for (const auto& [e, o] : directed)
    if (!interior(e.first, e.second)) n_boundary += o.count;

  // Walk the loop: boundary halfedges, continuity, straightness, runs.
  const auto& loop = patch.loops[0];
  std::size_t n_walked = 0;
  std::vector<PatchSide> runs;
  std::vector<Rational> run_length;
  const Vec3Q* first_point = nullptr;
  const Vec3Q* last_point = nullptr;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const HalfArcId ha = loop[i];
    const Arc& arc = mc.arcs[ha.arc().idx];
    const HalfArcId hn = loop[(i + 1) % loop.size()];
    const NodeId to = ha.side() == 0 ? arc.to : arc.from;
    const NodeId next_from = hn.side() == 0 ? mc.arcs[hn.arc().idx].from : mc.arcs[hn.arc().idx].to;
    if (to != next_from) {
      c.fail(name + ": boundary halfarcs " + std::to_string(ha.idx) + " and " +
             std::to_string(hn.idx) + " are not consecutive");
      return;
    }
    Dir d = kNoDir;
    Vec3Q total;
    const int len = static_cast<int>(arc.halfedges.size());
    for (int j = 0; j < len; ++j) {
      const int he = ha.side() == 0 ? arc.halfedges[j] : (arc.halfedges[len - 1 - j] ^ 1);
      const auto& ev = m.edge_vertices(he >> 1);
      const int x = ev[he & 1], y = ev[1 - (he & 1)];
      const auto it = directed.find({x, y});
      if (it == directed.end() || it->second.count != 1 || interior(x, y)) {
        c.fail(name + ": halfarc " + std::to_string(ha.idx) + " is not on the patch boundary");
        return;
      }
      const Occ& o = it->second;
      if (last_point && !(*last_point == *o.x)) {
        c.fail(name + ": its boundary loop is not continuous in the chart of " +
               name_block(mc, patch.blocks[0].idx));
        return;
      }
      if (!first_point) first_point = o.x;
      last_point = o.y;
      ++n_walked;
      const Dir dj = axis_dir(*o.x, *o.y);
      if (dj == kNoDir || (d != kNoDir && dj != d)) {
        c.fail(name + ": boundary " + name_arc(mc, m, ha.arc().idx) +
               " is not straight and axis-aligned in " + name_block(mc, patch.blocks[0].idx));
        return;
      }
      d = dj;
      total += *o.y - *o.x;
    }
    if (abs(total[dir_axis(d)]) != arc.length) {
      c.fail(name + ": " + name_arc(mc, m, ha.arc().idx) + " has stored length " +
             to_string(arc.length) + " but spans " + to_string(Rational(abs(total[dir_axis(d)]))));
    }
    if (runs.empty() || runs.back().dir != d) {
      runs.push_back({d, {}});
      run_length.emplace_back(0);
    }
    runs.back().halfarcs.push_back(ha);
    run_length.back() += arc.length;
  }
  if (first_point && !(*first_point == *last_point)) {
    c.fail(name + ": its boundary loop does not close in the chart of " +
           name_block(mc, patch.blocks[0].idx));
    return;
  }
  if (n_walked != n_boundary) {
    c.fail(name + ": its boundary loop covers " + std::to_string(n_walked) + " of " +
           std::to_string(n_boundary) + " boundary edges (more loops or a slit)");
    return;
  }
  if (runs.size() > 1 && runs.front().dir == runs.back().dir) {  // rotate to a direction change
    runs.front().halfarcs.insert(runs.front().halfarcs.begin(), runs.back().halfarcs.begin(),
                                 runs.back().halfarcs.end());
    run_length.front() += run_length.back();
    runs.pop_back();
    run_length.pop_back();
  }
  if (runs.size() != 4) {
    c.fail(name + " is not a rectangle: its boundary has " + std::to_string(runs.size()) +
           " direction runs");
    return;
  }
  for (int r = 0; r < 4; ++r) {
    if (runs[(r + 1) % 4].dir != cross_dir(n, runs[r].dir)) {
      c.fail(name + " is not a counter-clockwise rectangle around " + dir_name(n) + " (runs " +
             dir_name(runs[r].dir) + " then " + dir_name(runs[(r + 1) % 4].dir) + ")");
      return;
    }
  }
  for (int r = 0; r < 2; ++r) {
    if (run_length[r] != run_length[r + 2]) {  // eq. (7) for the input lengths
      c.fail(name + ": opposite sides " + dir_name(runs[r].dir) + " and " +
             dir_name(runs[r + 2].dir) + " have lengths " + to_string(run_length[r]) + " and " +
             to_string(run_length[r + 2]) + " (eq. 7)");
    }
  }
  // Stored runs must be these runs (up to the starting run).
  bool same = patch.sides.size() == 4;
  int shift = 0;
  while (same && shift < 4 && patch.sides[0].dir != runs[shift].dir) ++shift;
  for (int r = 0; same && r < 4; ++r)
    same = shift < 4 && patch.sides[r].dir == runs[(r + shift) % 4].dir &&
           patch.sides[r].halfarcs.size() == runs[(r + shift) % 4].halfarcs.size();
  if (!same) c.fail(name + ": stored sides differ from its boundary runs");
  // Area: every triangle positive around n, total == rectangle area.
  const int k = dir_axis(n), i1 = (k + 1) % 3, i2 = (k + 2) % 3;
  Rational area2 = 0;
  for (int h : patch.halffaces) {
    const auto v = m.halfface_vertices(h);
    const int t = m.halfface_tet(h);
    const Vec3Q &a = c.at(t, v[0]), &b = c.at(t, v[1]), &cc = c.at(t, v[2]);
    Rational tri = (b[i1] - a[i1]) * (cc[i2] - a[i2]) - (b[i2] - a[i2]) * (cc[i1] - a[i1]);
    if (dir_sign(n) < 0) tri = -tri;
    if (sgn(tri) <= 0) {
      c.fail(name + ": face " + std::to_string(h >> 1) +
             " is folded or degenerate in the patch plane");
      return;
    }
    area2 += tri;
  }
  const Rational rect2 = Rational(2) * run_length[0] * run_length[1];
  if (area2 != rect2)
    c.fail(name + " is not a rectangle: its faces cover area " + to_string(Rational(area2 / 2)) +
           ", its boundary encloses " + to_string(Rational(rect2 / 2)));
}

}  // namespace

void check_patches(Checker& c) {
  const MotorcycleComplex& mc = c.mc;
  const TetMesh& m = c.mesh();
  std::vector<int> faces_of(mc.n_patches(), 0);
  for (int f = 0; f < m.n_faces(); ++f) {
    const HalfPatchId h0 = mc.halfface_halfpatch[2 * f], h1 = mc.halfface_halfpatch[2 * f + 1];
    if (!c.bb[f]) {
      if (h0.is_valid() || h1.is_valid())
        c.fail("face " + std::to_string(f) + " is inside a block but on a patch");
      continue;
    }
    if (!h0.is_valid() || h1 != h0.opposite()) {
      c.fail(std::string(m.is_boundary_face(f) ? "boundary" : "wall") + " face " +
             std::to_string(f) + " is not covered by a patch");
      continue;
    }
    ++faces_of[h0.patch().idx];
    const Patch& patch = mc.patches[h0.patch().idx];
    if (m.is_boundary_face(f) && !patch.boundary)
      c.fail("boundary face " + std::to_string(f) + " lies on " + name_patch(mc, h0.patch().idx) +
             ", not a boundary patch");
  }
  for (int p = 0; p < mc.n_patches(); ++p) {
    const Patch& patch = mc.patches[p];
    const std::string name = name_patch(mc, p);
    if (faces_of[p] != static_cast<int>(patch.halffaces.size()))
      c.fail(name + " lists " + std::to_string(patch.halffaces.size()) + " faces but " +
             std::to_string(faces_of[p]) + " faces map to it");
    if (patch.boundary != !patch.blocks[1].is_valid())
      c.fail(name + ": boundary flag and block count disagree");
    bool ok = true;
    for (int h : patch.halffaces) {
      const int f = h >> 1;
      const int t0 = m.halfface_tet(h), t1 = m.halfface_tet(h ^ 1);
      if (mc.halfface_halfpatch[h] != HalfPatchId(PatchId(p), 0) || t0 < 0 ||
          mc.tet_block[t0] != patch.blocks[0] || (t1 < 0) != patch.boundary ||
          (t1 >= 0 && mc.tet_block[t1] != patch.blocks[1])) {
        c.fail(name + ": face " + std::to_string(f) +
               " is not between its blocks on the stated sides");
        ok = false;
        break;
      }
      if (patch.boundary != m.is_boundary_face(f)) {
        c.fail(name + ": face " + std::to_string(f) +
               (patch.boundary ? " is interior" : " is on the boundary"));
        ok = false;
        break;
      }
      if (!c.chart_ok[patch.blocks[0].idx] || (t1 >= 0 && !c.chart_ok[patch.blocks[1].idx])) {
        ok = false;
        break;
      }
      if (normal_of(c, h) != patch.side[0] || (t1 >= 0 && normal_of(c, h ^ 1) != patch.side[1])) {
        c.fail(name + ": face " + std::to_string(f) + " does not face the stated block sides " +
               dir_name(patch.side[0]) + "/" + dir_name(patch.side[1]));
        ok = false;
        break;
      }
      if (t1 >= 0) {
        for (int v : m.face_vertices(f)) {
          if (!(patch.transition.apply(c.at(t0, v)) == c.at(t1, v))) {
            c.fail(name + ": its transition does not map face " + std::to_string(f) +
                   " between the block charts");
            ok = false;
            break;
          }
        }
        if (!ok) break;
      }
    }
    if (!ok) continue;
    if (patch.side[0] == kNoDir) {
      c.fail(name + " has no side in " + name_block(mc, patch.blocks[0].idx));
      continue;
    }
    if (!patch.boundary &&
        rotate_dir(patch.transition.rotation, patch.side[0]) != negate_dir(patch.side[1]))
      c.fail(name + ": its sides are not opposite under its transition");
    check_patch_rectangle(c, p);
  }
}

}  // namespace mc_validate

McValidation validate(const MotorcycleComplex& mc, const ParamMesh& pm, const ParamAnalysis& pa,
                      const McValidateOptions& options) {
  McValidation out;
  mc_validate::Checker c{mc, pm, pa, options, out, {}, {}, {}, {}, {}};
  if (static_cast<int>(pa.edges.size()) != pm.mesh.n_edges()) {
    c.fail("validate: the analysis has no singularity information");
    return out;
  }
  if (!mc_validate::check_ids(c)) return out;
  mc_validate::check_blocks(c);
  mc_validate::check_patches(c);
  mc_validate::check_arcs(c);
  mc_validate::check_blocks_incidence(c);
  mc_validate::check_nodes_links_regions(c);
  return out;
}

}  // namespace hexquant
