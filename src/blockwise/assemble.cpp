// SPDX-License-Identifier: MIT
// The output ParamMesh of the overlay, with walls and features carried over from the input.
#include <algorithm>
#include <map>
#include <string>

#include "blockwise/overlay.h"

namespace hexquant::blockwise {
namespace {

/// Patches around every input vertex (from the half-faces on patches).
std::vector<std::vector<int>> vertex_patches(const ParamMesh& pm, const MotorcycleComplex& mc) {
  const TetMesh& m = pm.mesh;
  std::vector<std::vector<int>> out(m.n_vertices());
  for (int f = 0; f < m.n_faces(); ++f) {
    HalfPatchId hp = mc.halfface_halfpatch[2 * f];
    if (!hp.is_valid()) hp = mc.halfface_halfpatch[2 * f + 1];
    if (!hp.is_valid()) continue;
    for (int v : m.face_vertices(f)) {
      auto& list = out[v];
      if (std::find(list.begin(), list.end(), hp.patch().idx) == list.end())
        list.push_back(hp.patch().idx);
    }
  }
  return out;
}

}  // namespace

Result<ParamMesh> assemble_map(const ParamMesh& pm, const MotorcycleComplex& mc, OverlayMesh&& ov) {
  const TetMesh& m = pm.mesh;
  const int nv = m.n_vertices();
  const auto around = vertex_patches(pm, mc);
  auto patches_of = [&](int v) -> std::vector<int> {
    if (v < nv) return around[v];
    if (ov.vertex_patch[v] >= 0) return {ov.vertex_patch[v]};
    return {};
  };
  HexexFile f;
  f.source = pm.source.empty() ? std::string("<blockwise>") : pm.source + " (blockwise)";
  f.rational_tokens = true;
  f.has_walls = true;
  f.has_features = pm.has_features;
  std::map<std::array<int, 3>, bool> walls;  // sorted face -> feature
  for (std::size_t t = 0; t < ov.tets.size(); ++t) {
    const auto& tv = ov.tets[t];
    for (int i = 0; i < 4; ++i) {
      std::array<int, 3> fv{tv[kTetFace[i][0]], tv[kTetFace[i][1]], tv[kTetFace[i][2]]};
      std::array<int, 3> key = fv;
      std::sort(key.begin(), key.end());
      if (walls.count(key)) continue;
      std::vector<int> common = patches_of(fv[0]);
      for (int k = 1; k < 3 && !common.empty(); ++k) {
        const std::vector<int> pk = patches_of(fv[k]);
        std::erase_if(common,
                      [&](int p) { return std::find(pk.begin(), pk.end(), p) == pk.end(); });
      }
      if (common.empty()) continue;
      // The input face of the origin tet on that patch decides the feature mark.
      bool feature = false;
      const int origin = ov.origin[t];
      for (int j = 0; j < 4; ++j) {
        const int h = m.tet_halfface(origin, j);
        const HalfPatchId hp = mc.halfface_halfpatch[h];
        if (hp.is_valid() && hp.patch().idx == common.front())
          feature = pm.has_features && pm.feature_face[h >> 1];
      }
      walls.emplace(key, feature);
      f.walls.push_back({fv, 0.0});
      if (feature) f.features.faces.push_back(fv);
    }
  }
  if (pm.has_features) {
    for (int v = 0; v < nv; ++v)
      if (pm.feature_vertex[v]) f.features.vertices.push_back(v);
    for (int e = 0; e < m.n_edges(); ++e)
      if (pm.feature_edge[e]) f.features.edges.push_back(m.edge_vertices(e));
  }
  f.positions = std::move(ov.positions);
  f.tets = std::move(ov.tets);
  f.params = std::move(ov.chart);
  return make_param_mesh(std::move(f));
}

}  // namespace hexquant::blockwise
