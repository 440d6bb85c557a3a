// SPDX-License-Identifier: MIT
// Hex mesh pictures: boundary quads of the kept hexes, coloured by scaled Jacobian or block.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "extract/extract.h"
#include "render/render.h"
#include "render/scene_util.h"

namespace hexquant {
using render_detail::block_colour;
using render_detail::cut_name;
using render_detail::fixed;
using render_detail::mix;

namespace {

// The six faces in HexMesh corner order (kHexCorner); orientation is irrelevant here.
constexpr int kHexFace[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};

constexpr Rgb kGrey{200, 200, 205};

struct FaceRef {
  std::array<int, 4> key;  // sorted corner ids
  int hex, face;
  bool operator<(const FaceRef& o) const {
    return key != o.key ? key < o.key : (hex != o.hex ? hex < o.hex : face < o.face);
  }
};

std::vector<char> kept_hexes(const HexMesh& m, const CutPlane& cut) {
  std::vector<char> keep(static_cast<std::size_t>(m.n_hexes()), 1);
  if (cut.axis < 0 || m.n_hexes() == 0) return keep;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& h : m.hexes)
    for (int v : h)
      lo = std::min(lo, m.vertices[v][cut.axis]), hi = std::max(hi, m.vertices[v][cut.axis]);
  const double plane = lo + cut.fraction * (hi - lo);
  for (int h = 0; h < m.n_hexes(); ++h) {
    double c = 0;
    for (int v : m.hexes[h]) c += m.vertices[v][cut.axis];
    c /= 8;
    keep[h] = cut.remove_below ? c >= plane : c <= plane;
  }
  return keep;
}

Rgb hex_colour(const HexSceneOptions& o, double sj, int hex) {
  switch (o.colouring) {
    case HexColouring::ScaledJacobian:
      return sj < 0 ? Palette::kNegative : sj_colour(sj);
    case HexColouring::Block:
      return block_colour(hex < static_cast<int>(o.block.size()) ? o.block[hex] : 0);
    case HexColouring::None:
      break;
  }
  return kGrey;
}

void add_legend(Scene& s, const HexSceneOptions& o, const HexSceneStats& st) {
  if (o.colouring == HexColouring::ScaledJacobian) {
    ColourBar bar;
    bar.title = "scaled Jacobian";
    for (int i = 0; i <= 4; ++i) bar.stops.push_back({i / 4.0, sj_colour(i / 4.0)});
    std::vector<std::pair<double, std::string>> marks = {{1.0, "1"}, {0.0, "0"}};
    if (st.hexes > 0) {
      marks.push_back({st.mean_sj, "mean " + fixed(st.mean_sj, 3)});
      marks.push_back({std::max(0.0, st.min_sj), "min " + fixed(st.min_sj, 3)});
    }
    std::stable_sort(marks.begin(), marks.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    bar.marks = std::move(marks);
    s.colour_bar = std::move(bar);
    s.legend.push_back({Palette::kNegative, "SJ < 0: " + std::to_string(st.negative_hexes) +
                                                (st.negative_hexes == 1 ? " hex" : " hexes")});
  } else if (o.colouring == HexColouring::Block) {
    const std::set<int> blocks(o.block.begin(), o.block.end());
    s.legend.push_back({block_colour(0), std::to_string(blocks.size()) + " blocks"});
  }
}

}  // namespace

Rgb sj_colour(double sj) {
  static constexpr std::array<Rgb, 5> kStops = {Rgb{200, 30, 30}, Rgb{240, 125, 40},
                                                Rgb{245, 210, 70}, Rgb{130, 195, 100},
                                                Rgb{150, 190, 235}};
  const double t = std::clamp(sj, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  return mix(kStops[i], kStops[i + 1], t - i);
}

Scene hex_mesh_scene(const HexMesh& m, const HexSceneOptions& o, HexSceneStats* stats_out) {
  HexSceneStats st;
  st.hexes = m.n_hexes();
  const std::vector<char> keep = kept_hexes(m, o.cut);
  std::vector<double> sj(static_cast<std::size_t>(m.n_hexes()));
  double sum = 0;
  st.min_sj = std::numeric_limits<double>::infinity();
  for (int h = 0; h < m.n_hexes(); ++h) {
    // Quality numbers are the whole mesh's, also when a cut hides part of it.
    sj[h] = scaled_jacobian(hex_corners(m, h));
    st.kept_hexes += keep[h];
    sum += sj[h];
    st.min_sj = std::min(st.min_sj, sj[h]);
    st.negative_hexes += sj[h] < 0;
  }
  if (st.hexes == 0) st.min_sj = 0;
  st.mean_sj = st.hexes > 0 ? sum / st.hexes : 0;

  // Faces of exactly one kept hex; `total` tells cut faces (shared with a removed hex) apart.
  std::vector<FaceRef> refs;
  refs.reserve(6 * static_cast<std::size_t>(m.n_hexes()));
  for (int h = 0; h < m.n_hexes(); ++h) {
    for (int f = 0; f < 6; ++f) {
      FaceRef r{{}, h, f};
      for (int k = 0; k < 4; ++k) r.key[k] = m.hexes[h][kHexFace[f][k]];
      std::sort(r.key.begin(), r.key.end());
      refs.push_back(r);
    }
  }
  std::sort(refs.begin(), refs.end());
  Scene s;
  s.vertices = m.vertices;
  for (std::size_t i = 0; i < refs.size();) {
    std::size_t j = i;
    int kept = 0, first_kept = -1;
    for (; j < refs.size() && refs[j].key == refs[i].key; ++j)
      if (keep[refs[j].hex]) kept++, first_kept = first_kept < 0 ? static_cast<int>(j) : first_kept;
    if (kept == 1) {
      const FaceRef& r = refs[first_kept];
      SceneFace face;
      face.n = 4;
      for (int k = 0; k < 4; ++k) face.v[k] = m.hexes[r.hex][kHexFace[r.face][k]];
      face.colour = hex_colour(o, sj[r.hex], r.hex);
      face.outline = true;
      s.faces.push_back(face);
      st.cut_faces += (j - i) >= 2;
    }
    i = j;
  }
  st.faces = static_cast<int>(s.faces.size());

  if (!o.title.empty()) s.caption.push_back(o.title);
  s.caption.push_back(std::to_string(st.hexes) + " hexes, " + std::to_string(m.n_vertices()) +
                      " vertices; scaled Jacobian min " + fixed(st.min_sj, 3) + ", mean " +
                      fixed(st.mean_sj, 3) + ", " + std::to_string(st.negative_hexes) + " < 0");
  if (o.cut.axis >= 0)
    s.caption.push_back("cut " + cut_name(o.cut) + ": " + std::to_string(st.kept_hexes) +
                        " hexes kept, " + std::to_string(st.cut_faces) + " interior quads shown");
  add_legend(s, o, st);
  if (stats_out) *stats_out = st;
  return s;
}

}  // namespace hexquant
