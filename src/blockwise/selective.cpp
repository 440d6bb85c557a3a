// SPDX-License-Identifier: MIT
// The selective overlay (overlay.h build_overlay). The map is H o phi, H the cone map of the
// block. Interpolating it at the corners of a tet gives a positive tet wherever H is affine over
// the tet, and often where it bends; only the tets where it does not are clipped against the cone
// cells (exact pieces, on which H o phi is affine, hence positive). Their neighbours take the
// points the clipping put on shared faces and edges: a face shared with a clipped tet takes its
// polygons, any other face with points on its edges is fanned from its centroid, and the tet is
// coned from its centroid - the same rule on both sides of every face, so the mesh stays
// conforming. A neighbour that this subdivision does not make positive is clipped too, and the
// round repeats; it ends at the latest when every tet is clipped, which is the full overlay.
#include <algorithm>
#include <bit>
#include <string>
#include <unordered_map>

#include "blockwise/overlay_detail.h"
#include "core/predicates.h"

namespace hexquant::blockwise {
namespace {

using namespace detail;

struct OutTet {
  std::array<int, 4> v;
  std::array<Vec3Q, 4> x;  // map values
};

/// The state of the selective overlay, kept across rounds: vertex names are canonical, so a tet
/// emitted again names its vertices the same way; `result` holds the current tets of each input
/// tet.
struct Round {
  OverlayMesh out;
  Registry reg;
  std::unordered_map<int, std::vector<std::vector<int>>> face_polys;  // from clipped tets
  std::unordered_map<int, std::vector<int>> edge_points;              // new vertices on edges
  std::vector<std::vector<OutTet>> result;                            // per input tet
  explicit Round(const ParamMesh& pm) : reg(pm, out), result(pm.mesh.n_tets()) {}
};

/// A vertex of the tet being subdivided: output id, block-chart position, map value.
struct Local {
  int id;
  Vec3Q x;
  Vec3Q value;
};

void emit_tet(const std::array<const Local*, 4>& v, std::vector<OutTet>& out) {
  out.push_back({{v[0]->id, v[1]->id, v[2]->id, v[3]->id},
                 {v[0]->value, v[1]->value, v[2]->value, v[3]->value}});
}

/// The pieces of a clipped tet: the cone from each piece's smallest vertex over the fans (from
/// their smallest vertices) of its other faces. Records the polygons on the tet's faces and the
/// points on its edges for the neighbours.
Result<bool> emit_pieces(const Naming& nm, const TetContext& c, const Pieces& pcs,
                         const BlockCone& cone, Round& rd) {
  for (std::size_t pi = 0; pi < pcs.pieces.size(); ++pi) {
    const Polytope& p = pcs.pieces[pi];
    const ConeCell& cell = cone.cells[pcs.cell[pi]];
    const int n = static_cast<int>(p.v.size());
    std::vector<Local> loc(n);
    int apex = 0;
    for (int k = 0; k < n; ++k) {
      auto id = name_point(nm, c, p.v[k], p.vd[k], p.on_tet_face[k], rd.reg);
      if (!id) return id.error();
      loc[k] = {*id, p.v[k], cell.map.apply(p.v[k])};
      if (rd.reg.less(loc[k].id, loc[apex].id)) apex = k;
      if (std::popcount(static_cast<unsigned>(p.on_tet_face[k])) == 2) {
        const unsigned corners = ~p.on_tet_face[k] & 0xFu;
        const int a = std::countr_zero(corners), b = std::countr_zero(corners & (corners - 1));
        auto& pts = rd.edge_points[nm.pm.mesh.find_edge(c.vid[a], c.vid[b])];
        if (std::find(pts.begin(), pts.end(), *id) == pts.end()) pts.push_back(*id);
      }
    }
    for (const auto& f : p.faces) {
      unsigned on = 0xF;
      bool has_apex = false;
      std::size_t first = 0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        on &= p.on_tet_face[f[i]];
        has_apex = has_apex || f[i] == apex;
        if (rd.reg.less(loc[f[i]].id, loc[f[first]].id)) first = i;
      }
      if (on) {
        std::vector<int> poly;
        for (int q : f) poly.push_back(loc[q].id);
        rd.face_polys[c.face[std::countr_zero(on)]].push_back(std::move(poly));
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
        emit_tet({&loc[apex], &loc[a], &loc[b], &loc[d]}, rd.result[c.tet]);
      }
    }
  }
  return true;
}

/// Sub-triangles of local face i of an unclipped tet, as vertex indices into `loc`.
Result<bool> face_triangles(const Naming& nm, const TetContext& c, const BlockCone& cone, int i,
                            bool neighbour_clipped, Round& rd, std::vector<Local>& loc,
                            std::vector<std::array<int, 3>>& tris, bool& subdivided) {
  auto local_of = [&](int id, const Vec3Q& x) -> Result<int> {
    for (std::size_t k = 0; k < loc.size(); ++k)
      if (loc[k].id == id) return static_cast<int>(k);
    auto value = cone_value(cone, x, to_double(x));
    if (!value) return value.error();
    loc.push_back({id, x, *value});
    return static_cast<int>(loc.size()) - 1;
  };
  auto corner = [&](int j) { return j; };  // loc[0..3] are the corners
  const int f = c.face[i];
  if (neighbour_clipped) {
    for (const auto& poly : rd.face_polys[f]) {
      std::vector<int> ids;
      for (int id : poly) {
        int k = -1;
        for (int j = 0; j < 4; ++j)
          if (loc[j].id == id) k = j;
        if (k < 0) {
          auto r = local_of(id, chart_position(nm, c, rd.reg, id));
          if (!r) return r.error();
          k = *r;
        }
        ids.push_back(k);
      }
      std::size_t first = 0;
      for (std::size_t j = 1; j < ids.size(); ++j)
        if (rd.reg.less(loc[ids[j]].id, loc[ids[first]].id)) first = j;
      const std::size_t m = ids.size();
      for (std::size_t j = 1; j + 1 < m; ++j)
        tris.push_back({ids[first], ids[(first + j) % m], ids[(first + j + 1) % m]});
    }
    subdivided = subdivided || rd.face_polys[f].size() != 1 || rd.face_polys[f][0].size() != 3;
    return true;
  }
  // The face's corners in order, with the points the clipped tets put on its edges.
  std::vector<int> cycle;
  bool points = false;
  for (int e = 0; e < 3; ++e) {
    const int a = corner(kTetFace[i][e]), b = corner(kTetFace[i][(e + 1) % 3]);
    cycle.push_back(a);
    const int edge = nm.pm.mesh.find_edge(c.vid[a], c.vid[b]);
    const auto it = rd.edge_points.find(edge);
    if (it == rd.edge_points.end()) continue;
    std::vector<std::pair<Rational, int>> along;
    const Vec3Q dir = c.s[b] - c.s[a];
    for (int id : it->second) {
      const Vec3Q x = chart_position(nm, c, rd.reg, id);
      const Vec3Q d = x - c.s[a];
      auto k = local_of(id, x);
      if (!k) return k.error();
      along.emplace_back(Rational(d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2]), *k);
    }
    std::sort(along.begin(), along.end());
    for (auto& [t, k] : along) cycle.push_back(k);
    points = true;
  }
  if (!points) {
    tris.push_back({cycle[0], cycle[1], cycle[2]});
    return true;
  }
  subdivided = true;
  const Vec3Q g =
      Rational(1, 3) * (c.s[kTetFace[i][0]] + c.s[kTetFace[i][1]] + c.s[kTetFace[i][2]]);
  auto gid = name_point(nm, c, g, to_double(g), 1u << i, rd.reg);
  if (!gid) return gid.error();
  auto gk = local_of(*gid, g);
  if (!gk) return gk.error();
  const std::size_t m = cycle.size();
  for (std::size_t j = 0; j < m; ++j) tris.push_back({*gk, cycle[j], cycle[(j + 1) % m]});
  return true;
}

/// An unclipped tet: itself, or (with points on its faces or edges) the cone from its centroid
/// over its face triangles. `positive` is false if a tet of that is not positive in the map.
Result<bool> emit_unclipped(const Naming& nm, const TetContext& c, const BlockCone& cone,
                            const std::array<Vec3Q, 4>& phi, const std::vector<char>& clipped,
                            Round& rd, bool& positive, int& subdivided_tets) {
  std::vector<Local> loc;
  for (int j = 0; j < 4; ++j) loc.push_back({c.vid[j], c.s[j], phi[j]});
  std::vector<std::array<int, 3>> tris;
  bool subdivided = false;
  for (int i = 0; i < 4; ++i) {
    const int nb = nm.pm.mesh.halfface_tet(nm.pm.mesh.tet_halfface(c.tet, i) ^ 1);
    auto r = face_triangles(nm, c, cone, i, nb >= 0 && clipped[nb], rd, loc, tris, subdivided);
    if (!r) return r;
  }
  positive = true;
  if (!subdivided) {
    emit_tet({&loc[0], &loc[1], &loc[2], &loc[3]}, rd.result[c.tet]);
    return true;
  }
  ++subdivided_tets;
  const Vec3Q o = Rational(1, 4) * (c.s[0] + c.s[1] + c.s[2] + c.s[3]);
  auto oid = name_point(nm, c, o, to_double(o), 0, rd.reg);
  if (!oid) return oid.error();
  auto ov = cone_value(cone, o, to_double(o));
  if (!ov) return ov.error();
  loc.push_back({*oid, o, *ov});
  const Local* apex = &loc.back();
  std::vector<std::array<const Local*, 4>> out;
  for (const auto& t : tris) {
    std::array<const Local*, 4> v{apex, &loc[t[0]], &loc[t[1]], &loc[t[2]]};
    const Sign s = orient3d(v[0]->x, v[1]->x, v[2]->x, v[3]->x);
    if (s == Sign::Zero) return make_error(ErrorCode::StageFailed, "blockwise: flat sub-tet");
    if (s == Sign::Negative) std::swap(v[2], v[3]);
    if (orient3d(v[0]->value, v[1]->value, v[2]->value, v[3]->value) != Sign::Positive) {
      positive = false;
      return true;
    }
    out.push_back(v);
  }
  for (const auto& v : out) emit_tet(v, rd.result[c.tet]);
  return true;
}

/// Per input vertex: its one patch, -1 inside a block, -2 on several patches (arcs and nodes).
void input_vertex_patches(const Naming& nm, OverlayMesh& out) {
  const TetMesh& m = nm.pm.mesh;
  std::vector<int> vp(m.n_vertices(), -1);
  for (int f = 0; f < m.n_faces(); ++f) {
    HalfPatchId hp = nm.mc.halfface_halfpatch[2 * f];
    if (!hp.is_valid()) hp = nm.mc.halfface_halfpatch[2 * f + 1];
    if (!hp.is_valid()) continue;
    for (int v : m.face_vertices(f))
      vp[v] = vp[v] == -1 || vp[v] == hp.patch().idx ? hp.patch().idx : -2;
  }
  std::copy(vp.begin(), vp.end(), out.vertex_patch.begin());
}

/// The final mesh: the tets of every input tet, new vertices that no tet uses (centroids of tets
/// clipped later) dropped, input vertices kept with their ids.
OverlayMesh collect(const Naming& nm, Round& rd) {
  const int nv = nm.pm.mesh.n_vertices();
  const int n = static_cast<int>(rd.out.positions.size());
  std::vector<int> renum(n, -1);
  for (int v = 0; v < nv; ++v) renum[v] = v;
  OverlayMesh out;
  out.positions.assign(rd.out.positions.begin(), rd.out.positions.begin() + nv);
  out.vertex_patch.assign(nv, -1);
  input_vertex_patches(nm, out);
  for (std::size_t t = 0; t < rd.result.size(); ++t) {
    for (OutTet& ot : rd.result[t]) {
      for (int i = 0; i < 4; ++i) {
        int& r = renum[ot.v[i]];
        if (r < 0) {
          r = static_cast<int>(out.positions.size());
          out.positions.push_back(rd.out.positions[ot.v[i]]);
          out.vertex_patch.push_back(rd.out.vertex_patch[ot.v[i]]);
        }
        ot.v[i] = r;
        out.chart.push_back(std::move(ot.x[i]));
      }
      out.tets.push_back(ot.v);
      out.origin.push_back(static_cast<int>(t));
    }
  }
  return out;
}

/// Unclipped tets that a newly clipped tet t may have put points on: its face neighbours and the
/// tets around its edges.
void mark_around(const TetMesh& m, int t, const std::vector<char>& clipped,
                 std::vector<char>& dirty) {
  for (int i = 0; i < 4; ++i) {
    const int nb = m.halfface_tet(m.tet_halfface(t, i) ^ 1);
    if (nb >= 0 && !clipped[nb]) dirty[nb] = 1;
  }
  for (int j = 0; j < 6; ++j)
    for (int x : m.edge_tets(m.tet_edge(t, j)))
      if (!clipped[x]) dirty[x] = 1;
}

}  // namespace

Result<OverlayMesh> build_overlay(const ParamMesh& pm, const MotorcycleComplex& mc,
                                  const std::vector<BlockCone>& cones, bool check_tiling) {
  const Naming nm = make_naming(pm, mc);
  const int nt = pm.mesh.n_tets();
  std::vector<std::array<Vec3Q, 4>> phi(nt);
  std::vector<char> clipped(nt, 0), dirty(nt, 1);
  std::vector<int> to_clip;
  for (int t = 0; t < nt; ++t) {
    const TetContext c = tet_context(nm, t);
    for (int i = 0; i < 4; ++i) {
      auto v = cone_value(cones[c.block], c.s[i], to_double(c.s[i]));
      if (!v) return v.error();
      phi[t][i] = std::move(v).value();
    }
    if (orient3d(phi[t][0], phi[t][1], phi[t][2], phi[t][3]) != Sign::Positive)
      to_clip.push_back(t);
  }
  Round rd(pm);
  rd.out.vertex_patch.assign(pm.mesh.n_vertices(), -1);
  int multi = 0, subdivided = 0, rounds = 0;
  while (true) {
    ++rounds;
    for (int t : to_clip) {
      clipped[t] = 1;
      dirty[t] = 0;
      const TetContext c = tet_context(nm, t);
      const Pieces pcs = clip_tet(c, cones[c.block]);
      if (check_tiling) {
        Rational covered(0);
        for (const Polytope& p : pcs.pieces) covered += volume6(p);
        if (covered != det3(c.s[0], c.s[1], c.s[2], c.s[3]))
          return make_error(ErrorCode::StageFailed, "blockwise: the cone cells of block " +
                                                        std::to_string(c.block) +
                                                        " do not tile tet " + std::to_string(t));
      }
      multi += pcs.pieces.size() > 1 ? 1 : 0;
      rd.result[t].clear();
      auto e = emit_pieces(nm, c, pcs, cones[c.block], rd);
      if (!e) return e.error();
    }
    for (int t : to_clip) mark_around(pm.mesh, t, clipped, dirty);
    to_clip.clear();
    for (int t = 0; t < nt; ++t) {
      if (!dirty[t] || clipped[t]) continue;
      dirty[t] = 0;
      const TetContext c = tet_context(nm, t);
      rd.result[t].clear();
      bool positive = true;
      int sub = 0;
      auto e = emit_unclipped(nm, c, cones[c.block], phi[t], clipped, rd, positive, sub);
      if (!e) return e.error();
      if (!positive) {
        rd.result[t].clear();
        to_clip.push_back(t);
      }
    }
    if (to_clip.empty()) break;
  }
  for (int t = 0; t < nt; ++t) subdivided += !clipped[t] && rd.result[t].size() > 1 ? 1 : 0;
  OverlayMesh out = collect(nm, rd);
  out.clipped_tets = static_cast<int>(std::count(clipped.begin(), clipped.end(), 1));
  out.multi_piece_tets = multi;
  out.subdivided_tets = subdivided;
  out.rounds = rounds;
  return out;
}

}  // namespace hexquant::blockwise
