// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>

#include "core/predicates.h"
#include "mesh/tet_mesh.h"
#include "param/param.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

// Checks every adjacency invariant of the structure on a built mesh.
void check_invariants(const TetMesh& m) {
  for (int t = 0; t < m.n_tets(); ++t) {
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(t, i);
      ASSERT_EQ(m.halfface_tet(h), t);
      ASSERT_EQ(m.halfface_local(h), i);
      const auto hv = m.halfface_vertices(h);
      for (int v : hv) ASSERT_NE(v, m.tet(t)[i]);
      ASSERT_EQ(m.find_face(hv[0], hv[1], hv[2]), h >> 1);
    }
    for (int j = 0; j < 6; ++j) {
      const int e = m.tet_edge(t, j);
      const auto ts = m.edge_tets(e);
      ASSERT_NE(std::find(ts.begin(), ts.end(), t), ts.end());
    }
  }
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!m.is_boundary_face(f)) {
      const auto a = m.halfface_vertices(2 * f), b = m.halfface_vertices(2 * f + 1);
      // Opposite half-faces carry opposite orientations.
      const bool reversed = (a[0] == b[0] && a[1] == b[2]) || (a[0] == b[1] && a[1] == b[0]) ||
                            (a[0] == b[2] && a[1] == b[1]);
      ASSERT_TRUE(reversed);
    }
  }
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto ts = m.edge_tets(e);
    const auto fs = m.edge_faces(e);
    const int n = static_cast<int>(ts.size());
    ASSERT_EQ(static_cast<int>(fs.size()), m.is_boundary_edge(e) ? n + 1 : n);
    for (int k = 0; k < n; ++k) {
      const int f_in = fs[k], f_out = fs[(k + 1) % fs.size()];
      for (int f : {f_in, f_out}) {
        ASSERT_TRUE(m.halfface_tet(2 * f) == ts[k] || m.halfface_tet(2 * f + 1) == ts[k]);
      }
    }
    if (m.is_boundary_edge(e)) {
      ASSERT_TRUE(m.is_boundary_face(fs.front()));
      ASSERT_TRUE(m.is_boundary_face(fs.back()));
    }
  }
}

TEST(TetMesh, MinimalCube) {
  HEXQUANT_REQUIRE_DATA();
  const auto pm = load_param_mesh(test::data_path("mc3d-tests/minimal.hexex"));
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  const TetMesh& m = pm->mesh;
  EXPECT_EQ(m.n_vertices(), 8);
  EXPECT_EQ(m.n_tets(), 5);
  EXPECT_EQ(m.n_faces(), 16);
  EXPECT_EQ(m.n_edges(), 18);
  EXPECT_EQ(m.n_boundary_faces(), 12);
  EXPECT_EQ(m.n_vertices() - m.n_edges() + m.n_faces() - m.n_tets(), 1);  // a ball
  check_invariants(m);
  // The central tet (4 7 2 1) has no boundary face; its edges are all on the boundary.
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(m.is_boundary_face(m.tet_face(1, i)));
}

// Counter-clockwise order: with positive tets, consecutive wing vectors turn positively.
TEST(TetMesh, EdgeTetsAreCounterClockwise) {
  HEXQUANT_REQUIRE_DATA();
  const auto pm = load_param_mesh(test::data_path("mc3d-samples/hex-me/s01c_cube_MC.hexex"));
  ASSERT_TRUE(pm.ok());
  const TetMesh& m = pm->mesh;
  check_invariants(m);
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto [a, b] = m.edge_vertices(e);
    const auto ts = m.edge_tets(e);
    const auto fs = m.edge_faces(e);
    for (std::size_t k = 0; k < ts.size(); ++k) {
      auto third = [&](int f) {
        for (int v : m.face_vertices(f))
          if (v != a && v != b) return v;
        return -1;
      };
      const int x = third(fs[k]), y = third(fs[(k + 1) % fs.size()]);
      ASSERT_EQ(orient3d(m.position(a), m.position(b), m.position(x), m.position(y)),
                Sign::Positive);
    }
  }
}

std::vector<Vec3d> unit_points() {
  return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {-1, 0, 0}};
}

TEST(TetMesh, RejectsNonManifoldFace) {
  // Three tets on face (0,1,2).
  auto r = TetMesh::build(unit_points(), {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 2, 1, 5}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("faces shared by more than two tets"), std::string::npos)
      << r.error().message;
}

TEST(TetMesh, RejectsInconsistentOrientation) {
  auto r = TetMesh::build(unit_points(), {{0, 1, 2, 3}, {0, 1, 2, 4}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("induce the same orientation"), std::string::npos)
      << r.error().message;
}

TEST(TetMesh, RejectsDuplicateTets) {
  auto r = TetMesh::build(unit_points(), {{0, 1, 2, 3}, {0, 2, 1, 3}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("duplicate tets"), std::string::npos) << r.error().message;
}

TEST(TetMesh, RejectsNonManifoldVertex) {
  // Two tets touching only at vertex 0.
  std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0},
                          {0, 0, -1}};
  auto r = TetMesh::build(p, {{0, 1, 2, 3}, {0, 4, 6, 5}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("non-manifold vertices"), std::string::npos)
      << r.error().message;
}

TEST(TetMesh, RejectsNonManifoldEdge) {
  // Two tets sharing only edge (0,1).
  std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}, {0, 0, -1}};
  auto r = TetMesh::build(p, {{0, 1, 2, 3}, {0, 1, 4, 5}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("non-manifold edges"), std::string::npos) << r.error().message;
}

TEST(TetMesh, ReportsUnusedVertices) {
  auto r = TetMesh::build(unit_points(), {{0, 1, 2, 3}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->n_unused_vertices(), 2);
  EXPECT_EQ(r->find_edge(3, 0), r->find_edge(0, 3));
  EXPECT_EQ(r->find_face(4, 0, 1), -1);
}

}  // namespace
}  // namespace hexquant
