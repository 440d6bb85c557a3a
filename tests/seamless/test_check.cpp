// SPDX-License-Identifier: MIT
// The exact check of (T), (B), (S), (E), (O): accepts the exact datasets, names each failure.
#include <gtest/gtest.h>

#include "seamless/seamless.h"
#include "seamless/synthetic.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

SeamlessCheck check(const ParamMesh& pm) { return check_truly_seamless(pm, analyze(pm)); }

// Replaces the value of vertex v in every tet that contains it (keeps the map continuous).
void move_vertex(ParamMesh& pm, int v, const Vec3Q& x) {
  for (int t : pm.mesh.vertex_tets(v)) {
    const int i = pm.mesh.local_vertex(t, v);
    pm.chart[4 * t + i] = x;
    pm.chart_d[4 * t + i] = to_double(x);
  }
}

int find_vertex(const ParamMesh& pm, const Vec3Q& x) {
  for (int t = 0; t < pm.mesh.n_tets(); ++t)
    for (int i = 0; i < 4; ++i)
      if (pm.param(t, i) == x) return pm.mesh.tet(t)[i];
  return -1;
}

Vec3Q q3(long a, long b, long c) { return {Rational(a), Rational(b), Rational(c)}; }

TEST(Check, FloatingPointTestMapsAreExactlySeamless) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* name : {"mc3d-tests/hand.hexex", "mc3d-tests/fancy_ring.hexex"}) {
    const auto pm = load_param_mesh(test::data_path(name));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    const SeamlessCheck c = check(*pm);
    EXPECT_TRUE(c.ok()) << name << ": " << c.message();
    EXPECT_EQ(c.message(), "truly seamless");
  }
}

// Also the no-op of sanitization on exact input (one load per file: the files are large).
TEST(Check, EveryExactSampleIsTrulySeamlessAndSanitizeIsANoOp) {
  HEXQUANT_REQUIRE_DATA();
  const auto files = test::sample_files();
  ASSERT_EQ(files.size(), 38u);
  int with_feature_faces = 0;
  for (const auto& rel : files) {
    const auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    with_feature_faces += pm->n_feature_faces_in_file > 0;
    auto r = sanitize(*pm);
    ASSERT_TRUE(r.ok()) << rel << ": " << r.error().message;
    const SeamlessCheck& c = r->report.verification;
    EXPECT_TRUE(c.ok()) << rel << ": " << c.message();
    EXPECT_FALSE(r->report.ran) << rel;
    EXPECT_TRUE(r->report.already_seamless) << rel;
    EXPECT_TRUE(r->mesh.chart == pm->chart) << rel;
  }
  EXPECT_EQ(with_feature_faces, 20);  // the hex-me family: (B) on feature faces, (E) exercised
}

TEST(Check, SyntheticMapsPass) {
  for (int wedges : {3, 4, 5}) EXPECT_TRUE(check(test::wedge_prism(wedges, 2, 2)).ok());
  EXPECT_TRUE(check(test::scramble(test::box_grid(3, 2, 2, 0.1), 0, 11)).ok());
}

TEST(Check, NamesANonSeamlessFace) {
  ParamMesh pm = test::box_grid(2, 2, 2);
  // Move the center vertex in one tet only: the faces of that tet at the center lose (T).
  const int v = find_vertex(pm, q3(1, 1, 1));
  ASSERT_GE(v, 0);
  const int t = pm.mesh.vertex_tets(v)[0];
  pm.chart[4 * t + pm.mesh.local_vertex(t, v)][0] += Rational(1, 1000);
  const SeamlessCheck c = check(pm);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.non_seamless_faces.size(), 3u);  // the three faces of t through the center
  EXPECT_TRUE(c.unaligned_faces.empty());
  for (int f : c.non_seamless_faces) {
    const auto& fv = pm.mesh.face_vertices(f);
    EXPECT_TRUE(fv[0] == v || fv[1] == v || fv[2] == v);
  }
  EXPECT_NE(c.message().find("(T) 3 interior faces"), std::string::npos) << c.message();
}

TEST(Check, NamesAnUnalignedBoundaryFace) {
  ParamMesh pm = test::box_grid(2, 2, 2);
  const int v = find_vertex(pm, q3(1, 1, 0));  // center of the bottom face
  ASSERT_GE(v, 0);
  move_vertex(pm, v, {Rational(1), Rational(1), Rational(1, 1000)});
  const SeamlessCheck c = check(pm);
  EXPECT_TRUE(c.non_seamless_faces.empty());
  ASSERT_FALSE(c.unaligned_faces.empty());
  for (int f : c.unaligned_faces) EXPECT_TRUE(pm.mesh.is_boundary_face(f));
  EXPECT_NE(c.message().find("(B)"), std::string::npos);
}

TEST(Check, NamesAFlippedTet) {
  ParamMesh pm = test::box_grid(1, 1, 1);
  std::swap(pm.chart[0], pm.chart[1]);  // tet 0 turns inside out (and loses (T) on its faces)
  const SeamlessCheck c = check(pm);
  ASSERT_EQ(c.inverted_tets.size(), 1u);
  EXPECT_EQ(c.inverted_tets[0], 0);
  EXPECT_NE(c.message().find("(O) 1 flipped tets (tet 0)"), std::string::npos) << c.message();
}

TEST(Check, NamesAnUnalignedFeatureEdge) {
  ParamMesh pm = test::box_grid(2, 1, 1);
  pm.has_features = true;
  // A face diagonal of the box: not constant in two coordinates.
  const int e = pm.mesh.find_edge(find_vertex(pm, q3(0, 0, 0)), find_vertex(pm, q3(1, 1, 0)));
  ASSERT_GE(e, 0);
  pm.feature_edge[e] = 1;
  const SeamlessCheck c = check(pm);
  ASSERT_EQ(c.unaligned_feature_edges.size(), 1u);
  EXPECT_EQ(c.unaligned_feature_edges[0], e);
  EXPECT_NE(c.message().find("(E) 1 feature edges"), std::string::npos);
  // An axis-aligned feature edge passes.
  pm.feature_edge[e] = 0;
  pm.feature_edge[pm.mesh.find_edge(find_vertex(pm, q3(0, 0, 0)), find_vertex(pm, q3(1, 0, 0)))] = 1;
  EXPECT_TRUE(check(pm).ok());
}

TEST(Check, FeatureFacesMustBeAlignedOnBothSides) {
  ParamMesh pm = test::box_grid(2, 1, 1);
  pm.has_features = true;
  // An interior face on the plane x = 1 is aligned; a diagonal interior face is not.
  int aligned = -1, diagonal = -1;
  for (int f = 0; f < pm.mesh.n_faces(); ++f) {
    if (pm.mesh.is_boundary_face(f)) continue;
    const auto& fv = pm.mesh.face_vertices(f);
    const int t = pm.mesh.halfface_tet(2 * f);
    bool on_plane = true;
    for (int v : fv) on_plane = on_plane && pm.param_of(t, v)[0] == 1;
    (on_plane ? aligned : diagonal) = f;
  }
  ASSERT_GE(aligned, 0);
  ASSERT_GE(diagonal, 0);
  pm.feature_face[aligned] = 1;
  EXPECT_TRUE(check(pm).ok());
  pm.feature_face[diagonal] = 1;
  const SeamlessCheck c = check(pm);
  ASSERT_EQ(c.unaligned_faces.size(), 1u);
  EXPECT_EQ(c.unaligned_faces[0], diagonal);
}

}  // namespace
}  // namespace hexquant
