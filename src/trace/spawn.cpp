// SPDX-License-Identifier: MIT
// Where walls start (mc.md §3): singular edges, concave boundary edges, feature edges and feature
// vertices.
#include <string>

#include "trace/tracer.h"

namespace hexquant::trace {
namespace {

// Alive tets around vertex v, by a flood from t0 across faces containing v.
void tets_at_vertex(const RefineMesh& m, int t0, int v, std::vector<int>& out) {
  out.clear();
  out.push_back(t0);
  for (std::size_t q = 0; q < out.size(); ++q) {
    const int t = out[q];
    for (int i = 0; i < 4; ++i) {
      if (m.tet(t)[i] == v) continue;
      const int nb = m.adj(t, i);
      if (nb < 0) continue;
      bool seen = false;
      for (int x : out) seen = seen || x == nb;
      if (!seen) out.push_back(nb);
    }
  }
}

Rational orient2(const Vec3Q& p, const Vec3Q& q, const Vec3Q& r, int i, int j) {
  return (q[i] - p[i]) * (r[j] - p[j]) - (q[j] - p[j]) * (r[i] - p[i]);
}

}  // namespace

Result<bool> Tracer::spawn_feature_vertex(int v, const std::vector<int>& tets_at_v) {
  // Find a current tet at v (the input tets at v may have been split since the list was made).
  auto find_tet = [&]() {
    for (int t0 : tets_at_v) {
      std::vector<int> kids;
      m_.leaves(t0, kids);
      for (int k : kids)
        if (m_.contains(k, v)) return k;
    }
    return -1;
  };
  std::vector<int> ts;
  // (a) Axis-aligned faces at v whose opposite edge straddles v in another coordinate: split that
  // edge at the crossing, so that an axis-aligned edge leaves v inside the face.
  for (int round = 0; round < 1000; ++round) {
    const int t0 = find_tet();
    if (t0 < 0) return true;
    tets_at_vertex(m_, t0, v, ts);
    bool changed = false;
    for (int t : ts) {
      const int lv = m_.local(t, v);
      const Vec3Q& pv = m_.param(t, lv);
      for (int i = 0; i < 4 && !changed; ++i) {
        if (i == lv) continue;
        int q = -1, r = -1;
        for (int j = 0; j < 4; ++j) {
          if (j == i || j == lv) continue;
          (q < 0 ? q : r) = j;
        }
        const Vec3Q& pq = m_.param(t, q);
        const Vec3Q& pr = m_.param(t, r);
        for (int mm = 0; mm < 3 && !changed; ++mm) {
          if (pq[mm] != pv[mm] || pr[mm] != pv[mm]) continue;
          for (int j = 0; j < 3 && !changed; ++j) {
            if (j == mm) continue;
            const Rational dq = pq[j] - pv[j], dr = pr[j] - pv[j];
            if (sgn(dq) * sgn(dr) >= 0) continue;
            m_.split_edge(t, m_.tet(t)[q], m_.tet(t)[r], Rational(dq / (dq - dr)));
            ++edge_splits_;
            changed = true;
          }
        }
      }
      if (changed) break;
    }
    if (!changed) break;
  }
  // (b) For each tet at v and each axis, the foot of v on the opposite face along that axis: if
  // strictly inside the face, split the face there.
  for (int round = 0; round < 1000; ++round) {
    const int t0 = find_tet();
    if (t0 < 0) return true;
    tets_at_vertex(m_, t0, v, ts);
    bool changed = false;
    for (int t : ts) {
      const int lv = m_.local(t, v);
      const Vec3Q& pv = m_.param(t, lv);
      const int f[3] = {(lv + 1) % 4, (lv + 2) % 4, (lv + 3) % 4};
      for (int ax = 0; ax < 3 && !changed; ++ax) {
        const int i = (ax + 1) % 3, j = (ax + 2) % 3;
        const Rational area = orient2(m_.param(t, f[0]), m_.param(t, f[1]), m_.param(t, f[2]), i, j);
        if (sgn(area) == 0) continue;
        std::array<Rational, 3> w;
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          w[k] = orient2(pv, m_.param(t, f[(k + 1) % 3]), m_.param(t, f[(k + 2) % 3]), i, j) / area;
          inside = sgn(w[k]) > 0;
        }
        if (!inside) continue;
        m_.split_face(t, lv, w);
        ++face_splits_;
        changed = true;
      }
      if (changed) break;
    }
    if (!changed) break;
  }
  const int t0 = find_tet();
  if (t0 < 0) return true;
  tets_at_vertex(m_, t0, v, ts);
  for (int t : ts) {
    for (int i = 0; i < 4; ++i) {
      const int u = m_.tet(t)[i];
      if (u == v) continue;
      for (int k = 0; k < 3; ++k) try_spawn(t, v, u, k);
    }
  }
  return true;
}

Result<bool> Tracer::spawn_sources(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& mesh = pm.mesh;
  for (int e = 0; e < mesh.n_edges(); ++e) {
    const EdgeInfo& info = pa.edges[e];
    const bool feature = pm.has_features && pm.feature_edge[e];
    const bool source = feature || (info.singular && !info.boundary) ||
                        (info.boundary && info.quarter_turns >= 3);
    if (!source) continue;
    const int a = mesh.edge_vertices(e)[0], b = mesh.edge_vertices(e)[1];
    for (int t : mesh.edge_tets(e)) {
      int axis = -1, n = 0;
      const Vec3Q& pa_ = pm.param_of(t, a);
      const Vec3Q& pb_ = pm.param_of(t, b);
      for (int c = 0; c < 3; ++c) {
        if (pa_[c] != pb_[c]) {
          axis = c;
          ++n;
        }
      }
      if (n != 1) {
        return make_error(ErrorCode::InvalidInput,
                          pm.source + ": " + (feature ? "feature" : "singular") + " edge " +
                              std::to_string(a) + "-" + std::to_string(b) +
                              " is not axis-aligned in the chart of tet " + std::to_string(t),
                          {e});
      }
      for (int k = 0; k < 3; ++k)
        if (k != axis) try_spawn(t, a, b, k);
    }
  }
  if (pm.has_features) {
    for (int v = 0; v < mesh.n_vertices(); ++v) {
      if (!pm.feature_vertex[v] || mesh.vertex_tets(v).empty()) continue;
      const auto vt = mesh.vertex_tets(v);
      auto r = spawn_feature_vertex(v, std::vector<int>(vt.begin(), vt.end()));
      if (!r) return r;
    }
  }
  return true;
}

}  // namespace hexquant::trace
