// SPDX-License-Identifier: MIT
#include "igm/freedom.h"

#include <algorithm>

#include "core/predicates.h"

namespace hexquant::igm {
namespace {

bool same_expression(const LinearExpr& a, const LinearExpr& b) {
  if (a.constant != b.constant || a.terms.size() != b.terms.size()) return false;
  for (std::size_t i = 0; i < a.terms.size(); ++i)
    if (a.terms[i].var != b.terms[i].var || a.terms[i].coef != b.terms[i].coef) return false;
  return true;
}

}  // namespace

bool constrained_edge(const ParamMesh& pm, const ParamAnalysis& pa, int e) {
  const TetMesh& m = pm.mesh;
  if (m.is_boundary_edge(e)) return true;
  if (!pa.edges.empty() && pa.edges[e].singular) return true;
  if (pm.has_features) {
    if (pm.feature_edge[e]) return true;
    for (int f : m.edge_faces(e))
      if (pm.feature_face[f]) return true;
  }
  return false;
}

OverConstrained find_over_constrained(const ParamMesh& pm, const ParamAnalysis& pa,
                                      const IgmSystem& sys) {
  const TetMesh& m = pm.mesh;
  OverConstrained oc;
  std::vector<LinearExpr> corner(12);
  for (int t = 0; t < m.n_tets(); ++t) {
    bool all_constant = true;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) {
        corner[3 * i + k] = sys.elim.resolved(sys.region_var(sys.cut.region(t, i), k));
        all_constant = all_constant && corner[3 * i + k].is_constant();
      }
    bool flat = false;
    for (int k = 0; k < 3 && !flat; ++k)
      flat = same_expression(corner[k], corner[3 + k]) &&
             same_expression(corner[k], corner[6 + k]) && same_expression(corner[k], corner[9 + k]);
    if (flat) {
      oc.flat_tets.push_back(t);
    } else if (all_constant) {
      Vec3Q p[4];
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) p[i][k] = corner[3 * i + k].constant;
      if (sgn(det3(p[0], p[1], p[2], p[3])) <= 0) oc.forced_tets.push_back(t);
    }
  }
  // On a wall of the motorcycle complex a pinned edge or face is legitimate (the wall is an
  // iso-plane inside the volume, with tets on both sides); crossing a block interior it is not
  // (the block's image is a box whose face is that plane). Without walls every one counts.
  auto on_wall_edge = [&](int e) {
    if (!pm.has_walls) return false;
    for (int f : m.edge_faces(e))
      if (pm.wall_face[f]) return true;
    return false;
  };
  for (int e = 0; e < m.n_edges(); ++e) {
    if (constrained_edge(pm, pa, e) || on_wall_edge(e)) continue;
    const int t = m.edge_tets(e)[0];
    const int ia = m.local_vertex(t, m.edge_vertices(e)[0]);
    const int ib = m.local_vertex(t, m.edge_vertices(e)[1]);
    for (int k = 0; k < 3; ++k) {
      const int va = sys.region_var(sys.cut.region(t, ia), k);
      const int vb = sys.region_var(sys.cut.region(t, ib), k);
      if (!sys.elim.is_eliminated(va) || !sys.elim.is_eliminated(vb)) continue;
      if (same_expression(sys.elim.expression(va), sys.elim.expression(vb))) {
        oc.pinned_edges.push_back(e);
        break;
      }
    }
  }
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f) || (pm.has_features && pm.feature_face[f])) continue;
    if (pm.has_walls && pm.wall_face[f]) continue;
    const int t = m.halfface_tet(2 * f);
    const auto& fv = m.face_vertices(f);
    int local[3];
    for (int i = 0; i < 3; ++i) local[i] = m.local_vertex(t, fv[i]);
    for (int k = 0; k < 3; ++k) {
      int var[3];
      bool pinned = true;
      for (int i = 0; i < 3; ++i) {
        var[i] = sys.region_var(sys.cut.region(t, local[i]), k);
        pinned = pinned && sys.elim.is_eliminated(var[i]);
      }
      if (pinned && same_expression(sys.elim.expression(var[0]), sys.elim.expression(var[1])) &&
          same_expression(sys.elim.expression(var[0]), sys.elim.expression(var[2]))) {
        oc.pinned_faces.push_back(f);
        break;
      }
    }
  }
  return oc;
}

std::vector<int> edges_to_split(const ParamMesh& pm, const ParamAnalysis& pa,
                                const OverConstrained& oc) {
  const TetMesh& m = pm.mesh;
  std::vector<int> out = oc.pinned_edges;
  std::vector<char> pinned(m.n_edges(), 0);
  for (int e : oc.pinned_edges) pinned[e] = 1;
  auto cover = [&](int t) {
    int best = -1;
    double best_len = -1;
    for (int j = 0; j < 6; ++j) {
      const int e = m.tet_edge(t, j);
      if (pinned[e]) return;  // already freed
      if (constrained_edge(pm, pa, e)) continue;
      const auto& ev = m.edge_vertices(e);
      const Vec3d d = m.position(ev[1]) - m.position(ev[0]);
      const double len = dot(d, d);
      if (len > best_len) {
        best_len = len;
        best = e;
      }
    }
    if (best >= 0) out.push_back(best);
  };
  for (int t : oc.flat_tets) cover(t);
  for (int t : oc.forced_tets) cover(t);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void freedom_around(const ParamMesh& pm, const ParamAnalysis& pa, const std::vector<int>& tets,
                    std::vector<int>& faces, std::vector<int>& edges) {
  const TetMesh& m = pm.mesh;
  for (int t : tets) {
    bool any = false;
    for (int j = 0; j < 6; ++j) {
      const int e = m.tet_edge(t, j);
      if (constrained_edge(pm, pa, e)) continue;
      edges.push_back(e);
      any = true;
    }
    if (any) continue;
    std::vector<int> interior, boundary;
    for (int i = 0; i < 4; ++i) {
      const int f = m.tet_face(t, i);
      (m.is_boundary_face(f) ? boundary : interior).push_back(f);
    }
    const std::vector<int>& pick = interior.empty() ? boundary : interior;
    faces.insert(faces.end(), pick.begin(), pick.end());
  }
}

}  // namespace hexquant::igm
