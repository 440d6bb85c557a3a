// SPDX-License-Identifier: MIT
// Vertex naming and tet clipping for the overlay (overlay_detail.h). Cone faces meet arcs only at
// nodes, so arcs get no new vertex; every other new vertex is named by the patch or block it lies
// in and its exact position, the same from every tet that meets it.
#include <bit>
#include <stdexcept>
#include <string>

#include "blockwise/overlay_detail.h"
#include "core/predicates.h"

namespace hexquant::blockwise::detail {

std::size_t KeyHash::operator()(const VertexKey& k) const {
  std::size_t h = std::hash<long long>()(static_cast<long long>(k.kind) * 1000003LL + k.entity);
  for (int i = 0; i < 3; ++i) h = (h * 1315423911u) ^ std::hash<double>()(k.x[i].get_d());
  return h;
}

Registry::Registry(const ParamMesh& pm, OverlayMesh& out) : nv_(pm.mesh.n_vertices()), out_(out) {
  out_.positions = pm.mesh.positions();
}

int Registry::find_or_add(VertexKey key, const std::function<Vec3d()>& position) {
  const auto it = map_.find(key);
  if (it != map_.end()) return it->second;
  const int id = static_cast<int>(out_.positions.size());
  out_.positions.push_back(position());
  out_.vertex_patch.push_back(key.kind == 1 ? key.entity : -1);
  keys_.push_back(key);
  map_.emplace(std::move(key), id);
  return id;
}

bool Registry::less(int a, int b) const {
  if (a < nv_ || b < nv_) return a < b;
  const VertexKey& x = keys_[a - nv_];
  const VertexKey& y = keys_[b - nv_];
  if (x.kind != y.kind) return x.kind < y.kind;
  if (x.entity != y.entity) return x.entity < y.entity;
  for (int k = 0; k < 3; ++k)
    if (x.x[k] != y.x[k]) return x.x[k] < y.x[k];
  return false;
}

namespace {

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
      if (patch == -1)
        patch = hp.patch().idx;
      else if (patch != hp.patch().idx)
        patch = -2;
    }
    out[e] = walls == 0 ? -1 : (walls == 2 && patch >= 0 ? patch : -2);
  }
  return out;
}

/// 3D position of the point with block-chart position x in tet c (barycentric in doubles: the
/// positions are geometry only, never a combinatorial decision).
Vec3d position_in_tet(const ParamMesh& pm, const TetContext& c, const Vec3d& x) {
  std::array<Vec3d, 4> s;
  for (int i = 0; i < 4; ++i) s[i] = to_double(c.s[i]);
  auto vol = [](const Vec3d& a, const Vec3d& b, const Vec3d& cc, const Vec3d& d) {
    return det3(Vec3d{b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                Vec3d{cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]},
                Vec3d{d[0] - a[0], d[1] - a[1], d[2] - a[2]});
  };
  const double whole = vol(s[0], s[1], s[2], s[3]);
  Vec3d p{0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    std::array<Vec3d, 4> q = s;
    q[i] = x;
    const double w = vol(q[0], q[1], q[2], q[3]) / whole;
    const Vec3d& pos = pm.mesh.position(c.vid[i]);
    for (int k = 0; k < 3; ++k) p[k] += w * pos[k];
  }
  return p;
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

}  // namespace

Naming make_naming(const ParamMesh& pm, const MotorcycleComplex& mc) {
  return {pm, mc, edge_patches(pm, mc)};
}

TetContext tet_context(const Naming& nm, int t) {
  TetContext c;
  c.tet = t;
  c.block = nm.mc.tet_block[t].idx;
  for (int i = 0; i < 4; ++i) {
    c.s[i] = nm.mc.block_param(t, i);
    c.vid[i] = nm.pm.mesh.tet(t)[i];
    c.face[i] = nm.pm.mesh.tet_face(t, i);
    const HalfPatchId hp = nm.mc.halfface_halfpatch[nm.pm.mesh.tet_halfface(t, i)];
    if (hp.is_valid()) c.side[i] = patch_side(nm.mc, hp);
  }
  return c;
}

PatchSide patch_side_at_edge(const Naming& nm, int e, int t) {
  const TetMesh& m = nm.pm.mesh;
  const auto tets = m.edge_tets(e);
  const auto faces = m.edge_faces(e);
  std::size_t k = 0;
  while (tets[k] != t) ++k;
  const std::size_t nt = tets.size(), nf = faces.size();
  for (std::size_t step = 0; step <= nt; ++step) {
    // edge_tets[k] lies between edge_faces[k] and edge_faces[k + 1]: walk to a wall face.
    const int f = faces[k % nf];
    const int h = m.halfface_tet(2 * f) == tets[k % nt] ? 2 * f : 2 * f + 1;
    if (nm.mc.halfface_halfpatch[h].is_valid())
      return patch_side(nm.mc, nm.mc.halfface_halfpatch[h]);
    k = (k + nt - 1) % nt;
  }
  return {};
}

Result<int> name_point(const Naming& nm, const TetContext& c, const Vec3Q& x, const Vec3d& xd,
                       unsigned mask, Registry& reg) {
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
    if (nm.edge_patch[e] >= 0) side = patch_side_at_edge(nm, e, c.tet);
  } else if (bits == 1) {
    side = c.side[std::countr_zero(mask)];
  }
  VertexKey key;
  if (side.patch >= 0) {
    key = {1, side.patch, side.to_canonical.apply(x)};
  } else {
    key = {2, c.block, x};
  }
  return reg.find_or_add(std::move(key), [&] { return position_in_tet(nm.pm, c, xd); });
}

Vec3Q chart_position(const Naming& nm, const TetContext& c, const Registry& reg, int v) {
  const VertexKey& key = reg.key(v);
  if (key.kind == 2) return key.x;
  // A point of a patch: the side of the patch c sees, through a face of c on it or an edge.
  for (int i = 0; i < 4; ++i)
    if (c.side[i].patch == key.entity) return c.side[i].to_canonical.inverse().apply(key.x);
  for (int j = 0; j < 6; ++j) {
    const int e = nm.pm.mesh.tet_edge(c.tet, j);
    if (nm.edge_patch[e] == key.entity)
      return patch_side_at_edge(nm, e, c.tet).to_canonical.inverse().apply(key.x);
  }
  throw std::logic_error("blockwise: a patch vertex outside the tet that uses it");
}

Result<Vec3Q> cone_value(const BlockCone& cone, const Vec3Q& x, const Vec3d& xd) {
  for (const ConeCell& cell : cone.cells) {
    bool in = true;
    for (int k = 0; k < 3 && in; ++k) in = xd[k] >= cell.lo[k] && xd[k] <= cell.hi[k];
    for (int j = 0; j < 4 && in; ++j) in = cell.face[j].sign(x, xd) <= 0;
    if (in) return cell.map.apply(x);
  }
  return make_error(ErrorCode::StageFailed, "blockwise: a point lies in no cone cell of its block");
}

Pieces clip_tet(const TetContext& c, const BlockCone& cone) {
  Pieces out;
  for (std::size_t ci = 0; ci < cone.cells.size(); ++ci) {
    const ConeCell& cell = cone.cells[ci];
    if (!boxes_overlap(c.s, cell)) continue;
    Polytope p = make_tet(c.s);
    bool inside = true;
    for (int j = 0; j < 4 && inside; ++j) inside = clip(p, cell.face[j]);
    if (!inside) continue;
    out.pieces.push_back(std::move(p));
    out.cell.push_back(static_cast<int>(ci));
  }
  return out;
}

}  // namespace hexquant::blockwise::detail
