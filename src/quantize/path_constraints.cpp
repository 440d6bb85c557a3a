// SPDX-License-Identifier: MIT
// Integration of the quantization into differential path constraints (paper Sec. 6.1, eq. 13):
// a spanning tree of arc paths from a root node (a singular node, else a boundary node) to one
// anchor node per critical entity, constraining the components perpendicular to that entity, plus
// one closed path per homotopy generator of the volume. Each arc path is expressed on the tet mesh:
// a chain of face-adjacent tets containing its edges, the crossed half-faces, and the offset
// r = sum l_a * dir_a carried into the chart of the last tet.
#include <algorithm>
#include <map>
#include <queue>
#include <set>

#include "quantize/entities.h"
#include "quantize/quantize.h"
#include "quantize/separation.h"

namespace hexquant {

using namespace quantize_detail;

namespace {

// Walks mesh halfedges tet by tet, collecting crossed half-faces and the offset.
class TetWalker {
 public:
  TetWalker(const ParamMesh& pm, const ParamAnalysis& pa) : pm_(pm), pa_(pa), m_(pm.mesh) {}

  // Starts at vertex v in tet t.
  void start(int v, int t) {
    c_ = PathConstraint{};
    c_.vertex_from = v;
    c_.tet_from = t;
    tet_ = t;
    vertex_ = v;
    offset_ = {0, 0, 0};
  }
  // Moves along mesh edge e to its other endpoint; `length` is added along the edge's direction
  // (once per arc: pass 0 for the other edges of an arc).
  bool walk_edge(int e, std::int64_t length) {
    const auto [a, b] = m_.edge_vertices(e);
    const int next = a == vertex_ ? b : a;
    if (!reach_tet_with(vertex_, next)) return false;
    if (length != 0) {
      const Vec3Q& p = pm_.param_of(tet_, vertex_);
      const Vec3Q& q = pm_.param_of(tet_, next);
      int axis = -1, sign = 0;
      for (int k = 0; k < 3; ++k) {
        const int c = cmp(q[k], p[k]);
        if (c != 0) {
          if (axis >= 0) return false;  // an arc edge is axis-aligned
          axis = k;
          sign = c > 0 ? 1 : -1;
        }
      }
      if (axis < 0) return false;
      offset_[axis] += sign * length;
    }
    vertex_ = next;
    return true;
  }
  PathConstraint finish(std::array<bool, 3> constrained) {
    c_.vertex_to = vertex_;
    c_.tet_to = tet_;
    c_.offset = Vec3i(offset_[0], offset_[1], offset_[2]);
    c_.constrained = constrained;
    return c_;
  }
  int tet() const { return tet_; }

 private:
  // Moves tet_ through faces around vertex v until it contains the edge (v, w); breadth first
  // inside the star of v, carrying the offset into the new chart at every crossed face.
  bool reach_tet_with(int v, int w) {
    auto contains = [&](int t) { return m_.local_vertex(t, w) >= 0; };
    if (contains(tet_)) return true;
    std::map<int, int> via;  // tet -> half-face crossed to enter it
    std::queue<int> queue;
    via[tet_] = -1;
    queue.push(tet_);
    int found = -1;
    while (!queue.empty() && found < 0) {
      const int t = queue.front();
      queue.pop();
      for (int i = 0; i < 4; ++i) {
        if (m_.tet(t)[i] == v) continue;  // the face opposite v does not contain v
        const int h = m_.tet_halfface(t, i);
        const int n = m_.halfface_tet(h ^ 1);
        if (n < 0 || via.count(n)) continue;
        via[n] = h;
        if (contains(n)) {
          found = n;
          break;
        }
        queue.push(n);
      }
    }
    if (found < 0) return false;
    std::vector<int> path;
    for (int t = found; via.at(t) >= 0; t = m_.halfface_tet(via.at(t))) path.push_back(via.at(t));
    std::reverse(path.begin(), path.end());
    for (int h : path) {
      c_.halffaces.push_back(h);
      offset_ = rotate(pa_.rotation(h), offset_);
    }
    tet_ = found;
    return true;
  }

  const ParamMesh& pm_;
  const ParamAnalysis& pa_;
  const TetMesh& m_;
  PathConstraint c_;
  int tet_ = -1, vertex_ = -1;
  IVec offset_{0, 0, 0};
};

// Mesh halfedges of a halfarc, in walking order.
std::vector<int> halfarc_edges(const MotorcycleComplex& mc, HalfArcId ha) {
  std::vector<int> out;
  const auto& he = mc.arc(ha.arc()).halfedges;
  if (ha.side() == 0) {
    for (int h : he) out.push_back(h >> 1);
  } else {
    for (auto it = he.rbegin(); it != he.rend(); ++it) out.push_back(*it >> 1);
  }
  return out;
}

// Axes (in the chart of tet t) that entity e fixes at vertex v: the two across a link, the normal
// of a region. Read from the entity's elements in the MC block chart of t's block.
int fixed_axes(const MotorcycleComplex& mc, const EntityIndex& ent, const McIndex& ix, int e,
               NodeId n, int t) {
  const BlockId b = mc.tet_block[t];
  const Rotation to_input = mc.tet_transition[t].rotation.inverse();
  const Block& blk = mc.block(b);
  const std::optional<Vec3Q> pos = node_position(mc, n, b);
  if (!pos) return 7;  // ambiguous occurrence (self-adjacency): constrain all components
  const int o = ix.positions.find(b, *pos);
  int mask = 0;
  const Entity& en = ent.entities[e];
  if (o < 0) return 7;
  if (en.kind == Entity::Kind::Link) {
    for (auto [k, end] : ix.occurrence_arcs[b.idx][o]) {
      const BlockArc& ba = blk.arcs[k];
      if (ent.arc_link[ba.arc.idx] != e) continue;
      const int axis = dir_axis(rotate_dir(to_input, ba.dir));
      mask |= 7 & ~(1 << axis);
    }
  } else {
    for (int side = 0; side < 6; ++side) {
      for (HalfPatchId hp : blk.sides[side]) {
        if (ent.patch_region[hp.patch().idx] != e) continue;
        const Patch& p = mc.patch(hp.patch());
        bool has = false;
        for (const auto& loop : p.loops)
          for (HalfArcId h : loop) has = has || halfarc_from(mc, h) == n;
        if (has) mask |= 1 << dir_axis(rotate_dir(to_input, side));
      }
    }
  }
  return mask;
}

}  // namespace

Result<PathConstraintSet> extract_path_constraints(const MotorcycleComplex& mc, const ParamMesh& pm,
                                                   const ParamAnalysis& pa, const Quantization& q) {
  PathConstraintSet out;
  out.hexes = q.hexes;
  out.scale = q.scale;
  if (mc.n_nodes() == 0)
    return make_error(ErrorCode::StageFailed, "path constraints: empty complex");
  const McIndex ix(mc);
  const EntityIndex ent = collect_entities(mc);
  // Root: a singular node, else a boundary node (paper Sec. 6.1).
  int root = -1;
  for (int n = 0; n < mc.n_nodes() && root < 0; ++n)
    if (mc.nodes[n].singular) root = n;
  for (int n = 0; n < mc.n_nodes() && root < 0; ++n)
    if (mc.nodes[n].boundary) root = n;
  if (root < 0) root = 0;
  const int root_vertex = mc.nodes[root].vertex;
  out.root_vertex = root_vertex;
  out.root_tet = pm.mesh.vertex_tets(root_vertex)[0];

  // BFS tree over the arc graph from the root (shortest paths in arcs).
  std::vector<HalfArcId> parent(mc.n_nodes());
  std::vector<char> seen(mc.n_nodes(), 0);
  std::vector<int> order;
  std::queue<int> queue;
  queue.push(root);
  seen[root] = 1;
  while (!queue.empty()) {
    const int n = queue.front();
    queue.pop();
    order.push_back(n);
    for (HalfArcId ha : mc.nodes[n].outgoing) {
      const int m = halfarc_to(mc, ha).idx;
      if (seen[m]) continue;
      seen[m] = 1;
      parent[m] = ha;
      queue.push(m);
    }
  }
  std::vector<int> depth(mc.n_nodes(), 0);
  for (int n : order)
    if (parent[n].is_valid()) depth[n] = depth[halfarc_from(mc, parent[n]).idx] + 1;
  auto tree_path = [&](int n) {
    std::vector<HalfArcId> path;
    while (parent[n].is_valid()) {
      path.push_back(parent[n]);
      n = halfarc_from(mc, parent[n]).idx;
    }
    std::reverse(path.begin(), path.end());
    return path;
  };

  TetWalker walker(pm, pa);
  auto walk = [&](const std::vector<HalfArcId>& path) -> bool {
    for (HalfArcId ha : path) {
      const auto edges = halfarc_edges(mc, ha);
      for (std::size_t i = 0; i < edges.size(); ++i) {
        if (!walker.walk_edge(edges[i], i == 0 ? q.length[ha.arc().idx] : 0)) return false;
      }
    }
    return true;
  };

  // Per critical entity the components it fixes, at its node nearest to the root (the anchor)
  // and, for links, at every other node too: a link may turn at a regular node (two singular arcs
  // meeting at an angle), after which other components are constant. Feature vertices are fixed
  // in all components. Redundant rows are detected exactly by the integer-grid map's eliminator.
  // Entity -1: all components.
  auto constrain = [&](int n, int entity) -> Result<bool> {
    if (n == root) return true;  // pinned at the origin already
    walker.start(root_vertex, out.root_tet);
    if (!walk(tree_path(n))) {
      return make_error(ErrorCode::StageFailed,
                        "path constraints: cannot follow the arc path to node " +
                            std::to_string(n) + " through the tet mesh");
    }
    // fixed_axes reads the chart of the tet the walk ends in.
    const int mask = entity < 0 ? 7 : fixed_axes(mc, ent, ix, entity, NodeId(n), walker.tet());
    if (mask != 0)
      out.constraints.push_back(walker.finish({(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0}));
    return true;
  };
  for (int e = 0; e < static_cast<int>(ent.entities.size()); ++e) {
    int anchor = -1;
    std::vector<int> nodes;
    for (int n = 0; n < mc.n_nodes(); ++n) {
      const auto& es = ent.node_entities[n];
      if (!seen[n] || std::find(es.begin(), es.end(), e) == es.end()) continue;
      nodes.push_back(n);
      if (anchor < 0 || depth[n] < depth[anchor]) anchor = n;
    }
    if (anchor < 0) {
      return make_error(ErrorCode::StageFailed, "path constraints: " + ent.entities[e].name +
                                                    " is not connected to the root");
    }
    if (ent.entities[e].kind != Entity::Kind::Link) nodes = {anchor};
    for (int n : nodes)
      if (auto ok = constrain(n, e); !ok) return ok.error();
  }
  for (int n = 0; n < mc.n_nodes(); ++n) {
    if (!mc.nodes[n].feature || !seen[n]) continue;
    if (auto ok = constrain(n, -1); !ok) return ok.error();
  }
  // Generator cycles of the volume: root -> cycle start -> around -> back to the root.
  for (const GeneratorCycle& g : generator_cycles(ix, ent)) {
    if (!g.volume || g.halfarcs.empty()) continue;
    const int start = halfarc_from(mc, g.halfarcs.front()).idx;
    const std::vector<HalfArcId> to_start = tree_path(start);
    std::vector<HalfArcId> path = to_start;
    path.insert(path.end(), g.halfarcs.begin(), g.halfarcs.end());
    for (auto it = to_start.rbegin(); it != to_start.rend(); ++it) path.push_back(it->opposite());
    walker.start(root_vertex, out.root_tet);
    if (!walk(path)) {
      return make_error(ErrorCode::StageFailed,
                        "path constraints: cannot follow " + g.what + " through the tet mesh");
    }
    out.constraints.push_back(walker.finish({true, true, true}));
  }
  return out;
}

}  // namespace hexquant
