// SPDX-License-Identifier: MIT
// Exact verification that a map is an integer-grid map (hexex.md §1): integer translations,
// singular edges on integer grid lines, boundary faces on integer planes.
#include <string>

#include "extract/extract.h"

namespace hexquant {
namespace {

bool is_integer(const Rational& x) { return x.get_den() == 1; }

std::string vec_string(const Vec3Q& v) {
  return "(" + to_string(v[0]) + ", " + to_string(v[1]) + ", " + to_string(v[2]) + ")";
}

std::string face_string(const TetMesh& m, int f) {
  const auto& v = m.face_vertices(f);
  return "face " + std::to_string(f) + " (vertices " + std::to_string(v[0]) + " " +
         std::to_string(v[1]) + " " + std::to_string(v[2]) + ")";
}

std::string edge_string(const TetMesh& m, int e) {
  const auto& v = m.edge_vertices(e);
  return "edge " + std::to_string(e) + " (vertices " + std::to_string(v[0]) + " " +
         std::to_string(v[1]) + ")";
}

}  // namespace

IgmCheck check_integer_grid_map(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& m = pm.mesh;
  IgmCheck c;
  c.inverted_tets = pa.inverted_tets;
  c.degenerate_tets = pa.degenerate_tets;
  // The message names the first offending element; `offending` lists elements of that kind.
  int first_kind = -1;
  auto note = [&](int kind, int id, const std::string& why) {
    if (first_kind < 0) {
      first_kind = kind;
      c.first_problem = why;
    }
    if (kind == first_kind && c.offending.size() < 100) c.offending.push_back(id);
  };

  for (int f : pa.non_seamless_faces) {
    ++c.non_seamless_faces;
    note(0, f, face_string(m, f) + ": no rotation and translation maps the chart of one tet onto "
                                "the other (not seamless)");
  }
  for (int f = 0; f < m.n_faces(); ++f) {
    const auto it = pa.transitions.find(f);
    if (it == pa.transitions.end()) continue;
    const Vec3Q& t = it->second.translation;
    if (is_integer(t[0]) && is_integer(t[1]) && is_integer(t[2])) continue;
    ++c.non_integer_translations;
    note(1, f, face_string(m, f) + ": transition translation " + vec_string(t) +
                  " is not integral");
  }
  for (int e : pa.singular_edges) {
    const EdgeInfo& info = pa.edges[e];
    if (info.axis < 0) {
      ++c.unaligned_singular_edges;
      note(2, e, edge_string(m, e) + ": singular edge not parallel to a parameter axis");
      continue;
    }
    const int t = m.edge_tets(e)[0];
    const Vec3Q& a = pm.param_of(t, m.edge_vertices(e)[0]);
    bool on_grid = true;
    for (int j = 0; j < 3; ++j) on_grid = on_grid && (j == info.axis || is_integer(a[j]));
    if (!on_grid) {
      ++c.off_grid_singular_edges;
      note(3, e, edge_string(m, e) + ": singular edge along axis " +
                    std::string(1, static_cast<char>('u' + info.axis)) + " at " + vec_string(a) +
                    " (chart of tet " + std::to_string(t) + ") is not on an integer grid line");
    }
  }
  for (int f : pa.unaligned_boundary_faces) {
    ++c.unaligned_boundary_faces;
    note(4, f, face_string(m, f) + ": boundary face not in a constant-coordinate plane");
  }
  for (int f = 0; f < m.n_faces(); ++f) {
    const int axis = m.is_boundary_face(f) ? pa.boundary_face_axis[f] : -1;
    if (axis < 0) continue;
    const int t = m.halfface_tet(2 * f);
    const Rational& x = pm.param_of(t, m.face_vertices(f)[0])[axis];
    if (is_integer(x)) continue;
    ++c.off_grid_boundary_faces;
    note(5, f, face_string(m, f) + ": boundary face in the plane " +
                  std::string(1, static_cast<char>('u' + axis)) + " = " + to_string(x) +
                  ", not an integer plane");
  }
  return c;
}

}  // namespace hexquant
