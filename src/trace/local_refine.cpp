// SPDX-License-Identifier: MIT
// refine_locally: the tracer's exact splits (RefineMesh) behind a small public entry.
#include <algorithm>
#include <set>

#include "trace/blocks.h"
#include "trace/refine_mesh.h"
#include "trace/trace.h"

namespace hexquant {
namespace {

// A leaf (alive) tet below input tet t that contains every vertex of `vs`, or -1.
template <std::size_t N>
int leaf_with(const trace::RefineMesh& rm, int t, const std::array<int, N>& vs,
              std::vector<int>& scratch) {
  scratch.clear();
  rm.leaves(t, scratch);
  for (int leaf : scratch) {
    bool all = true;
    for (int v : vs) all = all && rm.contains(leaf, v);
    if (all) return leaf;
  }
  return -1;
}

}  // namespace

Result<LocalRefinement> refine_locally(const ParamMesh& input, const ParamAnalysis& pa,
                                       const std::vector<std::array<int, 3>>& faces,
                                       const std::vector<std::array<int, 2>>& edges) {
  const TetMesh& m = input.mesh;
  trace::RefineMesh rm(input, pa);
  LocalRefinement out;
  std::vector<int> scratch;
  const Rational third(1, 3), half(1, 2);
  std::set<std::array<int, 3>> seen_faces;
  for (std::array<int, 3> f : faces) {
    std::sort(f.begin(), f.end());
    if (!seen_faces.insert(f).second) continue;
    const int id = m.find_face(f[0], f[1], f[2]);
    if (id < 0)
      return make_error(ErrorCode::StageFailed, "refine_locally: no face " + std::to_string(f[0]) +
                                                    " " + std::to_string(f[1]) + " " +
                                                    std::to_string(f[2]));
    const int t = leaf_with(rm, m.halfface_tet(2 * id), f, scratch);
    if (t < 0) continue;  // already split
    int opposite = 0;
    while (opposite < 4 && std::find(f.begin(), f.end(), rm.tet(t)[opposite]) != f.end())
      ++opposite;
    rm.split_face(t, opposite, {third, third, third});
    ++out.faces_split;
  }
  std::set<std::array<int, 2>> seen_edges;
  for (std::array<int, 2> e : edges) {
    if (e[0] > e[1]) std::swap(e[0], e[1]);
    if (!seen_edges.insert(e).second) continue;
    const int id = m.find_edge(e[0], e[1]);
    if (id < 0)
      return make_error(ErrorCode::StageFailed, "refine_locally: no edge " + std::to_string(e[0]) +
                                                    " " + std::to_string(e[1]));
    const int t = leaf_with(rm, m.edge_tets(id)[0], e, scratch);
    if (t < 0) continue;
    rm.split_edge(t, e[0], e[1], half);
    ++out.edges_split;
  }
  auto snap = trace::make_snapshot(rm, input);
  if (!snap) return snap.error();
  out.mesh = std::move(snap->pm);
  out.mesh.has_walls = false;
  std::fill(out.mesh.wall_face.begin(), out.mesh.wall_face.end(), 0);
  std::fill(out.mesh.wall_distance.begin(), out.mesh.wall_distance.end(), 0.0);
  out.input_tet.resize(snap->refine_tet.size());
  for (std::size_t t = 0; t < snap->refine_tet.size(); ++t)
    out.input_tet[t] = rm.origin(snap->refine_tet[t]);
  out.vertex_of_input.assign(m.n_vertices(), -1);
  for (std::size_t v = 0; v < snap->refine_vertex.size(); ++v)
    if (snap->refine_vertex[v] < m.n_vertices()) out.vertex_of_input[snap->refine_vertex[v]] = v;
  return out;
}

}  // namespace hexquant
