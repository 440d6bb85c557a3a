// SPDX-License-Identifier: MIT
// Motorcycle complex pictures (paper Fig. 13/15 style): arcs by kind, singular nodes, translucent
// patches; with a quantization, zero arcs and zero-area patches in orange and arc lengths.
#include <cmath>
#include <string>

#include "render/render.h"
#include "render/scene_util.h"

namespace hexquant {
using render_detail::mix;

namespace {

constexpr Rgb kBoundaryPatch{165, 165, 175};
constexpr Rgb kInteriorPatch{105, 145, 215};
constexpr Rgb kLabel{35, 35, 35};
constexpr Rgb kZeroLabel{190, 90, 0};

/// Tet-mesh vertices along the arc, from -> to.
std::vector<int> arc_vertices(const Arc& a, const TetMesh& m) {
  std::vector<int> v;
  v.reserve(a.halfedges.size() + 1);
  const int first = a.halfedges.front();
  v.push_back(m.edge_vertices(first >> 1)[first & 1]);
  for (int he : a.halfedges) v.push_back(m.edge_vertices(he >> 1)[1 - (he & 1)]);
  return v;
}

/// The point halfway along the polyline (by 3D length).
Vec3d midpoint(const std::vector<int>& v, const std::vector<Vec3d>& x) {
  auto dist = [&](int a, int b) {
    const Vec3d d = x[b] - x[a];
    return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  };
  double total = 0;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) total += dist(v[i], v[i + 1]);
  double run = 0;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const double d = dist(v[i], v[i + 1]);
    if (run + d >= total / 2 && d > 0) {
      const double t = (total / 2 - run) / d;
      return x[v[i]] + t * (x[v[i + 1]] - x[v[i]]);
    }
    run += d;
  }
  return x[v.front()];
}

/// A patch whose rectangle has a side of quantized length zero (Sec. 5.3: a zero patch).
bool zero_patch(const Patch& p, const std::vector<std::int64_t>& length) {
  if (p.sides.size() != 4) return false;
  for (int s = 0; s < 2; ++s) {
    std::int64_t sum = 0;
    for (HalfArcId h : p.sides[s].halfarcs) sum += length[h.arc().idx];
    if (sum == 0) return true;
  }
  return false;
}

enum ArcKind { kRegularArc, kBoundaryArc, kSingularArc, kZeroArc };

ArcKind arc_kind(const Arc& a, bool zero) {
  return zero ? kZeroArc : a.singular ? kSingularArc : a.boundary ? kBoundaryArc : kRegularArc;
}

void add_patches(Scene& s, const MotorcycleComplex& mc, const TetMesh& m,
                 const ComplexSceneOptions& o, ComplexSceneStats& st) {
  for (const Patch& p : mc.patches) {
    const bool zero = o.lengths && zero_patch(p, *o.lengths);
    st.zero_patches += zero;
    if (o.patches == PatchStyle::None && !zero) continue;
    SceneFace f;
    f.colour = zero ? Palette::kZero : (p.boundary ? kBoundaryPatch : kInteriorPatch);
    f.opacity = zero ? 0.55f : (p.boundary ? 0.12f : 0.2f);
    for (int h : p.halffaces) {
      const auto v = m.halfface_vertices(h);
      f.v = {v[0], v[1], v[2], -1};
      s.faces.push_back(f);
    }
  }
}

}  // namespace

Scene complex_scene(const MotorcycleComplex& mc, const ParamMesh& pm, const ComplexSceneOptions& o,
                    ComplexSceneStats* stats_out) {
  ComplexSceneStats st;
  Scene s;
  const TetMesh& m = pm.mesh;
  s.vertices = m.positions();
  st.arcs = mc.n_arcs();
  st.patches = mc.n_patches();
  add_patches(s, mc, m, o, st);

  // Arcs drawn by kind, the more important later (on top where they meet).
  static constexpr Rgb kColour[4] = {Palette::kRegular, Palette::kBoundary, Palette::kSingular,
                                     Palette::kZero};
  static constexpr float kWidth[4] = {2, 2, 3, 4.5f};
  for (int kind = kRegularArc; kind <= kZeroArc; ++kind) {
    for (int ai = 0; ai < mc.n_arcs(); ++ai) {
      const Arc& a = mc.arcs[ai];
      const bool zero = o.lengths && (*o.lengths)[ai] == 0;
      if (arc_kind(a, zero) != kind || a.halfedges.empty()) continue;
      s.lines.push_back({arc_vertices(a, m), kColour[kind], kWidth[kind]});
    }
  }
  for (const Arc& a : mc.arcs) {
    st.singular_arcs += a.singular;
    st.boundary_arcs += !a.singular && a.boundary;
  }
  st.regular_arcs = st.arcs - st.singular_arcs - st.boundary_arcs;
  for (const Node& n : mc.nodes) {
    if (!n.singular) continue;
    ++st.singular_nodes;
    s.dots.push_back({n.vertex, Palette::kNode, 4.5f});
  }
  if (o.lengths) {
    for (int ai = 0; ai < mc.n_arcs(); ++ai) {
      const Arc& a = mc.arcs[ai];
      if (a.halfedges.empty()) continue;
      const std::int64_t len = (*o.lengths)[ai];
      st.zero_arcs += len == 0;
      s.labels.push_back({midpoint(arc_vertices(a, m), s.vertices), std::to_string(len),
                          len == 0 ? kZeroLabel : kLabel});
    }
    st.labels = static_cast<int>(s.labels.size());
  }

  if (!o.title.empty()) s.caption.push_back(o.title);
  s.caption.push_back("motorcycle complex: " + std::to_string(mc.n_blocks()) + " blocks, " +
                      std::to_string(st.patches) + " patches, " + std::to_string(st.arcs) +
                      " arcs, " + std::to_string(mc.n_nodes()) + " nodes");
  auto entry = [&](Rgb c, const std::string& what, int n) {
    s.legend.push_back({c, what + " (" + std::to_string(n) + ")"});
  };
  entry(Palette::kSingular, "singular arcs", st.singular_arcs);
  entry(Palette::kBoundary, "boundary arcs", st.boundary_arcs);
  entry(Palette::kRegular, "regular arcs", st.regular_arcs);
  entry(Palette::kNode, "singular nodes", st.singular_nodes);
  if (o.patches == PatchStyle::Translucent) {
    entry(mix(kBoundaryPatch, {255, 255, 255}, 0.5), "boundary patches",
          static_cast<int>(std::count_if(mc.patches.begin(), mc.patches.end(),
                                         [](const Patch& p) { return p.boundary; })));
  }
  if (o.lengths) {
    entry(Palette::kZero, "zero arcs", st.zero_arcs);
    entry(mix(Palette::kZero, {255, 255, 255}, 0.4), "zero patches", st.zero_patches);
  }
  if (stats_out) *stats_out = st;
  return s;
}

}  // namespace hexquant
