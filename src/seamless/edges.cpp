// SPDX-License-Identifier: MIT
// Edge structure of the snapped map: singular edges (holonomy, boundary creases and folds),
// explicitly aligned edges (features, folds), and branch edges (sanitize.md §5.4).
#include <algorithm>
#include <cmath>

#include "seamless/detail.h"

namespace hexquant::seamless_detail {
namespace {

Rotation halfface_rotation(const Working& w, int h) {
  const Rotation r = Rotation::from_index(w.rotation[h >> 1]);
  return (h & 1) ? r.inverse() : r;
}

int halfface_in(const TetMesh& m, int f, int t) { return m.halfface_tet(2 * f) == t ? 2 * f : 2 * f + 1; }

const Vec3d& corner_d(const TetMesh& m, const Working& w, int t, int v) {
  return w.value_d[4 * static_cast<std::size_t>(t) + m.local_vertex(t, v)];
}

// Outward parametric normal of boundary face f along its snapped axis, in the chart of its tet:
// +1 or -1 (the opposite vertex lies on the inner side).
int outward_sign(const TetMesh& m, const Working& w, int f) {
  const int t = m.halfface_tet(2 * f);
  const int axis = w.axis[f];
  const double opposite = w.value_d[4 * static_cast<std::size_t>(t) + m.halfface_local(2 * f)][axis];
  double plane = 0;
  for (int v : m.face_vertices(f)) plane += corner_d(m, w, t, v)[axis];
  return opposite > plane / 3 ? -1 : 1;
}

}  // namespace

bool edge_alignment(const ParamMesh& pm, const Working& w, int e, const SanitizeOptions& o,
                    EdgeAlignment& out, SnapIssue& issue) {
  const TetMesh& m = pm.mesh;
  const int t = m.edge_tets(e)[0];
  const auto& ev = m.edge_vertices(e);
  const Vec3d d = corner_d(m, w, t, ev[1]) - corner_d(m, w, t, ev[0]);
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (std::fabs(d[c]) > std::fabs(d[axis])) axis = c;
  double off = 0;
  for (int c = 0; c < 3; ++c)
    if (c != axis) off += d[c] * d[c];
  off = std::sqrt(off);
  out = {e, t, axis};
  issue = {SnapIssue::Kind::FeatureEdge, e, off, 0, norm(d)};
  return off <= o.snap_tolerance * norm(d) && norm(d) > 0;
}

EdgeStructure classify_edges(const ParamMesh& pm, const Working& w, const SanitizeOptions& o) {
  const TetMesh& m = pm.mesh;
  EdgeStructure es;
  es.singular.assign(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto tets = m.edge_tets(e);
    const auto faces = m.edge_faces(e);
    const int n = static_cast<int>(tets.size());
    bool needs_constraint = pm.has_features && pm.feature_edge[e];
    // acc maps the chart of the current tet into the chart of tets[0].
    Rotation acc = Rotation::identity();
    if (!m.is_boundary_edge(e)) {
      for (int k = 0; k < n; ++k) {
        const int f_exit = faces[(k + 1) % faces.size()];
        acc = acc * halfface_rotation(w, halfface_in(m, f_exit, tets[k])).inverse();
      }
      es.singular[e] = !acc.is_identity();
    } else {
      for (int k = 0; k + 1 < n; ++k)
        acc = acc * halfface_rotation(w, halfface_in(m, faces[k + 1], tets[k])).inverse();
      const int f0 = faces.front(), f1 = faces.back();
      int sign;
      const int slot = acc.image_of_axis(w.axis[f1], sign);
      if (slot != w.axis[f0]) {
        es.singular[e] = 1;  // crease: two aligned planes meet along the edge
      } else if (sign * outward_sign(m, w, f1) != outward_sign(m, w, f0)) {
        es.singular[e] = 1;  // fold (full turn): one plane only, so align the edge explicitly
        needs_constraint = true;
      }
    }
    if (needs_constraint) {
      EdgeAlignment a;
      SnapIssue issue;
      if (edge_alignment(pm, w, e, o, a, issue)) {
        es.constraints.push_back(a);
      } else {
        es.issues.push_back(issue);
      }
    }
  }
  return es;
}

void count_branches(const ParamMesh& pm, const SystemSolution& s, const EdgeStructure& es,
                    int& branch_edges, int& branches) {
  const TetMesh& m = pm.mesh;
  std::vector<char> branch(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    bool b = es.singular[e] || (pm.has_features && pm.feature_edge[e]);
    if (!b) {
      int count = 0;
      std::pair<int, int> label[2];
      for (int f : m.edge_faces(e)) {
        const int cs = s.face_cut_sheet[f], pl = s.face_plane[f];
        if (cs < 0 && pl < 0) continue;
        if (count < 2) label[count] = {cs, pl};  // a face can be both cut and aligned
        ++count;
      }
      b = count == 1 || count > 2 || (count == 2 && label[0] != label[1]);
    }
    branch[e] = b;
  }
  // Chains: branch edges joined at vertices with exactly two branch edges.
  std::vector<int> degree(m.n_vertices(), 0);
  branch_edges = 0;
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!branch[e]) continue;
    ++branch_edges;
    for (int v : m.edge_vertices(e)) ++degree[v];
  }
  std::vector<int> parent(m.n_edges());
  for (int e = 0; e < m.n_edges(); ++e) parent[e] = e;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<int> seen_at(m.n_vertices(), -1);
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!branch[e]) continue;
    for (int v : m.edge_vertices(e)) {
      if (degree[v] != 2) continue;
      if (seen_at[v] < 0) {
        seen_at[v] = e;
      } else {
        const int a = find(seen_at[v]), b = find(e);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  branches = 0;
  for (int e = 0; e < m.n_edges(); ++e) branches += branch[e] && find(e) == e;
}

}  // namespace hexquant::seamless_detail
