// SPDX-License-Identifier: MIT
// Independent validator, part 2: arcs (chains, straightness, lengths, wedges, singular cover),
// block incidences (sides, edges, corners), nodes, singular links (Def. 5), boundary regions
// (Def. 6) and the Euler characteristic.
#include <algorithm>
#include <set>

#include "mc/validate_detail.h"

namespace hexquant::mc_validate {
namespace {

int tail(const TetMesh& m, int he) {
  return m.edge_vertices(he >> 1)[he & 1];
}
int head(const TetMesh& m, int he) {
  return m.edge_vertices(he >> 1)[1 - (he & 1)];
}
HalfArcId next_in(const std::vector<HalfArcId>& loop, std::size_t i) {
  return loop[(i + 1) % loop.size()];
}
NodeId from_of(const MotorcycleComplex& mc, HalfArcId ha) {
  return ha.side() == 0 ? mc.arcs[ha.arc().idx].from : mc.arcs[ha.arc().idx].to;
}
NodeId to_of(const MotorcycleComplex& mc, HalfArcId ha) {
  return from_of(mc, ha.opposite());
}

// Finds a tet around v containing edge e, starting from tet t0 whose chart maps into the
// reference chart by r0; returns the tet and writes its rotation into the reference chart.
class StarSearch {
 public:
  StarSearch(const ParamMesh& pm, const ParamAnalysis& pa)
      : pm_(pm), pa_(pa), stamp_(pm.mesh.n_tets(), 0), rot_(pm.mesh.n_tets()) {}
  int find(int v, int e, int t0, Rotation r0, Rotation& r_out) {
    const TetMesh& m = pm_.mesh;
    ++epoch_;
    queue_.assign(1, t0);
    stamp_[t0] = epoch_;
    rot_[t0] = r0;
    for (std::size_t qi = 0; qi < queue_.size(); ++qi) {
      const int t = queue_[qi];
      for (int j = 0; j < 6; ++j)
        if (m.tet_edge(t, j) == e) {
          r_out = rot_[t];
          return t;
        }
      const int lv = m.local_vertex(t, v);
      for (int i = 0; i < 4; ++i) {
        if (i == lv) continue;
        const int h2 = m.tet_halfface(t, i) ^ 1;
        const int t2 = m.halfface_tet(h2);
        if (t2 < 0 || stamp_[t2] == epoch_) continue;
        stamp_[t2] = epoch_;
        rot_[t2] = rot_[t] * pa_.rotation(h2);
        queue_.push_back(t2);
      }
    }
    return -1;
  }

 private:
  const ParamMesh& pm_;
  const ParamAnalysis& pa_;
  std::vector<unsigned> stamp_;
  std::vector<Rotation> rot_;
  std::vector<int> queue_;
  unsigned epoch_ = 0;
};

// Start and end of a halfarc's occurrence in a wedge (block chart).
std::pair<Vec3Q, Vec3Q> wedge_span(const Arc& arc, const ArcWedge& w, int side) {
  Vec3Q step;
  step[dir_axis(w.dir)] = dir_sign(w.dir) * arc.length;
  Vec3Q a = w.from, b = w.from + step;
  if (side) std::swap(a, b);
  return {a, b};
}

Vec3Q corner_point(const Block& b, int corner) {
  Vec3Q p;
  for (int k = 0; k < 3; ++k) p[k] = (corner >> k) & 1 ? b.hi[k] : b.lo[k];
  return p;
}

}  // namespace

void check_arcs(Checker& c) {
  const MotorcycleComplex& mc = c.mc;
  const TetMesh& m = c.mesh();
  const ParamAnalysis& pa = c.pa;
  StarSearch star(c.pm, pa);
  std::vector<int> in_arc(m.n_edges(), 0);
  std::vector<std::set<int>> loop_patches(mc.n_arcs());
  for (int p = 0; p < mc.n_patches(); ++p)
    for (const auto& loop : mc.patches[p].loops)
      for (HalfArcId ha : loop) loop_patches[ha.arc().idx].insert(p);

  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    const std::string name = name_arc(mc, m, a);
    const int len = static_cast<int>(arc.halfedges.size());
    bool chain = tail(m, arc.halfedges[0]) == mc.nodes[arc.from.idx].vertex &&
                 head(m, arc.halfedges[len - 1]) == mc.nodes[arc.to.idx].vertex;
    for (int j = 0; j < len; ++j) {
      const int e = arc.halfedges[j] >> 1;
      ++in_arc[e];
      if (mc.edge_arc[e].idx != a)
        c.fail(name + ": edge " + std::to_string(e) + " is not mapped to it");
      if (j + 1 < len) {
        chain = chain && head(m, arc.halfedges[j]) == tail(m, arc.halfedges[j + 1]);
        if (mc.vertex_node[head(m, arc.halfedges[j])].is_valid())
          c.fail(name + " passes through " +
                 name_node(mc, mc.vertex_node[head(m, arc.halfedges[j])].idx));
      }
      const EdgeInfo& info = pa.edges[e];
      if (info.singular != arc.singular || info.quarter_turns != arc.quarter_turns ||
          info.boundary != arc.boundary)
        c.fail(name + ": edge " + std::to_string(e) +
               " disagrees with the arc's singular/boundary flags");
    }
    if (!chain) {
      c.fail(name + ": its halfedges do not form a chain from its start to its end node");
      continue;
    }
    // Straight and axis-aligned in one continuous chart; exact length.
    int t = m.edge_tets(arc.halfedges[0] >> 1)[0];
    Rotation r = Rotation::identity();
    Dir d0 = kNoDir;
    Rational length = 0;
    bool straight = true;
    for (int j = 0; j < len && straight; ++j) {
      const int he = arc.halfedges[j];
      const int x = tail(m, he), y = head(m, he);
      if (j > 0) t = star.find(x, he >> 1, t, r, r);
      if (t < 0) {
        straight = false;
        break;
      }
      const Dir dj = axis_dir(c.pm.param_of(t, x), c.pm.param_of(t, y));
      const Dir dr = dj == kNoDir ? kNoDir : rotate_dir(r, dj);
      if (j == 0) d0 = dr;
      straight = dr != kNoDir && dr == d0;
      if (straight)
        length += abs(c.pm.param_of(t, y)[dir_axis(dj)] - c.pm.param_of(t, x)[dir_axis(dj)]);
    }
    if (!straight) {
      c.fail(name + " is not an axis-aligned straight chain of edges");
      continue;
    }
    if (length != arc.length)
      c.fail(name + ": stored length " + to_string(arc.length) + " differs from its exact length " +
             to_string(length));
    if (loop_patches[a].empty()) c.fail(name + " is on no patch boundary");
    std::set<int> stored;
    for (PatchId p : arc.patches) stored.insert(p.idx);
    if (stored != loop_patches[a])
      c.fail(name + ": its patch list differs from the patches it bounds");

    // Wedges: one per block sector between consecutive block-boundary faces at the first edge.
    const int e0 = arc.halfedges[0] >> 1;
    int n_bb = 0;
    for (int f : m.edge_faces(e0)) n_bb += c.bb[f];
    const int want = m.is_boundary_edge(e0) ? n_bb - 1 : n_bb;
    if (static_cast<int>(arc.wedges.size()) != want)
      c.fail(name + " has " + std::to_string(arc.wedges.size()) + " block wedges, its edge has " +
             std::to_string(want));
    for (const ArcWedge& w : arc.wedges) {
      const int bi = w.block.idx;
      if (mc.tet_block[w.tet] != w.block || m.local_vertex(w.tet, tail(m, arc.halfedges[0])) < 0 ||
          m.local_vertex(w.tet, head(m, arc.halfedges[0])) < 0) {
        c.fail(name + ": a wedge's tet does not hold its first edge in " + name_block(mc, bi));
        continue;
      }
      if (!c.chart_ok[bi]) continue;
      if (w.dir == kNoDir) {
        c.fail(name + " has no direction in " + name_block(mc, bi));
        continue;
      }
      const Vec3Q& x = c.at(w.tet, tail(m, arc.halfedges[0]));
      if (!(x == w.from) || axis_dir(x, c.at(w.tet, head(m, arc.halfedges[0]))) != w.dir) {
        c.fail(name + ": stored position/direction in " + name_block(mc, bi) + " is wrong");
        continue;
      }
      const Block& b = mc.blocks[bi];
      const auto [s, t_end] = wedge_span(arc, w, 0);
      bool placed = false;
      if (w.location.dim == 1 && w.location.index >= 0 && w.location.index < 12) {
        placed = dir_axis(w.dir) == block_edge_axis(w.location.index);
        for (Dir side : block_edge_sides(w.location.index)) {
          const Rational& plane = dir_sign(side) > 0 ? b.hi[dir_axis(side)] : b.lo[dir_axis(side)];
          placed = placed && s[dir_axis(side)] == plane && t_end[dir_axis(side)] == plane;
        }
      } else if (w.location.dim == 2 && w.location.index >= 0 && w.location.index < 6) {
        const Dir side = w.location.index;
        const Rational& plane = dir_sign(side) > 0 ? b.hi[dir_axis(side)] : b.lo[dir_axis(side)];
        placed = dir_axis(w.dir) != dir_axis(side) && s[dir_axis(side)] == plane &&
                 t_end[dir_axis(side)] == plane;
      }
      if (!placed)
        c.fail(name + " lies neither on a block edge nor flat on a side of " + name_block(mc, bi) +
               " (concave or folded walls)");
    }
  }
  for (int e = 0; e < m.n_edges(); ++e) {
    if (mc.edge_arc[e].is_valid() && in_arc[e] != 1)
      c.fail("edge " + std::to_string(e) + " is mapped to an arc that does not contain it once");
  }
  for (int e : pa.singular_edges) {
    if (!mc.edge_arc[e].is_valid() || !mc.arcs[mc.edge_arc[e].idx].singular)
      c.fail("singular edge " + std::to_string(e) + " does not lie on a singular arc");
  }
}

void check_blocks_incidence(Checker& c) {
  const MotorcycleComplex& mc = c.mc;
  std::vector<int> side_count(2 * static_cast<std::size_t>(mc.n_patches()), 0);
  std::vector<int> arc_occ(mc.n_blocks(), 0), node_occ(mc.n_blocks(), 0);
  for (const Arc& arc : mc.arcs)
    for (const ArcWedge& w : arc.wedges) ++arc_occ[w.block.idx];
  for (const Node& node : mc.nodes)
    for (const NodeSector& s : node.sectors) ++node_occ[s.block.idx];
  for (int bi = 0; bi < mc.n_blocks(); ++bi) {
    const Block& b = mc.blocks[bi];
    const std::string name = name_block(mc, bi);
    for (Dir d = 0; d < 6; ++d) {
      if (b.sides[d].empty()) c.fail(name + ": side " + dir_name(d) + " has no patch");
      for (HalfPatchId hp : b.sides[d]) {
        ++side_count[hp.idx];
        if (halfpatch_block(mc, hp).idx != bi || mc.patches[hp.patch().idx].side[hp.side()] != d)
          c.fail(name + ": " + name_patch(mc, hp.patch().idx) + " is listed on side " +
                 dir_name(d) + " but is not there");
      }
    }
    if (static_cast<int>(b.arcs.size()) != arc_occ[bi])
      c.fail(name + ": its arc list does not match the arcs' wedges");
    if (static_cast<int>(b.nodes.size()) != node_occ[bi])
      c.fail(name + ": its node list does not match the nodes' sectors");
    if (!c.chart_ok[bi]) continue;
    for (int e = 0; e < 12; ++e) {
      const auto& seq = b.edges[e];
      const auto ends = block_edge_corners(e);
      if (seq.empty()) {
        c.fail(name + ": block edge " + std::to_string(e) + " has no arc");
        continue;
      }
      Vec3Q at = corner_point(b, ends[0]);
      bool ok = from_of(mc, seq.front()) == b.corners[ends[0]] &&
                to_of(mc, seq.back()) == b.corners[ends[1]];
      for (HalfArcId ha : seq) {
        const Arc& arc = mc.arcs[ha.arc().idx];
        bool found = false;
        for (const ArcWedge& w : arc.wedges) {
          if (w.block.idx != bi || w.location != BoxLocation{1, e} || w.dir == kNoDir) continue;
          const auto [s, t] = wedge_span(arc, w, ha.side());
          const Dir d = ha.side() == 0 ? w.dir : negate_dir(w.dir);
          if (s == at && d == make_dir(block_edge_axis(e), 1)) {
            at = t;
            found = true;
            break;
          }
        }
        ok = ok && found;
      }
      if (!ok || !(at == corner_point(b, ends[1])))
        c.fail(name + ": the arcs of block edge " + std::to_string(e) + " do not run from corner " +
               std::to_string(ends[0]) + " to corner " + std::to_string(ends[1]));
    }
    for (int k = 0; k < 8; ++k) {
      if (!b.corners[k].is_valid()) {
        c.fail(name + ": corner " + std::to_string(k) + " has no node");
        continue;
      }
      bool here = false;
      for (const NodeSector& s : mc.nodes[b.corners[k].idx].sectors)
        here = here || (s.block.idx == bi && s.position == corner_point(b, k));
      if (!here)
        c.fail(name + ": corner " + std::to_string(k) + " is not at " +
               name_node(mc, b.corners[k].idx));
    }
  }
  for (int p = 0; p < mc.n_patches(); ++p) {
    for (int s = 0; s < 2; ++s) {
      const bool has = mc.patches[p].blocks[s].is_valid();
      if (side_count[2 * p + s] != (has ? 1 : 0))
        c.fail(name_patch(mc, p) + ": halfpatch " + std::to_string(s) + " is listed on " +
               std::to_string(side_count[2 * p + s]) + " block sides");
    }
  }
}

void check_nodes_links_regions(Checker& c) {
  const MotorcycleComplex& mc = c.mc;
  const TetMesh& m = c.mesh();
  std::vector<int> degree(mc.n_nodes(), 0), singular(mc.n_nodes(), 0);
  for (const Arc& arc : mc.arcs) {
    for (NodeId n : {arc.from, arc.to}) {
      ++degree[n.idx];
      singular[n.idx] += arc.singular;
    }
  }
  std::vector<int> sector_of(m.n_tets(), -1);
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    const std::string name = name_node(mc, n);
    if (mc.vertex_node[node.vertex].idx != n) c.fail(name + " is not mapped from its vertex");
    if (static_cast<int>(node.outgoing.size()) != degree[n])
      c.fail(name + ": its outgoing list has the wrong size");
    for (HalfArcId ha : node.outgoing)
      if (from_of(mc, ha).idx != n) c.fail(name + ": an outgoing halfarc does not start there");
    if (degree[n] < 2)
      c.fail(name + " has a dangling arc (degree " + std::to_string(degree[n]) + ")");
    if (node.n_singular_arcs != singular[n] ||
        node.singular != (singular[n] != 0 && singular[n] != 2))
      c.fail(name + ": its singular arc count is wrong");
    // Sectors: tets around the vertex connected through non-wall faces.
    const int v = node.vertex;
    int n_sectors = 0;
    for (int t0 : m.vertex_tets(v)) {
      if (sector_of[t0] >= 0) continue;
      std::vector<int> queue{t0};
      sector_of[t0] = n_sectors;
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const int t = queue[qi];
        for (int i = 0; i < 4; ++i) {
          if (m.tet(t)[i] == v) continue;
          const int h = m.tet_halfface(t, i);
          const int t2 = m.halfface_tet(h ^ 1);
          if (c.bb[h >> 1] || sector_of[t2] >= 0) continue;
          sector_of[t2] = n_sectors;
          queue.push_back(t2);
        }
      }
      ++n_sectors;
    }
    for (int t : m.vertex_tets(v)) sector_of[t] = -1;
    if (n_sectors != static_cast<int>(node.sectors.size()))
      c.fail(name + " has " + std::to_string(node.sectors.size()) +
             " block sectors, its vertex has " + std::to_string(n_sectors));
    for (const NodeSector& s : node.sectors) {
      const Block& b = mc.blocks[s.block.idx];
      if (mc.tet_block[s.tet] != s.block || m.local_vertex(s.tet, v) < 0 ||
          !c.chart_ok[s.block.idx])
        continue;
      if (!(c.at(s.tet, v) == s.position) || locate_in_box(s.position, b.lo, b.hi) != s.location)
        c.fail(name + ": its position in " + name_block(mc, s.block.idx) + " is wrong");
    }
  }

  // Def. 5: links partition the singular arcs; inner nodes are regular (2 singular arcs).
  std::vector<int> in_link(mc.n_arcs(), 0);
  std::size_t link_edges = 0;
  for (std::size_t l = 0; l < mc.singular_links.size(); ++l) {
    const SingularLink& link = mc.singular_links[l];
    const std::string name = "singular link " + std::to_string(l);
    bool ok = !link.halfarcs.empty() && link.nodes.size() == link.halfarcs.size() + 1;
    for (std::size_t i = 0; ok && i < link.halfarcs.size(); ++i) {
      const HalfArcId ha = link.halfarcs[i];
      ++in_link[ha.arc().idx];
      link_edges += mc.arcs[ha.arc().idx].halfedges.size();
      ok = mc.arcs[ha.arc().idx].singular && from_of(mc, ha) == link.nodes[i] &&
           to_of(mc, ha) == link.nodes[i + 1];
      if (ok && i + 1 < link.halfarcs.size()) ok = singular[link.nodes[i + 1].idx] == 2;
    }
    if (ok && !link.cyclic)
      ok = singular[link.nodes.front().idx] != 2 && singular[link.nodes.back().idx] != 2;
    if (ok && link.cyclic) ok = link.nodes.front() == link.nodes.back();
    if (!ok)
      c.fail(name + " is not a maximal chain of singular arcs through regular nodes (Def. 5)");
  }
  for (int a = 0; a < mc.n_arcs(); ++a)
    if (mc.arcs[a].singular && in_link[a] != 1)
      c.fail(name_arc(mc, m, a) + " is singular but in " + std::to_string(in_link[a]) +
             " singular links");
  if (mc.singular_links.size() != c.pa.singular_links.size() ||
      link_edges != c.pa.singular_edges.size())
    c.fail("the complex has " + std::to_string(mc.singular_links.size()) + " singular links over " +
           std::to_string(link_edges) + " edges, the tet mesh " +
           std::to_string(c.pa.singular_links.size()) + " over " +
           std::to_string(c.pa.singular_edges.size()));

  // Def. 6: regions partition the boundary patches and are closed under regular boundary arcs.
  std::vector<int> region(mc.n_patches(), -1);
  for (std::size_t r = 0; r < mc.boundary_regions.size(); ++r)
    for (PatchId p : mc.boundary_regions[r].patches) {
      if (region[p.idx] >= 0 || !mc.patches[p.idx].boundary)
        c.fail("boundary region " + std::to_string(r) + ": " + name_patch(mc, p.idx) +
               " is not a boundary patch of it alone");
      region[p.idx] = static_cast<int>(r);
    }
  for (int p = 0; p < mc.n_patches(); ++p)
    if (mc.patches[p].boundary && region[p] < 0)
      c.fail(name_patch(mc, p) + " is in no boundary region");
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    if (arc.singular || !arc.boundary) continue;
    int r0 = -2;
    for (PatchId p : arc.patches) {
      if (!mc.patches[p.idx].boundary) continue;
      if (r0 != -2 && region[p.idx] != r0)
        c.fail("boundary region: regular boundary " + name_arc(mc, m, a) +
               " separates two regions (Def. 6)");
      r0 = region[p.idx];
    }
  }
  for (std::size_t r = 0; r < mc.boundary_regions.size(); ++r) {
    const BoundaryRegion& reg = mc.boundary_regions[r];
    std::size_t n_singular = 0, n_loop = 0;
    for (PatchId p : reg.patches)
      for (const auto& loop : mc.patches[p.idx].loops)
        for (HalfArcId ha : loop) n_singular += mc.arcs[ha.arc().idx].singular;
    bool ok = reg.annular == (reg.loops.size() > 1);
    for (const auto& loop : reg.loops) {
      n_loop += loop.size();
      for (std::size_t i = 0; ok && i < loop.size(); ++i)
        ok = mc.arcs[loop[i].arc().idx].singular &&
             to_of(mc, loop[i]) == from_of(mc, next_in(loop, i));
    }
    if (!ok || n_loop != n_singular)
      c.fail("boundary region " + std::to_string(r) +
             ": its boundary loops are not closed chains of its singular arcs");
  }

  const long chi_mc = euler_characteristic(mc), chi_mesh = euler_characteristic(m);
  if (chi_mc != chi_mesh)
    c.fail("Euler characteristic of the complex (" + std::to_string(chi_mc) +
           ") differs from the tet mesh's (" + std::to_string(chi_mesh) + ")");
}

}  // namespace hexquant::mc_validate
