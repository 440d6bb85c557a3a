// SPDX-License-Identifier: MIT
// Parametrized tet mesh pictures: the singular graph inside a translucent boundary, or the
// integer grid of the map on an opaque boundary (the integer-grid-map view).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "render/render.h"
#include "render/scene_util.h"

namespace hexquant {
using render_detail::cut_name;
using render_detail::fixed;

namespace {

constexpr Rgb kSurface{222, 222, 226};
constexpr Rgb kShell{150, 150, 165};
constexpr Rgb kOther{150, 50, 200};

Rgb singular_colour(bool boundary, int quarter_turns) {
  if (!boundary)
    return quarter_turns == 3 ? Rgb{40, 90, 230} : quarter_turns == 5 ? Rgb{220, 35, 35} : kOther;
  return quarter_turns == 1 ? Rgb{60, 60, 60} : quarter_turns == 3 ? Rgb{240, 150, 30} : kOther;
}

std::string kind_name(bool boundary, int quarter_turns) {
  if (boundary)
    return quarter_turns == 1   ? "convex boundary edges"
           : quarter_turns == 3 ? "concave boundary edges"
                                : "boundary valence " + std::to_string(quarter_turns);
  return "interior valence " + std::to_string(quarter_turns);
}

std::vector<char> kept_tets(const TetMesh& m, const CutPlane& cut) {
  std::vector<char> keep(static_cast<std::size_t>(m.n_tets()), 1);
  if (cut.axis < 0 || m.n_tets() == 0) return keep;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Tet& t : m.tets())
    for (int v : t)
      lo = std::min(lo, m.position(v)[cut.axis]), hi = std::max(hi, m.position(v)[cut.axis]);
  const double plane = lo + cut.fraction * (hi - lo);
  for (int t = 0; t < m.n_tets(); ++t) {
    double c = 0;
    for (int v : m.tet(t)) c += m.position(v)[cut.axis];
    c /= 4;
    keep[t] = cut.remove_below ? c >= plane : c <= plane;
  }
  return keep;
}

/// The face of tet t seen from t, with the parameters of its corners in t's chart.
SceneFace tet_face(Scene& s, const ParamMesh& pm, int h, const TetSceneOptions& o, bool inverted) {
  const TetMesh& m = pm.mesh;
  const int t = m.halfface_tet(h);
  const auto v = m.halfface_vertices(h);
  SceneFace f;
  f.v = {v[0], v[1], v[2], -1};
  if (o.grid) {
    f.colour = inverted ? Palette::kNegative : kSurface;
    std::array<Vec3d, 3> uvw;
    for (int k = 0; k < 3; ++k) uvw[k] = o.grid_scale * pm.param_d(t, m.local_vertex(t, v[k]));
    f.grid = static_cast<int>(s.grid.size());
    s.grid.push_back(uvw);
  } else {
    f.colour = inverted ? Palette::kNegative : kShell;
    f.opacity = inverted ? 0.7f : 0.15f;
  }
  return f;
}

void add_singular_graph(Scene& s, const ParamMesh& pm, const ParamAnalysis& pa,
                        const std::vector<char>& keep, TetSceneStats& st) {
  const TetMesh& m = pm.mesh;
  std::map<std::pair<bool, int>, int> counts;
  // Boundary creases first, interior singular edges on top.
  for (int pass = 0; pass < 2; ++pass) {
    for (int e : pa.singular_edges) {
      const EdgeInfo& info = pa.edges[e];
      if (info.boundary != (pass == 0)) continue;
      const auto tets = m.edge_tets(e);
      if (std::none_of(tets.begin(), tets.end(), [&](int t) { return keep[t] != 0; })) continue;
      const auto& ev = m.edge_vertices(e);
      s.lines.push_back({{ev[0], ev[1]},
                         singular_colour(info.boundary, info.quarter_turns),
                         info.boundary ? 2.0f : 3.5f});
      counts[{info.boundary, info.quarter_turns}]++;
      ++st.singular_edges;
    }
  }
  for (const auto& [kind, n] : counts) {
    st.singular_by_kind.push_back({kind.first ? 1 : 0, kind.second, n});
    s.legend.push_back({singular_colour(kind.first, kind.second),
                        kind_name(kind.first, kind.second) + " (" + std::to_string(n) + ")"});
  }
  for (int v : pa.singular_nodes) {
    const auto tets = m.vertex_tets(v);
    if (std::any_of(tets.begin(), tets.end(), [&](int t) { return keep[t] != 0; }))
      s.dots.push_back({v, Palette::kNode, 3.5f});
  }
}

}  // namespace

Scene tet_scene(const ParamMesh& pm, const ParamAnalysis& pa, const TetSceneOptions& o,
                TetSceneStats* stats_out) {
  TetSceneStats st;
  Scene s;
  const TetMesh& m = pm.mesh;
  s.vertices = m.positions();
  st.tets = m.n_tets();
  const std::vector<char> keep = kept_tets(m, o.cut);
  auto inverted = [&](int t) { return pa.param_sign[t] <= 0; };
  for (int t = 0; t < m.n_tets(); ++t) {
    st.kept_tets += keep[t];
    st.inverted_tets += inverted(t);
  }
  // Faces with exactly one kept tet, seen from that tet; inverted tets also show their inner
  // faces in the translucent view.
  for (int f = 0; f < m.n_faces(); ++f) {
    const int t0 = m.halfface_tet(2 * f), t1 = m.halfface_tet(2 * f + 1);
    const bool k0 = keep[t0] != 0, k1 = t1 >= 0 && keep[t1] != 0;
    if (k0 != k1) {
      const int h = k0 ? 2 * f : 2 * f + 1;
      s.faces.push_back(tet_face(s, pm, h, o, inverted(m.halfface_tet(h))));
    } else if (k0 && !o.grid && (inverted(t0) || inverted(t1))) {
      s.faces.push_back(tet_face(s, pm, 2 * f, o, true));
    }
  }
  for (const SceneFace& f : s.faces) st.grid_faces += f.grid >= 0;
  st.faces = static_cast<int>(s.faces.size());
  add_singular_graph(s, pm, pa, keep, st);

  if (!o.title.empty()) s.caption.push_back(o.title);
  s.caption.push_back(std::to_string(st.tets) + " tets, " + std::to_string(m.n_vertices()) +
                      " vertices; " + std::to_string(st.singular_edges) + " singular edges, " +
                      std::to_string(pa.singular_nodes.size()) + " singular nodes, " +
                      std::to_string(st.inverted_tets) + " inverted tets");
  if (o.grid) s.caption.push_back("integer grid of " + fixed(o.grid_scale, 4) + " * (u, v, w)");
  if (o.cut.axis >= 0)
    s.caption.push_back("cut " + cut_name(o.cut) + ": " + std::to_string(st.kept_tets) +
                        " tets kept");
  s.legend.push_back(
      {Palette::kNegative, "inverted tets (" + std::to_string(st.inverted_tets) + ")"});
  if (stats_out) *stats_out = st;
  return s;
}

}  // namespace hexquant
