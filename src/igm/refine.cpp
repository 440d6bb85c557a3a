// SPDX-License-Identifier: MIT
#include "igm/refine.h"

#include <algorithm>
#include <cstdint>
#include <deque>
#include <unordered_set>

#include "trace/trace.h"

namespace hexquant::igm {
namespace {

// The old path's tets e_0 .. e_m (e_0 = tet_from, e_m = tet_to).
std::vector<int> path_tets(const TetMesh& m, const PathConstraint& pc) {
  std::vector<int> e{pc.tet_from};
  for (int h : pc.halffaces) e.push_back(m.halfface_tet(h ^ 1));
  return e;
}

// A tet path in the refined mesh from a child of e_0 containing v_from to a child of e_m
// containing v_to that visits the children of e_0, ..., e_m in order (faces between children of
// one old tet are new and carry the identity; faces between children of e_i and e_i+1 lie in
// their old common face and carry its transition), found by breadth-first search.
Result<PathConstraint> carry_over(const TetMesh& old_mesh, const PathConstraint& pc,
                                  const LocalRefinement& lr,
                                  const std::vector<std::vector<int>>& children) {
  const TetMesh& m = lr.mesh.mesh;
  const std::vector<int> e = path_tets(old_mesh, pc);
  const int last = static_cast<int>(e.size()) - 1;
  const int vf = lr.vertex_of_input[pc.vertex_from], vt = lr.vertex_of_input[pc.vertex_to];
  struct State {
    int tet, index, parent, via;  // via: halfface of the parent's tet crossed to get here
  };
  std::vector<State> states;
  std::deque<int> queue;
  std::unordered_set<std::uint64_t> visited;
  auto seen = [&](int t, int i) {
    return !visited.insert((static_cast<std::uint64_t>(t) << 32) | static_cast<std::uint32_t>(i))
                .second;
  };
  for (int c : children[e[0]]) {
    if (m.local_vertex(c, vf) < 0 || seen(c, 0)) continue;
    states.push_back({c, 0, -1, -1});
    queue.push_back(static_cast<int>(states.size()) - 1);
  }
  while (!queue.empty()) {
    const int si = queue.front();
    queue.pop_front();
    const State s = states[si];
    if (s.index == last && m.local_vertex(s.tet, vt) >= 0) {
      PathConstraint out = pc;
      out.vertex_from = vf;
      out.vertex_to = vt;
      out.tet_to = s.tet;
      out.halffaces.clear();
      int k = si;
      while (states[k].parent >= 0) {
        out.halffaces.push_back(states[k].via);
        k = states[k].parent;
      }
      out.tet_from = states[k].tet;
      std::reverse(out.halffaces.begin(), out.halffaces.end());
      return out;
    }
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(s.tet, i);
      const int nb = m.halfface_tet(h ^ 1);
      if (nb < 0) continue;
      int next = -1;
      if (lr.input_tet[nb] == e[s.index]) {
        next = s.index;
      } else if (s.index < last && lr.input_tet[nb] == e[s.index + 1]) {
        next = s.index + 1;
      }
      if (next < 0 || seen(nb, next)) continue;
      states.push_back({nb, next, si, h});
      queue.push_back(static_cast<int>(states.size()) - 1);
    }
  }
  return make_error(ErrorCode::StageFailed,
                    "igm: a path constraint could not be carried over to the refined mesh");
}

}  // namespace

Result<RefinedInput> refine_input(const ParamMesh& pm, const ParamAnalysis& pa,
                                  const PathConstraintSet& constraints,
                                  const std::vector<int>& faces, const std::vector<int>& edges) {
  const TetMesh& m = pm.mesh;
  std::vector<std::array<int, 3>> fv;
  for (int f : faces) fv.push_back(m.face_vertices(f));
  std::vector<std::array<int, 2>> ev;
  for (int e : edges) ev.push_back(m.edge_vertices(e));
  auto lr = refine_locally(pm, pa, fv, ev);
  if (!lr) return lr.error();
  std::vector<std::vector<int>> children(m.n_tets());
  for (int t = 0; t < lr->mesh.mesh.n_tets(); ++t) children[lr->input_tet[t]].push_back(t);

  RefinedInput out;
  out.faces_split = lr->faces_split;
  out.edges_split = lr->edges_split;
  out.constraints = constraints;
  out.constraints.constraints.clear();
  for (const PathConstraint& pc : constraints.constraints) {
    auto c = carry_over(m, pc, *lr, children);
    if (!c) return c.error();
    out.constraints.constraints.push_back(std::move(c).value());
  }
  out.constraints.root_vertex = lr->vertex_of_input[constraints.root_vertex];
  out.constraints.root_tet = -1;
  for (int c : children[constraints.root_tet])
    if (lr->mesh.mesh.local_vertex(c, out.constraints.root_vertex) >= 0)
      out.constraints.root_tet = c;
  if (out.constraints.root_tet < 0)
    return make_error(ErrorCode::StageFailed, "igm: the root pin is lost in the refined mesh");
  out.pm = std::move(lr->mesh);
  out.pa = analyze(out.pm);
  return out;
}

}  // namespace hexquant::igm
