// SPDX-License-Identifier: MIT
// The overlay of the tet mesh with the cone cells. A new vertex is named by where it lies, so
// every piece that meets it finds the same vertex: inside a patch by (patch, exact position in the
// chart of the patch's first block) - the same from both sides -, inside a block by (block, exact
// position in the block chart). Cone faces meet arcs only at nodes, so arcs get no new vertex.
// Faces are triangulated as fans from their smallest vertex (one order for all pieces) and a piece
// as the cone from its smallest vertex over the faces that do not contain it: neighbouring pieces
// agree on every shared face, so the result is a conforming tet mesh.
#include "blockwise/overlay.h"

#include <bit>
#include <functional>
#include <string>
#include <unordered_map>

#include "blockwise/clip.h"
#include "core/predicates.h"

namespace hexquant::blockwise {
namespace {

struct VertexKey {
  int kind = 0;    // 1: inside a patch, 2: inside a block
  int entity = 0;  // patch or block id
  Vec3Q x;
  bool operator==(const VertexKey& o) const {
    return kind == o.kind && entity == o.entity && x == o.x;
  }
};

struct KeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::size_t h = std::hash<long long>()(static_cast<long long>(k.kind) * 1000003LL + k.entity);
    for (int i = 0; i < 3; ++i) h = (h * 1315423911u) ^ std::hash<double>()(k.x[i].get_d());
    return h;
  }
};

/// Output vertices: the input vertices with their ids, then new ones by key.
class Registry {
 public:
  Registry(const ParamMesh& pm, OverlayMesh& out) : nv_(pm.mesh.n_vertices()), out_(out) {
    out_.positions = pm.mesh.positions();
    out_.vertex_patch.assign(nv_, -1);
  }
  int find_or_add(VertexKey key, const std::function<Vec3d()>& position) {
    const auto it = map_.find(key);
    if (it != map_.end()) return it->second;
    const int id = static_cast<int>(out_.positions.size());
    out_.positions.push_back(position());
    out_.vertex_patch.push_back(key.kind == 1 ? key.entity : -1);
    keys_.push_back(key);
    map_.emplace(std::move(key), id);
    return id;
  }
  /// The canonical order: input vertices by id, then patch vertices, then block vertices, each
  /// by entity and exact position.
  bool less(int a, int b) const {
    if (a < nv_ || b < nv_) return a < b;
    const VertexKey& x = keys_[a - nv_];
    const VertexKey& y = keys_[b - nv_];
    if (x.kind != y.kind) return x.kind < y.kind;
    if (x.entity != y.entity) return x.entity < y.entity;
    for (int k = 0; k < 3; ++k)
      if (x.x[k] != y.x[k]) return x.x[k] < y.x[k];
    return false;
  }

 private:
  int nv_;
  OverlayMesh& out_;
  std::unordered_map<VertexKey, int, KeyHash> map_;
  std::vector<VertexKey> keys_;
};

/// Where points of a patch are named: the patch and the map from the chart of the block on one
/// of its sides into the chart of patch.blocks[0].
struct PatchSide {
  int patch = -1;
  Transition to_canonical;
};

PatchSide patch_side(const MotorcycleComplex& mc, HalfPatchId hp) {
  const Patch& patch = mc.patches[hp.patch().idx];
  return {hp.patch().idx, (hp.side() == 1 && !patch.boundary) ? patch.transition.inverse()
                                                               : Transition::identity()};
}

/// Per mesh edge: the one patch whose faces contain it (-1: none, -2: an arc edge).
std::vector<int> edge_patches(const ParamMesh& pm, const MotorcycleComplex& mc) {
  const TetMesh& m = pm.mesh;
  std::vector<int> out(m.n_edges(), -1);
  for (int e = 0; e < m.n_edges(); ++e) {
    int walls = 0, patch = -1;
    for (int f : m.edge_faces(e)) {
      HalfPatchId hp = mc.halfface_halfpatch[2 * f];
      if (!hp.is_valid()) hp = mc.halfface_halfpatch[2 * f + 1];
      if (!hp.is_valid()) continue;
      ++walls;
      if (patch == -1) patch = hp.patch().idx;
      else if (patch != hp.patch().idx) patch = -2;
    }
    out[e] = walls == 0 ? -1 : (walls == 2 && patch >= 0 ? patch : -2);
  }
  return out;
}

/// The side of the patch through edge e that tet t sees: walk around e from t to a wall face.
PatchSide patch_side_at_edge(const ParamMesh& pm, const MotorcycleComplex& mc, int e, int t) {
  const TetMesh& m = pm.mesh;
  const auto tets = m.edge_tets(e);
  const auto faces = m.edge_faces(e);
  std::size_t k = 0;
  while (tets[k] != t) ++k;
  const std::size_t nt = tets.size(), nf = faces.size();
  for (std::size_t step = 0; step <= nt; ++step) {
    // edge_tets[k] lies between edge_faces[k] and edge_faces[k + 1].
    const int f = faces[k % nf];
    const int h = m.halfface_tet(2 * f) == tets[k % nt] ? 2 * f : 2 * f + 1;
    if (mc.halfface_halfpatch[h].is_valid()) return patch_side(mc, mc.halfface_halfpatch[h]);
    k = (k + nt - 1) % nt;
  }
  return {};
}

/// What the tet being clipped knows about its faces and edges.
struct TetContext {
  int tet = -1, block = -1;
  std::array<Vec3Q, 4> s;  // corners in the block chart
  std::array<int, 4> vid{};
  std::array<PatchSide, 4> face;  // per local face (patch -1 inside the block)
};

TetContext tet_context(const ParamMesh& pm, const MotorcycleComplex& mc, int t) {
  TetContext c;
  c.tet = t;
  c.block = mc.tet_block[t].idx;
  for (int i = 0; i < 4; ++i) {
    c.s[i] = mc.block_param(t, i);
    c.vid[i] = pm.mesh.tet(t)[i];
    const HalfPatchId hp = mc.halfface_halfpatch[pm.mesh.tet_halfface(t, i)];
    if (hp.is_valid()) c.face[i] = patch_side(mc, hp);
  }
  return c;
}

Vec3d position_in_tet(const ParamMesh& pm, const TetContext& c, const Vec3Q& x) {
  const Rational vol = det3(c.s[0], c.s[1], c.s[2], c.s[3]);
  Vec3d p{0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    std::array<Vec3Q, 4> q = c.s;
    q[i] = x;
    const double w = Rational(det3(q[0], q[1], q[2], q[3]) / vol).get_d();
    const Vec3d& pos = pm.mesh.position(c.vid[i]);
    for (int k = 0; k < 3; ++k) p[k] += w * pos[k];
  }
  return p;
}

struct Naming {
  const ParamMesh& pm;
  const MotorcycleComplex& mc;
  std::vector<int> edge_patch;
};

/// The output vertex of polytope vertex k, named by the mesh element it lies in (vertex, edge,
/// face or interior of the tet, from its face bits).
Result<int> vertex_id(const Naming& nm, const TetContext& c, const Polytope& p, int k,
                      Registry& reg) {
  const unsigned mask = p.on_tet_face[k];
  const int bits = std::popcount(mask);
  if (bits == 3) return c.vid[std::countr_zero(~mask & 0xFu)];
  PatchSide side;
  if (bits == 2) {
    // Faces i and j meet in the edge of the two other corners.
    const unsigned corners = ~mask & 0xFu;
    const int a = std::countr_zero(corners), b = std::countr_zero(corners & (corners - 1));
    const int e = nm.pm.mesh.find_edge(c.vid[a], c.vid[b]);
    if (nm.edge_patch[e] == -2) {
      return make_error(ErrorCode::StageFailed, "blockwise: a new vertex of tet " +
                                                    std::to_string(c.tet) +
                                                    " lies on an arc edge, not at a node");
    }
    if (nm.edge_patch[e] >= 0) side = patch_side_at_edge(nm.pm, nm.mc, e, c.tet);
  } else if (bits == 1) {
    side = c.face[std::countr_zero(mask)];
  }
  VertexKey key;
  if (side.patch >= 0) {
    key = {1, side.patch, side.to_canonical.apply(p.v[k])};
  } else {
    key = {2, c.block, p.v[k]};
  }
  return reg.find_or_add(std::move(key), [&] { return position_in_tet(nm.pm, c, p.v[k]); });
}

/// Tets of one piece: the cone from its smallest vertex over the fans of the other faces.
Result<bool> emit_piece(const Naming& nm, const TetContext& c, const Polytope& p,
                        const ConeCell& cell, Registry& reg, OverlayMesh& out) {
  const int n = static_cast<int>(p.v.size());
  std::vector<int> id(n);
  std::vector<Vec3Q> img(n);
  int apex = 0;
  for (int k = 0; k < n; ++k) {
    auto v = vertex_id(nm, c, p, k, reg);
    if (!v) return v.error();
    id[k] = *v;
    img[k] = cell.map.apply(p.v[k]);
    if (reg.less(id[k], id[apex])) apex = k;
  }
  for (const auto& f : p.faces) {
    bool has_apex = false;
    std::size_t first = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      has_apex = has_apex || f[i] == apex;
      if (reg.less(id[f[i]], id[f[first]])) first = i;
    }
    if (has_apex) continue;
    const int m = static_cast<int>(f.size());
    for (int j = 1; j + 1 < m; ++j) {
      const int a = f[first], b = f[(first + j) % m], d = f[(first + j + 1) % m];
      if (orient3d(p.v[apex], p.v[a], p.v[b], p.v[d]) != Sign::Positive) {
        return make_error(ErrorCode::StageFailed,
                          "blockwise: a piece of tet " + std::to_string(c.tet) +
                              " gives a non-positive tet (clipping defect)");
      }
      out.tets.push_back({id[apex], id[a], id[b], id[d]});
      for (int q : {apex, a, b, d}) out.chart.push_back(img[q]);
      out.origin.push_back(c.tet);
    }
  }
  return true;
}

bool boxes_overlap(const std::array<Vec3Q, 4>& s, const ConeCell& cell) {
  for (int k = 0; k < 3; ++k) {
    double lo = s[0][k].get_d(), hi = lo;
    for (int i = 1; i < 4; ++i) {
      lo = std::min(lo, s[i][k].get_d());
      hi = std::max(hi, s[i][k].get_d());
    }
    if (hi < cell.lo[k] || lo > cell.hi[k]) return false;
  }
  return true;
}

Result<bool> overlay_tet(const Naming& nm, const BlockCone& cone, int t, Registry& reg,
                         OverlayMesh& out) {
  const TetContext c = tet_context(nm.pm, nm.mc, t);
  const Rational whole = det3(c.s[0], c.s[1], c.s[2], c.s[3]);
  Rational covered(0);
  int pieces = 0;
  for (const ConeCell& cell : cone.cells) {
    if (!boxes_overlap(c.s, cell)) continue;
    Polytope p = make_tet(c.s);
    bool inside = true;
    for (int j = 0; j < 4 && inside; ++j) inside = clip(p, cell.face[j]);
    if (!inside) continue;
    ++pieces;
    covered += volume6(p);
    auto e = emit_piece(nm, c, p, cell, reg, out);
    if (!e) return e;
  }
  if (covered != whole) {
    return make_error(ErrorCode::StageFailed, "blockwise: the cone cells of block " +
                                                  std::to_string(c.block) +
                                                  " do not tile tet " + std::to_string(t));
  }
  out.clipped_tets += pieces > 1 ? 1 : 0;
  return true;
}

}  // namespace

Result<OverlayMesh> build_overlay(const ParamMesh& pm, const MotorcycleComplex& mc,
                                  const std::vector<BlockCone>& cones) {
  OverlayMesh out;
  Registry reg(pm, out);
  const Naming nm{pm, mc, edge_patches(pm, mc)};
  for (int b = 0; b < mc.n_blocks(); ++b) {
    for (int t : mc.blocks[b].tets) {
      auto r = overlay_tet(nm, cones[b], t, reg, out);
      if (!r) return r.error();
    }
  }
  return out;
}

}  // namespace hexquant::blockwise
