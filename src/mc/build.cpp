// SPDX-License-Identifier: MIT
// build_motorcycle_complex: the stages in order, and helpers shared by the build_*.cpp files.
#include <algorithm>

#include "mc/build_detail.h"

namespace hexquant {
namespace mc_detail {

int halfedge_from(const TetMesh& m, int e, int from) {
  return 2 * e + (m.edge_vertices(e)[0] == from ? 0 : 1);
}
int halfedge_tail(const TetMesh& m, int he) {
  return m.edge_vertices(he >> 1)[he & 1];
}
int halfedge_head(const TetMesh& m, int he) {
  return m.edge_vertices(he >> 1)[1 - (he & 1)];
}

const Vec3Q& block_param_of(const MotorcycleComplex& mc, const TetMesh& m, int t, int v) {
  return mc.block_param(t, m.local_vertex(t, v));
}

Dir difference_dir(const Vec3Q& a, const Vec3Q& b) {
  Dir d = kNoDir;
  for (int k = 0; k < 3; ++k) {
    const int s = cmp(b[k], a[k]);
    if (s == 0) continue;
    if (d != kNoDir) return kNoDir;
    d = make_dir(k, s);
  }
  return d;
}

std::vector<Wedge> edge_wedges(const TetMesh& m, const std::vector<char>& bb, int e) {
  const auto tets = m.edge_tets(e);
  const auto faces = m.edge_faces(e);
  const int n = static_cast<int>(tets.size());
  std::vector<Wedge> out;
  if (m.is_boundary_edge(e)) {
    // faces[k] lies before tets[k]; faces[0] and faces[n] are boundary faces.
    int k0 = 0;
    for (int k = 1; k <= n; ++k) {
      if (!bb[faces[k]]) continue;
      out.push_back({k0, k - 1, halfface_facing(m, faces[k0], tets[k0]),
                     halfface_facing(m, faces[k], tets[k - 1])});
      k0 = k;
    }
    return out;
  }
  int s0 = -1;
  for (int k = 0; k < n && s0 < 0; ++k)
    if (bb[faces[k]]) s0 = k;
  if (s0 < 0) return out;
  int k0 = s0;
  for (int j = 1; j <= n; ++j) {
    const int k = (s0 + j) % n;
    if (!bb[faces[k]]) continue;
    const int last = (k + n - 1) % n;
    out.push_back({k0, last, halfface_facing(m, faces[k0], tets[k0]),
                   halfface_facing(m, faces[k], tets[last])});
    k0 = k;
  }
  return out;
}

std::string vertex_list(const TetMesh& m, int f) {
  const auto& v = m.face_vertices(f);
  return std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]);
}

}  // namespace mc_detail

Result<MotorcycleComplex> build_motorcycle_complex(const ParamMesh& pm, const ParamAnalysis& pa,
                                                   const McOptions& options) {
  const TetMesh& m = pm.mesh;
  if (!pa.seamless()) {
    return make_error(ErrorCode::InvalidInput,
                      "mc: the map is not exactly seamless (" +
                          std::to_string(pa.non_seamless_faces.size()) +
                          " faces without an octahedral transition, first face " +
                          std::to_string(pa.non_seamless_faces[0]) + ")",
                      {pa.non_seamless_faces[0]});
  }
  for (int t = 0; t < m.n_tets(); ++t) {
    if (pa.param_sign[t] <= 0) {
      return make_error(ErrorCode::InvalidInput,
                        "mc: tet " + std::to_string(t) + " is " +
                            (pa.param_sign[t] < 0 ? "inverted" : "degenerate") +
                            " in the parametrization",
                        {t});
    }
  }
  if (static_cast<int>(pa.edges.size()) != m.n_edges()) {
    return make_error(ErrorCode::StageFailed, "mc: the analysis has no singularity information");
  }
  if (!pa.unaligned_singular_edges.empty()) {
    const int e = pa.unaligned_singular_edges[0];
    return make_error(ErrorCode::InvalidInput,
                      "mc: singular edge " + std::to_string(e) + " is not axis-aligned", {e});
  }

  MotorcycleComplex mc;
  mc_detail::BuildContext c{pm, pa, options, mc, {}, {}, {}, {}, {}};
  const Logger& log = options.logger;
  Stopwatch sw;
  auto stage = [&](const char* name) {
    mc.timings.emplace_back(name, sw.seconds());
    log.verbose(std::string("mc: ") + name + " " + std::to_string(sw.seconds()) + " s");
    sw.reset();
  };
  if (auto r = mc_detail::build_blocks(c); !r) return r.error();
  stage("blocks");
  if (auto r = mc_detail::build_arcs(c); !r) return r.error();
  stage("arcs");
  if (auto r = mc_detail::build_patches(c); !r) return r.error();
  stage("patches");
  mc_detail::build_incidences(c);
  stage("incidences");
  mc_detail::build_critical(c);
  stage("critical");
  log.info("mc: " + std::to_string(mc.n_blocks()) + " blocks, " + std::to_string(mc.n_patches()) +
           " patches, " + std::to_string(mc.n_arcs()) + " arcs, " + std::to_string(mc.n_nodes()) +
           " nodes");
  return mc;
}

}  // namespace hexquant
