// SPDX-License-Identifier: MIT
// The seamless map induced by a hex mesh (paper Sec. 1.1): each hex is mapped to the unit cube.
// The 24-tet split through face and cell centres makes the tet mesh conforming without any
// agreement on face diagonals; the transition across a quad is then whatever affine map sends one
// hex's cube coordinates of the shared corners to the other's, a cube-group rotation plus an
// integer translation, which analyze() recovers exactly from the charts.
#include <algorithm>

#include "core/predicates.h"
#include "hexmesh/centres.h"
#include "hexmesh/hexmesh.h"

namespace hexquant {
namespace {

Vec3Q corner_param(int c) {
  return {Rational(kHexCorner[c][0]), Rational(kHexCorner[c][1]), Rational(kHexCorner[c][2])};
}

// Centre of local face f = 2a + s: coordinate s on axis a, 1/2 on the others.
Vec3Q face_param(int f) {
  Vec3Q p{Rational(1, 2), Rational(1, 2), Rational(1, 2)};
  p[f / 2] = Rational(f % 2);
  return p;
}

// The checks of the induced map against the hex mesh it came from (independent of analyze()).
Result<bool> compare_with_hex_mesh(const InducedMap& im, const HexTopology& t,
                                   const HexLocator& where) {
  const ParamMesh& pm = im.map;
  const ParamAnalysis pa = analyze(pm);
  const std::string src =
      (where.source.empty() ? std::string("hex mesh") : where.source) + ": induced map: ";
  auto fail = [&](const std::string& what) {
    return make_error(ErrorCode::StageFailed, src + what);
  };
  if (!pa.seamless())
    return fail(std::to_string(pa.non_seamless_faces.size()) + " faces without a transition");
  if (pa.inverted_tets + pa.degenerate_tets + pa.inverted_3d_tets + pa.degenerate_3d_tets > 0)
    return fail("tets not positive in parameter space or in 3D");
  if (!pa.unaligned_boundary_faces.empty()) return fail("boundary faces off the cube faces");
  const TetMesh& tm = pm.mesh;
  for (int e = 0; e < tm.n_edges(); ++e) {
    const auto& ev = tm.edge_vertices(e);
    const int a = im.hex_vertex_of[ev[0]], b = im.hex_vertex_of[ev[1]];
    int expected = tm.is_boundary_edge(e) ? 2 : 4;  // edges through face or cell centres
    if (a >= 0 && b >= 0) {
      const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
      const auto it = std::lower_bound(t.edge_vertices.begin(), t.edge_vertices.end(), key);
      if (it == t.edge_vertices.end() || *it != key)
        return fail("tet edge " + std::to_string(a) + "-" + std::to_string(b) +
                    " is not an edge of the hex mesh");
      const int he = static_cast<int>(it - t.edge_vertices.begin());
      if (static_cast<bool>(t.edge_boundary[he]) != tm.is_boundary_edge(e))
        return fail("hex edge " + std::to_string(a) + "-" + std::to_string(b) +
                    " changes boundary status");
      expected = t.valence(he);
    }
    if (pa.edges[e].quarter_turns != expected) {
      return fail("edge " + std::to_string(ev[0]) + "-" + std::to_string(ev[1]) + " has " +
                  std::to_string(pa.edges[e].quarter_turns) + " quarter turns, the hex mesh " +
                  std::to_string(expected));
    }
  }
  return true;
}

}  // namespace

Result<InducedMap> induce_seamless_map(const HexMesh& m, const HexTopology& t,
                                       const HexLocator& where) {
  InducedMap im;
  std::vector<int> tet_vertex(m.n_vertices(), -1);
  std::vector<Vec3d> pos;
  pos.reserve(m.n_vertices() + t.n_quads() + m.n_hexes());
  for (int v = 0; v < m.n_vertices(); ++v) {
    if (!t.vertex_used[v]) continue;
    tet_vertex[v] = static_cast<int>(pos.size());
    pos.push_back(m.vertices[v]);
  }
  im.hex_vertex_of.assign(pos.size(), -1);
  for (int v = 0; v < m.n_vertices(); ++v)
    if (tet_vertex[v] >= 0) im.hex_vertex_of[tet_vertex[v]] = v;
  // Centres: the bilinear centre of a quad and the trilinear centre of a hex, moved only where
  // that split has a tet that is not positive (centres.h).
  SplitCentres centres = place_split_centres(m, t);
  im.moved_centres = centres.moved_faces + centres.moved_cells;
  im.face_centre_offset = static_cast<int>(pos.size());
  pos.insert(pos.end(), centres.face.begin(), centres.face.end());
  im.cell_centre_offset = static_cast<int>(pos.size());
  pos.insert(pos.end(), centres.cell.begin(), centres.cell.end());
  im.hex_vertex_of.resize(pos.size(), -1);

  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
  tets.reserve(24 * static_cast<std::size_t>(m.n_hexes()));
  chart.reserve(96 * static_cast<std::size_t>(m.n_hexes()));
  const Vec3Q centre{Rational(1, 2), Rational(1, 2), Rational(1, 2)};
  for (int h = 0; h < m.n_hexes(); ++h) {
    const int cc = im.cell_centre_offset + h;
    for (int f = 0; f < 6; ++f) {
      const int fc = im.face_centre_offset + t.hex_quad[h][f];
      for (int i = 0; i < 4; ++i) {
        // (corner, next corner of the outward cycle, cell centre, face centre) is positive in
        // the cube: the outward cycle's normal points away from the cell centre.
        const int c0 = kHexFace[f][i], c1 = kHexFace[f][(i + 1) % 4];
        const Tet tet{tet_vertex[m.hexes[h][c0]], tet_vertex[m.hexes[h][c1]], cc, fc};
        if (orient3d(pos[tet[0]], pos[tet[1]], pos[tet[2]], pos[tet[3]]) != Sign::Positive) {
          return make_error(
              ErrorCode::InvalidInput,
              where.at(h) + ": tet " + std::to_string(4 * f + i) + " of its 24-tet split (face " +
                  std::to_string(f) +
                  ") is not positive in 3D for any centre found: the hex is too distorted "
                  "to induce a map (exact test)");
        }
        tets.push_back(tet);
        chart.push_back(corner_param(c0));
        chart.push_back(corner_param(c1));
        chart.push_back(centre);
        chart.push_back(face_param(f));
      }
    }
  }
  auto pm = make_param_mesh(std::move(pos), std::move(tets), std::move(chart));
  if (!pm) {
    Error e = pm.error();
    e.message = "induced map: " + e.message;
    return e;
  }
  im.map = std::move(pm).value();
  im.map.source = where.source.empty() ? std::string("hex mesh") : where.source;
  if (auto c = compare_with_hex_mesh(im, t, where); !c) return c.error();
  return im;
}

}  // namespace hexquant
