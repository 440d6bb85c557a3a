// SPDX-License-Identifier: MIT
// Arcs and nodes (mc.md §5.5): arc edges are edges where three or more block-boundary faces meet,
// where the block boundary creases, or that are singular or feature edges on a wall; an arc is a
// maximal chain of arc edges between nodes.
#include <algorithm>

#include "mc/build_detail.h"

namespace hexquant::mc_detail {
namespace {

// An edge with exactly two block-boundary faces is a crease if, in one of its wedges, the two
// faces have different outward normals in the block chart (flat: equal normals).
bool is_crease(const BuildContext& c, int e) {
  for (const Wedge& w : edge_wedges(c.mesh(), c.bb, e)) {
    if (c.hf_normal[w.h_start] != c.hf_normal[w.h_end]) return true;
  }
  return false;
}

struct ArcEdgeProps {
  bool singular, boundary, feature, free;
  int quarter_turns;
  bool operator==(const ArcEdgeProps&) const = default;
};

// Direction (exact) of edge e leaving vertex v in the chart of tet t, rotated by r.
Dir edge_dir_from(const ParamMesh& pm, int t, int e, int v, Rotation r) {
  const auto& ev = pm.mesh.edge_vertices(e);
  const int w = ev[0] == v ? ev[1] : ev[0];
  const Dir d = difference_dir(pm.param_of(t, v), pm.param_of(t, w));
  return d == kNoDir ? kNoDir : rotate_dir(r, d);
}

// Whether arc edges e1, e2 at vertex v continue each other in a straight line: both directions
// are expressed in the chart of one tet around v, composing rotations through faces at v. (Around
// a singular edge the rotations are about its own axis and keep the collinear case collinear.)
class StarWalker {
 public:
  explicit StarWalker(const ParamMesh& pm, const ParamAnalysis& pa)
      : pm_(pm), pa_(pa), stamp_(pm.mesh.n_tets(), 0), rot_(pm.mesh.n_tets()) {}

  bool collinear(int v, int e1, int e2) {
    const TetMesh& m = pm_.mesh;
    ++epoch_;
    const int t0 = m.edge_tets(e1)[0];
    const Dir d1 = edge_dir_from(pm_, t0, e1, v, Rotation::identity());
    if (d1 == kNoDir) return false;
    queue_.clear();
    queue_.push_back(t0);
    stamp_[t0] = epoch_;
    rot_[t0] = Rotation::identity();
    for (std::size_t qi = 0; qi < queue_.size(); ++qi) {
      const int t = queue_[qi];
      for (int j = 0; j < 6; ++j) {
        if (m.tet_edge(t, j) == e2) {
          const Dir d2 = edge_dir_from(pm_, t, e2, v, rot_[t]);
          return d2 != kNoDir && d2 == negate_dir(d1);
        }
      }
      const int lv = m.local_vertex(t, v);
      for (int i = 0; i < 4; ++i) {
        if (i == lv) continue;
        const int h2 = m.tet_halfface(t, i) ^ 1;
        const int t2 = m.halfface_tet(h2);
        if (t2 < 0 || stamp_[t2] == epoch_) continue;
        stamp_[t2] = epoch_;
        rot_[t2] = rot_[t] * pa_.rotation(h2);  // chart of t2 -> chart of t -> chart of t0
        queue_.push_back(t2);
      }
    }
    return false;
  }

 private:
  const ParamMesh& pm_;
  const ParamAnalysis& pa_;
  std::vector<unsigned> stamp_;
  std::vector<Rotation> rot_;
  std::vector<int> queue_;
  unsigned epoch_ = 0;
};

}  // namespace

Result<bool> build_arcs(BuildContext& c) {
  const TetMesh& m = c.mesh();
  const ParamMesh& pm = c.pm;
  const ParamAnalysis& pa = c.pa;
  MotorcycleComplex& mc = c.mc;
  const int ne = m.n_edges(), nv = m.n_vertices();
  const bool features = c.options.features && pm.has_features;

  auto props = [&](int e) {
    const EdgeInfo& info = pa.edges[e];
    return ArcEdgeProps{info.singular, info.boundary, features && pm.feature_edge[e] != 0,
                        c.edge_bb[e] == 1, info.quarter_turns};
  };

  c.arc_edge.assign(ne, 0);
  for (int e = 0; e < ne; ++e) {
    const int n = c.edge_bb[e];
    if (n == 0) continue;
    // One block-boundary face: a wall ends inside a block (hole or stray face). The edge is
    // kept as an arc so that the complex can still be built and validate() can name the defect.
    c.arc_edge[e] =
        n != 2 || pa.edges[e].singular || (features && pm.feature_edge[e]) || is_crease(c, e);
  }

  // Arc-edge adjacency per vertex (CSR).
  std::vector<int> offset(nv + 1, 0);
  for (int e = 0; e < ne; ++e) {
    if (!c.arc_edge[e]) continue;
    ++offset[m.edge_vertices(e)[0] + 1];
    ++offset[m.edge_vertices(e)[1] + 1];
  }
  for (int v = 0; v < nv; ++v) offset[v + 1] += offset[v];
  std::vector<int> adj(offset[nv]);
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (int e = 0; e < ne; ++e) {
      if (!c.arc_edge[e]) continue;
      adj[fill[m.edge_vertices(e)[0]]++] = e;
      adj[fill[m.edge_vertices(e)[1]]++] = e;
    }
  }

  // Nodes: arc-edge degree other than 2, a change of arc properties, a kink, or a feature vertex.
  mc.vertex_node.assign(nv, NodeId());
  StarWalker star(pm, pa);
  auto add_node = [&](int v, bool artificial) {
    mc.vertex_node[v] = NodeId(mc.n_nodes());
    Node node;
    node.vertex = v;
    node.boundary = m.is_boundary_vertex(v);
    node.feature = features && pm.feature_vertex[v];
    node.artificial = artificial;
    mc.nodes.push_back(std::move(node));
  };
  for (int v = 0; v < nv; ++v) {
    const int deg = offset[v + 1] - offset[v];
    if (deg == 0) continue;
    bool is_node = deg != 2 || (features && pm.feature_vertex[v]);
    if (!is_node) {
      const int e1 = adj[offset[v]], e2 = adj[offset[v] + 1];
      is_node = !(props(e1) == props(e2)) || !star.collinear(v, e1, e2);
    }
    if (is_node) add_node(v, false);
  }

  // Arcs: walk from each node along unused arc edges; closed chains get an artificial node.
  c.edge_pos.assign(ne, -1);
  mc.edge_arc.assign(ne, ArcId());
  auto walk = [&](int v0, int e0) {
    const ArcId a(mc.n_arcs());
    Arc arc;
    arc.from = mc.vertex_node[v0];
    int v = v0, e = e0;
    while (true) {
      const int he = halfedge_from(m, e, v);
      c.edge_pos[e] = static_cast<int>(arc.halfedges.size());
      mc.edge_arc[e] = a;
      arc.halfedges.push_back(he);
      v = halfedge_head(m, he);
      if (mc.vertex_node[v].is_valid()) break;
      const int e_next = adj[offset[v]] == e ? adj[offset[v] + 1] : adj[offset[v]];
      e = e_next;
    }
    arc.to = mc.vertex_node[v];
    const EdgeInfo& info = pa.edges[e0];
    arc.singular = info.singular;
    arc.quarter_turns = info.quarter_turns;
    arc.boundary = info.boundary;
    arc.feature = features && pm.feature_edge[e0];
    for (int h : arc.halfedges) {
      const int ed = h >> 1;
      const int t = m.edge_tets(ed)[0];
      const Vec3Q& pa_ = pm.param_of(t, m.edge_vertices(ed)[0]);
      const Vec3Q& pb_ = pm.param_of(t, m.edge_vertices(ed)[1]);
      for (int k = 0; k < 3; ++k) arc.length += abs(pb_[k] - pa_[k]);
    }
    arc.length_d = arc.length.get_d();
    mc.nodes[arc.from.idx].outgoing.push_back(HalfArcId(a, 0));
    mc.nodes[arc.to.idx].outgoing.push_back(HalfArcId(a, 1));
    mc.arcs.push_back(std::move(arc));
  };
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const int v = mc.nodes[n].vertex;
    for (int i = offset[v]; i < offset[v + 1]; ++i)
      if (!mc.edge_arc[adj[i]].is_valid()) walk(v, adj[i]);
  }
  for (int e = 0; e < ne; ++e) {
    if (!c.arc_edge[e] || mc.edge_arc[e].is_valid()) continue;
    const int v = m.edge_vertices(e)[0];
    add_node(v, true);
    walk(v, e);
  }

  for (Node& node : mc.nodes) {
    for (HalfArcId ha : node.outgoing) {
      const Arc& arc = mc.arcs[ha.arc().idx];
      node.n_singular_arcs += arc.singular;
      node.n_boundary_singular_arcs += arc.singular && arc.boundary;
      node.n_feature_arcs += arc.feature;
    }
    node.singular = node.n_singular_arcs != 0 && node.n_singular_arcs != 2;
  }
  return true;
}

}  // namespace hexquant::mc_detail
