// SPDX-License-Identifier: MIT
// Exact check of the invariants of a truly seamless map (sanitize.md §2, §5.10).
#include <algorithm>

#include "seamless/seamless.h"

namespace hexquant {
namespace {

// Number of coordinates in which all points agree.
int constant_coordinates(const Vec3Q* const* p, int n, int& which) {
  int constant = 0;
  which = -1;
  for (int c = 0; c < 3; ++c) {
    bool same = true;
    for (int k = 1; k < n && same; ++k) same = (*p[k])[c] == (*p[0])[c];
    if (same) {
      ++constant;
      which = c;
    }
  }
  return constant;
}

bool face_aligned_in(const ParamMesh& pm, int t, int f) {
  const auto& fv = pm.mesh.face_vertices(f);
  const Vec3Q* p[3] = {&pm.param_of(t, fv[0]), &pm.param_of(t, fv[1]), &pm.param_of(t, fv[2])};
  int which;
  return constant_coordinates(p, 3, which) == 1;
}

bool edge_aligned_everywhere(const ParamMesh& pm, int e) {
  const auto& ev = pm.mesh.edge_vertices(e);
  for (int t : pm.mesh.edge_tets(e)) {
    const Vec3Q* p[2] = {&pm.param_of(t, ev[0]), &pm.param_of(t, ev[1])};
    int which;
    if (constant_coordinates(p, 2, which) != 2) return false;
  }
  return true;
}

std::string clause(const char* tag, const std::vector<int>& ids, const char* what,
                   const char* element) {
  std::string s =
      std::string(tag) + " " + std::to_string(ids.size()) + " " + what + " (" + element + " ";
  const std::size_t shown = std::min<std::size_t>(ids.size(), 5);
  for (std::size_t i = 0; i < shown; ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > shown) s += ", ...";
  return s + ")";
}

}  // namespace

std::string SeamlessCheck::message() const {
  if (ok()) return "truly seamless";
  std::vector<std::string> parts;
  if (!non_seamless_faces.empty())
    parts.push_back(
        clause("(T)", non_seamless_faces, "interior faces without one Oct transition", "face"));
  if (!unaligned_faces.empty())
    parts.push_back(
        clause("(B)", unaligned_faces, "boundary/feature/wall faces not axis-aligned", "face"));
  if (!unaligned_singular_edges.empty())
    parts.push_back(clause("(S)", unaligned_singular_edges,
                           "singular edges not constant in exactly two coordinates", "edge"));
  if (!undecided_edges.empty())
    parts.push_back(
        clause("(S)", undecided_edges, "edges whose singularity cannot be decided", "edge"));
  if (!unaligned_feature_edges.empty())
    parts.push_back(clause("(E)", unaligned_feature_edges,
                           "feature edges not constant in exactly two coordinates", "edge"));
  if (!inverted_tets.empty()) parts.push_back(clause("(O)", inverted_tets, "flipped tets", "tet"));
  if (!degenerate_tets.empty())
    parts.push_back(clause("(O)", degenerate_tets, "degenerate tets", "tet"));
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : "; ") + p;
  return s;
}

SeamlessCheck check_truly_seamless(const ParamMesh& pm, const ParamAnalysis& pa, bool walls) {
  const TetMesh& m = pm.mesh;
  SeamlessCheck c;
  c.non_seamless_faces = pa.non_seamless_faces;
  for (int t = 0; t < m.n_tets(); ++t) {
    if (pa.param_sign[t] < 0) c.inverted_tets.push_back(t);
    if (pa.param_sign[t] == 0) c.degenerate_tets.push_back(t);
  }
  // (B): boundary faces from the analysis; feature (and wall) faces on both sides.
  std::vector<char> bad_face(m.n_faces(), 0);
  for (int f : pa.unaligned_boundary_faces) bad_face[f] = 1;
  const bool features = pm.has_features, wall_faces = walls && pm.has_walls;
  if (features || wall_faces) {
    for (int f = 0; f < m.n_faces(); ++f) {
      const bool aligned = (features && pm.feature_face[f]) || (wall_faces && pm.wall_face[f]);
      if (!aligned || bad_face[f]) continue;
      for (int s = 0; s < 2; ++s) {
        const int t = m.halfface_tet(2 * f + s);
        if (t >= 0 && !face_aligned_in(pm, t, f)) bad_face[f] = 1;
      }
    }
  }
  for (int f = 0; f < m.n_faces(); ++f)
    if (bad_face[f]) c.unaligned_faces.push_back(f);
  // (S): EdgeInfo::axis >= 0 means exactly one coordinate differs in every incident tet.
  c.unaligned_singular_edges = pa.unaligned_singular_edges;
  if (c.non_seamless_faces.empty() && c.inverted_tets.empty() && c.degenerate_tets.empty())
    c.undecided_edges = pa.undecided_edges;
  // (E)
  if (pm.has_features) {
    for (int e = 0; e < m.n_edges(); ++e) {
      if (pm.feature_edge[e] && !edge_aligned_everywhere(pm, e))
        c.unaligned_feature_edges.push_back(e);
    }
  }
  return c;
}

}  // namespace hexquant
