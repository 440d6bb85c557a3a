// SPDX-License-Identifier: MIT
// Exact 1 -> 8 subdivision (edge midpoints; 4 corner tets + 4 tets around an octahedron diagonal).
#include <algorithm>
#include <climits>

#include "core/predicates.h"
#include "generate/generate.h"

namespace hexquant {
namespace {

// Local nodes of a refined tet: 0..3 the corners, 4 + j the midpoint of local edge j
// (kTetEdge: 01, 02, 03, 12, 13, 23).
constexpr int kCorner[4][4] = {{0, 4, 5, 6}, {4, 1, 7, 8}, {5, 7, 2, 9}, {6, 8, 9, 3}};
// Octahedron diagonals (opposite midpoints) and the cycle of the other four around each.
constexpr int kDiagonal[3][2] = {{4, 9}, {5, 8}, {6, 7}};
constexpr int kEquator[3][4] = {{5, 7, 8, 6}, {4, 7, 9, 6}, {4, 5, 9, 8}};

struct OctTable {
  int tet[3][4][4];  // per diagonal, 4 positively oriented tets
  OctTable() {
    // Orient once on the reference tet; the subdivision is affine, so the orientation of every
    // child equals the parent's in any chart.
    Vec3Q node[10] = {{Rational(0), Rational(0), Rational(0)}, {Rational(2), Rational(0), Rational(0)},
                      {Rational(0), Rational(2), Rational(0)}, {Rational(0), Rational(0), Rational(2)}};
    for (int j = 0; j < 6; ++j) {
      for (int c = 0; c < 3; ++c)
        node[4 + j][c] = (node[kTetEdge[j][0]][c] + node[kTetEdge[j][1]][c]) / 2;
    }
    for (int d = 0; d < 3; ++d)
      for (int i = 0; i < 4; ++i) {
        int* t = tet[d][i];
        t[0] = kDiagonal[d][0];
        t[1] = kDiagonal[d][1];
        t[2] = kEquator[d][i];
        t[3] = kEquator[d][(i + 1) % 4];
        if (orient3d(node[t[0]], node[t[1]], node[t[2]], node[t[3]]) == Sign::Negative)
          std::swap(t[2], t[3]);
      }
  }
};

Rational midpoint(const Rational& a, const Rational& b) {
  Rational r = a + b;
  mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), 1);
  return r;
}

Result<ParamMesh> refine_once(const ParamMesh& pm, RefineStats& stats) {
  static const OctTable oct;
  const TetMesh& m = pm.mesh;
  const long long nv = m.n_vertices(), ne = m.n_edges(), nt = m.n_tets();
  if (nv + ne > INT_MAX || 8 * nt > INT_MAX || 4 * static_cast<long long>(m.n_faces()) > INT_MAX) {
    return make_error(ErrorCode::StageFailed, "refine: the refined mesh would exceed 2^31 - 1 "
                                              "vertices, faces or tets");
  }
  HexexFile f;
  f.source = pm.source;
  f.rational_tokens = pm.rational_tokens;
  f.positions = m.positions();
  f.positions.reserve(nv + ne);
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto& ev = m.edge_vertices(e);
    f.positions.push_back(0.5 * (m.position(ev[0]) + m.position(ev[1])));
  }
  const std::vector<Vec3d>& pos = f.positions;
  f.tets.reserve(8 * nt);
  f.params.reserve(32 * nt);
  std::array<int, 10> vid;
  std::array<Vec3Q, 10> par;
  for (int t = 0; t < m.n_tets(); ++t) {
    for (int i = 0; i < 4; ++i) {
      vid[i] = m.tet(t)[i];
      par[i] = pm.param(t, i);
    }
    for (int j = 0; j < 6; ++j) {
      vid[4 + j] = static_cast<int>(nv + m.tet_edge(t, j));
      for (int c = 0; c < 3; ++c)
        par[4 + j][c] = midpoint(par[kTetEdge[j][0]][c], par[kTetEdge[j][1]][c]);
    }
    auto positive_3d = [&](const int* c) {
      return orient3d(pos[vid[c[0]]], pos[vid[c[1]]], pos[vid[c[2]]], pos[vid[c[3]]]) ==
             Sign::Positive;
    };
    const Tet& tv = m.tet(t);
    const bool parent_positive =
        orient3d(pos[tv[0]], pos[tv[1]], pos[tv[2]], pos[tv[3]]) == Sign::Positive;
    // Shortest diagonal first (bounded shape degradation under repetition), but never one that
    // leaves a child non-positive in 3D when another does not.
    std::array<int, 3> order = {0, 1, 2};
    std::array<double, 3> len;
    for (int d = 0; d < 3; ++d) {
      const Vec3d v = pos[vid[kDiagonal[d][0]]] - pos[vid[kDiagonal[d][1]]];
      len[d] = dot(v, v);
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return len[a] < len[b]; });
    int diagonal = order[0];
    if (parent_positive) {
      bool found = false;
      for (int d : order) {
        bool ok = true;
        for (int i = 0; i < 4 && ok; ++i) ok = positive_3d(oct.tet[d][i]);
        if (ok) {
          diagonal = d;
          found = true;
          break;
        }
      }
      if (!found) stats.children_non_positive_3d += 1;
      for (const auto& c : kCorner) stats.children_non_positive_3d += !positive_3d(c);
    }
    // Each parent corner is used by exactly one child (its corner tet): move it there.
    auto emit = [&](const int* c) {
      f.tets.push_back({vid[c[0]], vid[c[1]], vid[c[2]], vid[c[3]]});
      for (int i = 0; i < 4; ++i) {
        if (c[i] < 4) {
          f.params.push_back(std::move(par[c[i]]));
        } else {
          f.params.push_back(par[c[i]]);
        }
      }
    };
    for (const auto& c : kCorner) emit(c);
    for (const auto& c : oct.tet[diagonal]) emit(c);
  }

  // Walls and features: faces -> 4 children, edges -> 2, vertices kept.
  auto mid = [&](int a, int b) { return static_cast<int>(nv + m.find_edge(a, b)); };
  auto face_children = [&](const std::array<int, 3>& v, auto&& out) {
    const int ab = mid(v[0], v[1]), bc = mid(v[1], v[2]), ca = mid(v[2], v[0]);
    out(std::array<int, 3>{v[0], ab, ca});
    out(std::array<int, 3>{ab, v[1], bc});
    out(std::array<int, 3>{ca, bc, v[2]});
    out(std::array<int, 3>{ab, bc, ca});
  };
  f.has_walls = pm.has_walls;
  for (int fc = 0; fc < m.n_faces(); ++fc) {
    if (!pm.wall_face[fc]) continue;
    const double dist = pm.wall_distance[fc];
    face_children(m.face_vertices(fc), [&](const std::array<int, 3>& c) { f.walls.push_back({c, dist}); });
  }
  f.wall_lines.assign(f.walls.size(), 0);
  f.has_features = pm.has_features;
  if (pm.has_features) {
    for (int v = 0; v < m.n_vertices(); ++v)
      if (pm.feature_vertex[v]) f.features.vertices.push_back(v);
    for (int e = 0; e < m.n_edges(); ++e) {
      if (!pm.feature_edge[e]) continue;
      const auto& ev = m.edge_vertices(e);
      const int me = static_cast<int>(nv + e);
      f.features.edges.push_back({ev[0], me});
      f.features.edges.push_back({me, ev[1]});
    }
    for (int fc = 0; fc < m.n_faces(); ++fc) {
      if (pm.feature_face[fc])
        face_children(m.face_vertices(fc),
                      [&](const std::array<int, 3>& c) { f.features.faces.push_back(c); });
    }
    f.feature_vertex_lines.assign(f.features.vertices.size(), 0);
    f.feature_edge_lines.assign(f.features.edges.size(), 0);
    f.feature_face_lines.assign(f.features.faces.size(), 0);
  }
  f.tet_lines.assign(f.tets.size(), 0);
  auto out = make_param_mesh(std::move(f));
  if (!out) {
    Error e = out.error();
    e.code = ErrorCode::StageFailed;
    e.message = "refine: " + e.message;
    return e;
  }
  return out;
}

}  // namespace

Result<ParamMesh> refine(const ParamMesh& pm, int levels, RefineStats* stats) {
  RefineStats local;
  RefineStats& s = stats ? *stats : local;
  s = RefineStats{};
  s.tets_in = pm.mesh.n_tets();
  s.levels = levels;
  if (levels < 0) return make_error(ErrorCode::Usage, "refine: levels must be >= 0");
  if (levels == 0) return pm;
  auto cur = refine_once(pm, s);
  for (int l = 1; l < levels && cur; ++l) cur = refine_once(*cur, s);
  return cur;
}

}  // namespace hexquant
