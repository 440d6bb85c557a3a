// SPDX-License-Identifier: MIT
// Patches (mc.md §5.5): connected sets of block-boundary faces across non-arc edges, consistently
// oriented; their boundary halfedges chained into halfarc loops and grouped into direction runs.
#include <algorithm>

#include "mc/build_detail.h"

namespace hexquant::mc_detail {
namespace {

struct PatchFace {
  int h;                   // half-face of halfpatch 0
  std::array<int, 3> v;    // its vertices, oriented out of its tet
  std::array<int, 3> e;    // edge (v[k], v[k+1])
  std::array<int, 3> nbr;  // index of the patch face across edge k, -1 on arc edges
};

// The other block-boundary face at a non-arc edge (there is exactly one).
int other_bb_face(const TetMesh& m, const std::vector<char>& bb, int e, int f) {
  for (int g : m.edge_faces(e))
    if (g != f && bb[g]) return g;
  return -1;
}

bool has_directed_edge(const std::array<int, 3>& v, int x, int y) {
  for (int k = 0; k < 3; ++k)
    if (v[k] == x && v[(k + 1) % 3] == y) return true;
  return false;
}

}  // namespace

Result<bool> build_patches(BuildContext& c) {
  const TetMesh& m = c.mesh();
  const ParamMesh& pm = c.pm;
  const ParamAnalysis& pa = c.pa;
  MotorcycleComplex& mc = c.mc;
  const int nf = m.n_faces();
  const bool features = c.options.features && pm.has_features;

  mc.halfface_halfpatch.assign(2 * static_cast<std::size_t>(nf), HalfPatchId());
  std::vector<int> face_index(nf, -1);  // index of the face in its patch's face list
  std::vector<PatchFace> faces;
  std::vector<char> boundary_used;
  std::vector<int> he_index;  // 3 * face + k -> running index, for visited flags

  for (int seed = 0; seed < nf; ++seed) {
    if (!c.bb[seed] || mc.halfface_halfpatch[2 * seed].is_valid()) continue;
    const PatchId p(mc.n_patches());
    mc.patches.emplace_back();
    Patch& patch = mc.patches.back();
    faces.clear();

    // Flood with orientation: across edge x -> y of a half-face, the neighbour on the same side
    // traverses y -> x.
    auto add = [&](int h) {
      const int f = h >> 1;
      face_index[f] = static_cast<int>(faces.size());
      mc.halfface_halfpatch[h] = HalfPatchId(p, 0);
      mc.halfface_halfpatch[h ^ 1] = HalfPatchId(p, 1);
      PatchFace pf;
      pf.h = h;
      pf.v = m.halfface_vertices(h);
      for (int k = 0; k < 3; ++k) pf.e[k] = m.find_edge(pf.v[k], pf.v[(k + 1) % 3]);
      pf.nbr = {-1, -1, -1};
      faces.push_back(pf);
    };
    add(2 * seed);
    for (std::size_t i = 0; i < faces.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const int e = faces[i].e[k];
        if (c.arc_edge[e]) continue;
        const int f = faces[i].h >> 1;
        const int g = other_bb_face(m, c.bb, e, f);
        const int x = faces[i].v[k], y = faces[i].v[(k + 1) % 3];
        const int hg = has_directed_edge(m.halfface_vertices(2 * g), y, x) ? 2 * g : 2 * g + 1;
        if (face_index[g] < 0) {
          add(hg);
        } else if (mc.halfface_halfpatch[hg] != HalfPatchId(p, 0)) {
          return make_error(ErrorCode::InvalidInput,
                            "mc: patch " + std::to_string(p.idx) + " (face " +
                                std::to_string(seed) + ") is not orientable (face " +
                                std::to_string(g) + " is reached with both orientations)",
                            {g});
        }
        faces[i].nbr[k] = face_index[g];
      }
    }

    // Blocks, sides, transition, flags.
    const int h0 = faces[0].h;
    const int t0 = m.halfface_tet(h0), t1 = m.halfface_tet(h0 ^ 1);
    if (t0 < 0) {
      return make_error(ErrorCode::InvalidInput,
                        "mc: patch " + std::to_string(p.idx) + " (face " + std::to_string(seed) +
                            ") mixes boundary and interior faces",
                        {seed});
    }
    patch.blocks[0] = mc.tet_block[t0];
    patch.side[0] = c.hf_normal[h0];
    patch.boundary = t1 < 0;
    if (t1 >= 0) {
      patch.blocks[1] = mc.tet_block[t1];
      patch.side[1] = c.hf_normal[h0 ^ 1];
      patch.transition =
          mc.tet_transition[t0].inverse().then(pa.transition(h0)).then(mc.tet_transition[t1]);
    }
    patch.feature = features;
    patch.halffaces.reserve(faces.size());
    for (const PatchFace& pf : faces) {
      const int ta = m.halfface_tet(pf.h), tb = m.halfface_tet(pf.h ^ 1);
      if (ta < 0 || mc.tet_block[ta] != patch.blocks[0] || (tb < 0) != patch.boundary ||
          (tb >= 0 && mc.tet_block[tb] != patch.blocks[1])) {
        return make_error(ErrorCode::InvalidInput,
                          "mc: patch " + std::to_string(p.idx) + " (face " + std::to_string(seed) +
                              ") does not separate one pair of blocks (face " +
                              std::to_string(pf.h >> 1) + ")",
                          {pf.h >> 1});
      }
      patch.halffaces.push_back(pf.h);
      patch.feature = patch.feature && pm.feature_face[pf.h >> 1];
    }

    // Bounding box in the chart of blocks[0].
    bool first = true;
    for (const PatchFace& pf : faces) {
      const int t = m.halfface_tet(pf.h);
      for (int v : pf.v) {
        const Vec3Q& x = block_param_of(mc, m, t, v);
        if (first) {
          patch.lo = patch.hi = x;
          first = false;
        }
        for (int k = 0; k < 3; ++k) {
          if (x[k] < patch.lo[k]) patch.lo[k] = x[k];
          if (x[k] > patch.hi[k]) patch.hi[k] = x[k];
        }
      }
    }

    // Boundary loops: chain the boundary halfedges (on arc edges) by turning around each vertex
    // inside the patch, then keep one halfarc per arc traversed.
    const int n = static_cast<int>(faces.size());
    boundary_used.assign(3 * static_cast<std::size_t>(n), 0);
    auto next_boundary = [&](int i, int k) {
      const int y = faces[i].v[(k + 1) % 3];
      int kk = (k + 1) % 3;  // edge leaving y in face i
      for (int guard = 0; guard <= n; ++guard) {
        const int j = faces[i].nbr[kk];
        if (j < 0) return 3 * i + kk;
        int ky = 0;
        while (faces[j].v[ky] != y) ++ky;
        i = j;
        kk = ky;
      }
      return -1;
    };
    auto halfarc_at = [&](int i, int k, bool& starts) {
      const int e = faces[i].e[k];
      const ArcId a = mc.edge_arc[e];
      const Arc& arc = mc.arcs[a.idx];
      const int he = halfedge_from(m, e, faces[i].v[k]);
      const int pos = c.edge_pos[e];
      const int side = arc.halfedges[pos] == he ? 0 : 1;
      starts = side == 0 ? pos == 0 : pos + 1 == static_cast<int>(arc.halfedges.size());
      return HalfArcId(a, side);
    };
    std::vector<std::vector<Dir>> loop_dirs;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (faces[i].nbr[k] >= 0 || boundary_used[3 * i + k]) continue;
        bool starts = false;
        halfarc_at(i, k, starts);
        if (!starts) continue;
        std::vector<HalfArcId> loop;
        std::vector<Dir> dirs;
        int cur = 3 * i + k;
        while (cur >= 0 && !boundary_used[cur]) {
          boundary_used[cur] = 1;
          const int ci = cur / 3, ck = cur % 3;
          bool s = false;
          const HalfArcId ha = halfarc_at(ci, ck, s);
          if (s) {
            loop.push_back(ha);
            const int t = m.halfface_tet(faces[ci].h);
            dirs.push_back(difference_dir(block_param_of(mc, m, t, faces[ci].v[ck]),
                                          block_param_of(mc, m, t, faces[ci].v[(ck + 1) % 3])));
          }
          cur = next_boundary(ci, ck);
        }
        if (cur < 0) {
          return make_error(ErrorCode::InvalidInput,
                            "mc: the boundary of patch " + std::to_string(p.idx) + " (face " +
                                std::to_string(seed) + ") does not close",
                            {seed});
        }
        patch.loops.push_back(std::move(loop));
        loop_dirs.push_back(std::move(dirs));
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (faces[i].nbr[k] < 0 && !boundary_used[3 * i + k]) {
          return make_error(ErrorCode::InvalidInput,
                            "mc: the boundary of patch " + std::to_string(p.idx) + " (face " +
                                std::to_string(seed) + ") does not decompose into arcs",
                            {seed});
        }
      }
    }
    for (const auto& loop : patch.loops)
      for (HalfArcId ha : loop) mc.arcs[ha.arc().idx].patches.push_back(p);

    // Direction runs of the first loop, starting at a direction change.
    if (!patch.loops.empty()) {
      const auto& loop = patch.loops[0];
      const auto& dirs = loop_dirs[0];
      const int len = static_cast<int>(loop.size());
      int start = 0;
      for (int i = 0; i < len; ++i) {
        if (dirs[i] != dirs[(i + len - 1) % len]) {
          start = i;
          break;
        }
      }
      for (int j = 0; j < len; ++j) {
        const int i = (start + j) % len;
        if (patch.sides.empty() || patch.sides.back().dir != dirs[i]) {
          patch.sides.push_back(PatchSide{dirs[i], {}});
        }
        patch.sides.back().halfarcs.push_back(loop[i]);
      }
      if (patch.sides.size() == 4) {
        for (int r = 0; r < 4; ++r) patch.corners[r] = halfarc_from(mc, patch.sides[r].halfarcs[0]);
      }
    }
  }

  for (Arc& arc : mc.arcs) {
    std::sort(arc.patches.begin(), arc.patches.end());
    arc.patches.erase(std::unique(arc.patches.begin(), arc.patches.end()), arc.patches.end());
  }
  return true;
}

}  // namespace hexquant::mc_detail
