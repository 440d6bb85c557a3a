// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "param/param.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

Vec3Q q(long a, long b, long c) { return {Rational(a), Rational(b), Rational(c)}; }

// The 5-tet unit cube with the identity chart, optionally with tet 0 re-expressed in another
// chart (rotation + rational translation) so that its four faces carry transitions.
ParamMesh cube(Rotation r = Rotation::identity(), Vec3Q t = {}) {
  std::vector<Vec3d> p = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 1, 1},
                          {1, 0, 0}, {1, 0, 1}, {1, 1, 0}, {1, 1, 1}};
  std::vector<Tet> tets = {{0, 4, 2, 1}, {4, 7, 2, 1}, {1, 7, 2, 3}, {1, 4, 7, 5}, {4, 2, 7, 6}};
  std::vector<Vec3Q> chart;
  for (std::size_t k = 0; k < tets.size(); ++k) {
    for (int v : tets[k]) {
      const Vec3Q x = q(static_cast<long>(p[v][0]), static_cast<long>(p[v][1]),
                        static_cast<long>(p[v][2]));
      chart.push_back(k == 1 ? r.apply(x) + t : x);
    }
  }
  auto pm = make_param_mesh(p, tets, chart);
  EXPECT_TRUE(pm.ok());
  return std::move(pm).value();
}

TEST(Analysis, UnitCube) {
  const ParamMesh pm = cube();
  const ParamAnalysis pa = analyze(pm);
  EXPECT_EQ(pa.inverted_tets, 0);
  EXPECT_EQ(pa.degenerate_tets, 0);
  EXPECT_TRUE(pa.seamless());
  EXPECT_EQ(pa.non_identity_transitions(), 0);
  EXPECT_TRUE(pa.unaligned_boundary_faces.empty());
  EXPECT_EQ(pa.singular_edges.size(), 12u);  // the cube's convex edges
  for (int e : pa.singular_edges) {
    EXPECT_TRUE(pa.edges[e].boundary);
    EXPECT_EQ(pa.edges[e].quarter_turns, 1);
    EXPECT_GE(pa.edges[e].axis, 0);
  }
  int flat = 0;
  for (int e = 0; e < pm.mesh.n_edges(); ++e)
    flat += pa.edges[e].boundary && pa.edges[e].quarter_turns == 2;
  EXPECT_EQ(flat, 6);  // the face diagonals
  EXPECT_EQ(pa.singular_nodes.size(), 8u);
  EXPECT_EQ(pa.singular_links.size(), 12u);
  EXPECT_DOUBLE_EQ(pa.parametric_volume, 1.0);
}

// Re-charting the central tet gives its four faces the same non-identity transition and leaves
// the singular structure unchanged.
TEST(Analysis, TransitionsAreRecoveredExactly) {
  const Rotation r = Rotation::from_index(13);
  const Vec3Q t(Rational(1, 3), Rational(-7, 2), Rational(5));
  const ParamMesh pm = cube(r, t);
  const ParamAnalysis pa = analyze(pm);
  ASSERT_TRUE(pa.seamless());
  EXPECT_EQ(pa.non_identity_transitions(), 4);
  for (int i = 0; i < 4; ++i) {
    const int h = pm.mesh.tet_halfface(1, i);
    // The transition of the neighbour's half-face maps into tet 1's chart.
    const Transition tr = pa.transition(h ^ 1);
    EXPECT_EQ(tr.rotation, r);
    EXPECT_EQ(tr.translation, t);
    EXPECT_TRUE(pa.transition(h).then(tr).is_identity());
  }
  EXPECT_EQ(pa.singular_edges.size(), 12u);
  EXPECT_EQ(pa.singular_nodes.size(), 8u);
}

TEST(Analysis, DetectsNonSeamlessFace) {
  std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Tet> tets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  std::vector<Vec3Q> chart = {q(0, 0, 0), q(1, 0, 0), q(0, 1, 0), q(0, 0, 1),
                              q(0, 0, 0), q(0, 1, 0), q(1, 0, 0), q(0, 0, -1)};
  chart[6] = Vec3Q(Rational(1), Rational(1, 1000000), Rational(0));  // breaks rigidity
  auto pm = make_param_mesh(p, tets, chart);
  ASSERT_TRUE(pm.ok());
  const ParamAnalysis pa = analyze(*pm);
  EXPECT_EQ(pa.non_seamless_faces.size(), 1u);
}

TEST(Analysis, CountsInvertedAndDegenerateTets) {
  HEXQUANT_REQUIRE_DATA();
  const auto pm = load_param_mesh(test::data_path("mc3d-tests/minimal_invalid_charts.hexex"));
  ASSERT_TRUE(pm.ok());
  const ParamAnalysis pa = analyze(*pm);
  EXPECT_EQ(pa.inverted_tets, 1);
  EXPECT_EQ(pa.degenerate_tets, 1);
  EXPECT_EQ(pa.inverted_3d_tets, 0);
}

TEST(Analysis, UnalignedBoundaryOfASingleTet) {
  std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  auto pm = make_param_mesh(p, {{0, 1, 2, 3}}, {q(0, 0, 0), q(1, 0, 0), q(0, 1, 0), q(0, 0, 1)});
  ASSERT_TRUE(pm.ok());
  const ParamAnalysis pa = analyze(*pm);
  EXPECT_EQ(pa.unaligned_boundary_faces.size(), 1u);  // the face x + y + z = 1
  // Edges of the slanted face meet aligned faces at angles that are not multiples of 90 degrees.
  EXPECT_EQ(pa.undecided_edges.size(), 3u);
}

}  // namespace
}  // namespace hexquant
