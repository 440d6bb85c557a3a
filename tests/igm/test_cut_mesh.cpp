// SPDX-License-Identifier: MIT
// The cut mesh: re-charting leaves a minimal cut on the generated inputs, pieces group the cut,
// and vertex copies split exactly the stars the cut passes through.
#include <gtest/gtest.h>

#include "igm/cut_mesh.h"
#include "igm/fixtures.h"

namespace hexquant::igm {
namespace {

// Every working-chart transition is the identity except on the cut, where it is the piece's.
void expect_consistent(const ParamMesh& pm, const ParamAnalysis& pa, const CutMesh& cut) {
  const TetMesh& m = pm.mesh;
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f)) continue;
    const int t0 = m.halfface_tet(2 * f), t1 = m.halfface_tet(2 * f + 1);
    const Transition w =
        cut.chart_map[t0].inverse().then(pa.transition(2 * f)).then(cut.chart_map[t1]);
    if (cut.face_piece[f] < 0) {
      EXPECT_TRUE(w.is_identity()) << "face " << f;
    } else {
      const Transition& p = cut.piece_transition[cut.face_piece[f]];
      EXPECT_EQ(cut.face_source[f] == 0 ? w : w.inverse(), p) << "face " << f;
    }
  }
  // Corners of one region carry the same working parameter.
  std::vector<Vec3Q> value(cut.n_regions());
  std::vector<char> seen(cut.n_regions(), 0);
  for (int t = 0; t < m.n_tets(); ++t)
    for (int i = 0; i < 4; ++i) {
      const int r = cut.region(t, i);
      const Vec3Q x = cut.working_param(pm, t, i);
      if (!seen[r]) {
        seen[r] = 1;
        value[r] = x;
      }
      EXPECT_EQ(value[r], x);
      EXPECT_EQ(cut.region_vertex[r], m.tet(t)[i]);
    }
}

TEST(CutMesh, ScrambledBoxHasNoCut) {
  const ParamMesh pm = test::scramble_charts(test::make_box({}), 2);
  const ParamAnalysis pa = analyze(pm);
  ASSERT_GT(pa.non_identity_transitions(), 0);
  const CutMesh cut = build_cut_mesh(pm, pa);
  EXPECT_EQ(cut.cut_transition.size(), 0u);
  EXPECT_EQ(cut.n_regions(), pm.mesh.n_vertices());
  expect_consistent(pm, pa, cut);
}

TEST(CutMesh, PrismIsCutAlongOneSpoke) {
  test::PrismSpec spec;  // k = 3, n = 2, m = 2
  const test::Prism p = test::make_prism(spec);
  const ParamAnalysis pa = analyze(p.pm);
  const CutMesh cut = build_cut_mesh(p.pm, pa);
  // The wedges are identity components joined in a cycle; a spanning tree leaves one spoke:
  // n * m squares of two triangles, one piece; its vertices off the axis get a second copy.
  EXPECT_EQ(cut.cut_transition.size(), static_cast<std::size_t>(2 * spec.n * spec.m));
  EXPECT_EQ(cut.n_pieces(), 1);
  EXPECT_EQ(cut.n_regions(), p.pm.mesh.n_vertices() + spec.n * (spec.m + 1));
  expect_consistent(p.pm, pa, cut);
  const Transition& t = cut.piece_transition[0];
  EXPECT_EQ(t.rotation.order(), 4);  // a quarter turn about the axis
  EXPECT_EQ(t.rotation.coordinate_axis(), 2);
}

TEST(CutMesh, RingKeepsItsSeam) {
  const test::Ring g = test::make_ring(6, 2, 3, Rational(5, 2), Rational(1), Rational(1));
  const ParamAnalysis pa = analyze(g.pm);
  const CutMesh cut = build_cut_mesh(g.pm, pa);
  EXPECT_EQ(cut.cut_transition.size(), static_cast<std::size_t>(2 * g.ny * g.nz));
  EXPECT_EQ(cut.n_pieces(), 1);
  EXPECT_EQ(cut.n_regions(), g.pm.mesh.n_vertices() + (g.ny + 1) * (g.nz + 1));
  expect_consistent(g.pm, pa, cut);
  EXPECT_TRUE(cut.piece_transition[0].rotation.is_identity());
  EXPECT_EQ(abs(cut.piece_transition[0].translation[0]), Rational(5, 2));
}

}  // namespace
}  // namespace hexquant::igm
