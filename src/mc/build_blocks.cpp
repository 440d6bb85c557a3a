// SPDX-License-Identifier: MIT
// Blocks: flood fill across non-wall faces, one transition-free chart per block (mc.md §5.1/5.2),
// the box of each block and the outward normal of every wall half-face in its block chart.
#include <algorithm>

#include "mc/build_detail.h"

namespace hexquant::mc_detail {
namespace {

// Outward normal of half-face h (which has a tet) in the block chart, or kNoDir if the face is not
// axis-aligned there (or the tet is flat against it).
Dir block_halfface_normal(const MotorcycleComplex& mc, const TetMesh& m, int h) {
  const int t = m.halfface_tet(h);
  const int l = m.halfface_local(h);
  const Vec3Q* p[3];
  int n = 0;
  for (int i = 0; i < 4; ++i)
    if (i != l) p[n++] = &mc.block_param(t, i);
  int axis = -1, constant = 0;
  for (int k = 0; k < 3; ++k) {
    if ((*p[0])[k] == (*p[1])[k] && (*p[1])[k] == (*p[2])[k]) {
      ++constant;
      axis = k;
    }
  }
  if (constant != 1) return kNoDir;
  const int c = cmp(mc.block_param(t, l)[axis], (*p[0])[axis]);
  if (c == 0) return kNoDir;
  return make_dir(axis, c < 0 ? 1 : -1);
}

std::string holonomy_text(const Transition& t) {
  std::string s = "x -> " + t.rotation.to_string() + " x + (";
  for (int k = 0; k < 3; ++k) s += (k ? ", " : "") + to_string(t.translation[k]);
  return s + ")";
}

}  // namespace

Result<bool> build_blocks(BuildContext& c) {
  const TetMesh& m = c.mesh();
  const ParamMesh& pm = c.pm;
  const ParamAnalysis& pa = c.pa;
  MotorcycleComplex& mc = c.mc;
  const int nt = m.n_tets(), nf = m.n_faces();

  c.bb.assign(nf, 0);
  for (int f = 0; f < nf; ++f) {
    c.bb[f] = m.is_boundary_face(f) || (pm.has_walls && pm.wall_face[f]);
  }

  // A singular edge with no wall on it would lie inside a block: no block chart can exist.
  c.edge_bb.assign(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    int n = 0;
    for (int f : m.edge_faces(e)) n += c.bb[f];
    c.edge_bb[e] = static_cast<std::int8_t>(std::min(n, 100));
  }
  for (int e : pa.singular_edges) {
    if (c.edge_bb[e] == 0) {
      const auto& ev = m.edge_vertices(e);
      return make_error(ErrorCode::InvalidInput,
                        "mc: singular edge " + std::to_string(e) + " (vertices " +
                            std::to_string(ev[0]) + " " + std::to_string(ev[1]) +
                            ") lies inside a block: no wall contains it",
                        {e});
    }
  }

  // Flood fill; each tet's transition maps its input chart into the chart of the block's root.
  mc.tet_block.assign(nt, BlockId());
  mc.tet_transition.assign(nt, Transition::identity());
  std::vector<int> queue;
  queue.reserve(nt);
  for (int root = 0; root < nt; ++root) {
    if (mc.tet_block[root].is_valid()) continue;
    const BlockId b(mc.n_blocks());
    mc.blocks.emplace_back();
    Block& block = mc.blocks.back();
    mc.tet_block[root] = b;
    queue.clear();
    queue.push_back(root);
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const int t1 = queue[qi];
      block.tets.push_back(t1);
      for (int i = 0; i < 4; ++i) {
        const int h = m.tet_halfface(t1, i);
        if (c.bb[h >> 1]) continue;
        const int h2 = h ^ 1;
        const int t2 = m.halfface_tet(h2);
        if (mc.tet_block[t2].is_valid()) continue;
        mc.tet_block[t2] = b;
        // transition(h2) maps the chart of t2 into the chart of t1.
        mc.tet_transition[t2] = pa.transition(h2).then(mc.tet_transition[t1]);
        queue.push_back(t2);
      }
    }
  }

  mc.block_chart.resize(4 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    const Transition& tr = mc.tet_transition[t];
    const bool id = tr.is_identity();
    for (int i = 0; i < 4; ++i)
      mc.block_chart[4 * t + i] = id ? pm.param(t, i) : tr.apply(pm.param(t, i));
  }

  // Holonomy: across every face inside a block, both tets must agree on the shared corners (a
  // rigid map fixing three non-collinear points is the identity).
  for (int f = 0; f < nf; ++f) {
    if (c.bb[f]) continue;
    const int ta = m.halfface_tet(2 * f), tb = m.halfface_tet(2 * f + 1);
    bool agree = true;
    for (int v : m.face_vertices(f))
      agree = agree && block_param_of(mc, m, ta, v) == block_param_of(mc, m, tb, v);
    if (agree) continue;
    const Transition hol =
        mc.tet_transition[ta].inverse().then(pa.transition(2 * f)).then(mc.tet_transition[tb]);
    const int b = mc.tet_block[ta].idx;
    const std::string kind = hol.rotation.is_identity()
                                 ? "is toroidal (a loop inside it has translational holonomy)"
                                 : "encloses a singular loop (rotational holonomy)";
    return make_error(ErrorCode::InvalidInput,
                      "mc: block " + std::to_string(b) + " (root tet " +
                          std::to_string(mc.blocks[b].tets[0]) + ") " + kind +
                          "; its charts disagree across face " + std::to_string(f) + " (vertices " +
                          vertex_list(m, f) + "), holonomy " + holonomy_text(hol) +
                          "; walls must cut it into cuboids",
                      {f});
  }

  // Boxes.
  for (Block& block : mc.blocks) {
    block.lo = block.hi = mc.block_param(block.tets[0], 0);
    for (int t : block.tets) {
      for (int i = 0; i < 4; ++i) {
        const Vec3Q& p = mc.block_param(t, i);
        for (int k = 0; k < 3; ++k) {
          if (p[k] < block.lo[k]) block.lo[k] = p[k];
          if (p[k] > block.hi[k]) block.hi[k] = p[k];
        }
      }
    }
  }

  // Wall normals.
  c.hf_normal.assign(2 * static_cast<std::size_t>(nf), kNoDir);
  for (int f = 0; f < nf; ++f) {
    if (!c.bb[f]) continue;
    for (int s = 0; s < 2; ++s) {
      const int h = 2 * f + s;
      if (m.halfface_tet(h) < 0) continue;
      const Dir d = block_halfface_normal(mc, m, h);
      if (d == kNoDir) {
        return make_error(ErrorCode::InvalidInput,
                          std::string("mc: ") + (m.is_boundary_face(f) ? "boundary" : "wall") +
                              " face " + std::to_string(f) + " (vertices " + vertex_list(m, f) +
                              ") is not axis-aligned in the chart of tet " +
                              std::to_string(m.halfface_tet(h)),
                          {f});
      }
      c.hf_normal[h] = static_cast<std::int8_t>(d);
    }
  }
  return true;
}

}  // namespace hexquant::mc_detail
