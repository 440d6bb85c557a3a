// SPDX-License-Identifier: MIT
// The path-constraint text format: round trip, and file:line errors for malformed input.
#include <gtest/gtest.h>

#include "igm/fixtures.h"
#include "igm/igm.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

PathConstraintSet sample_set() {
  test::BoxSpec spec;
  const ParamMesh pm = test::make_box(spec);
  PathConstraintSet s;
  s.hexes = 12;
  s.scale = 2.25;
  s.root_vertex = 0;
  s.root_tet = test::tet_with_vertex(pm.mesh, 0);
  const int corner = test::box_vertex(spec, spec.nx, spec.ny, 0);
  s.constraints.push_back(test::make_constraint(pm.mesh, 0, s.root_tet, corner,
                                                test::tet_with_vertex(pm.mesh, corner),
                                                Vec3i(3, -2, 0), {true, true, false}));
  PathConstraint same;
  same.vertex_from = same.vertex_to = 0;
  same.tet_from = same.tet_to = s.root_tet;
  same.offset = Vec3i(0, 0, 0);
  s.constraints.push_back(same);
  return s;
}

TEST(PathConstraintFile, RoundTrip) {
  const PathConstraintSet s = sample_set();
  const std::string path = test::temp_dir() + "/c.txt";
  ASSERT_TRUE(write_path_constraints(path, s).ok());
  auto r = read_path_constraints(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->hexes, 12);
  EXPECT_EQ(r->scale, 2.25);
  EXPECT_EQ(r->root_vertex, s.root_vertex);
  EXPECT_EQ(r->root_tet, s.root_tet);
  ASSERT_EQ(r->constraints.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const PathConstraint &a = s.constraints[i], &b = r->constraints[i];
    EXPECT_EQ(a.vertex_from, b.vertex_from);
    EXPECT_EQ(a.tet_from, b.tet_from);
    EXPECT_EQ(a.vertex_to, b.vertex_to);
    EXPECT_EQ(a.tet_to, b.tet_to);
    EXPECT_EQ(a.halffaces, b.halffaces);
    EXPECT_EQ(a.constrained, b.constrained);
    for (int k = 0; k < 3; ++k)
      if (a.constrained[k]) {
        EXPECT_EQ(a.offset[k], b.offset[k]);
      }
  }
  EXPECT_FALSE(r->constraints[0].constrained[2]);
  EXPECT_EQ(format_path_constraints(*r), format_path_constraints(s));
}

TEST(PathConstraintFile, MalformedInputNamesTheLine) {
  const std::string head =
      "hexquant-path-constraints 1\nhexes 4\nscale 1.5\nroot 0 0\nconstraints 1\n";
  struct Case {
    std::string text;
    int line;
  };
  const Case cases[] = {
      {"not-a-constraint-file 1\n", 1},
      {"hexquant-path-constraints 2\n", 1},
      {"hexquant-path-constraints 1\nhexes four\n", 2},
      {"hexquant-path-constraints 1\nhexes 4\nscale -1\n", 3},
      {head + "0 0 1 0 1 x 0 0\n", 6},
      {head + "0 0 1 0 1 2 3 2 5\n", 6},  // truncated: 2 half-faces announced, 1 given
      {head + "0 0 1 0 1 2 3 0\n# comment\n7\n", 8},
      {head + "0 -1 1 0 1 2 3 0\n", 6},
  };
  for (const Case& c : cases) {
    auto r = parse_path_constraints(c.text, "f.txt");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().code, ErrorCode::MalformedInput);
    EXPECT_EQ(r.error().message.rfind("f.txt:" + std::to_string(c.line) + ":", 0), 0u)
        << r.error().message;
  }
  EXPECT_EQ(read_path_constraints("/nonexistent/c.txt").error().code, ErrorCode::Io);
}

TEST(PathConstraintFile, ValidationAgainstTheMesh) {
  test::BoxSpec spec;
  const ParamMesh pm = test::make_box(spec);
  PathConstraintSet s = sample_set();
  EXPECT_TRUE(validate_path_constraints(pm, s).ok());
  PathConstraintSet bad_root = s;
  bad_root.root_vertex = pm.mesh.n_vertices() - 1;
  EXPECT_FALSE(validate_path_constraints(pm, bad_root).ok());
  PathConstraintSet bad_path = s;
  bad_path.constraints[0].halffaces[0] ^= 1;  // the other side of the first face
  auto r = validate_path_constraints(pm, bad_path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("path constraint 0"), std::string::npos);
  PathConstraintSet bad_vertex = s;
  bad_vertex.constraints[1].vertex_to = pm.mesh.n_vertices() - 1;
  EXPECT_FALSE(validate_path_constraints(pm, bad_vertex).ok());
}

// The scale fitted to the offsets: exact when the offsets are s times the input displacements;
// a short component rounded up moves it only by its share of the squared displacements, while
// cbrt(hexes / V) would follow the hex count.
TEST(PathConstraintFile, RealizedScaleFitsTheOffsets) {
  test::BoxSpec spec;  // [0, 3/2] x [0, 1] x [0, 6/5]: the corner (3, 2, 0) is at (3/2, 1, 0)
  const ParamMesh pm = test::make_box(spec);
  const ParamAnalysis pa = analyze(pm);
  PathConstraintSet s = sample_set();
  s.constraints[0].offset = Vec3i(3, 2, 0);  // exactly 2 x (3/2, 1)
  EXPECT_DOUBLE_EQ(realized_scale(pm, pa, s), 2.0);
  s.constraints[0].offset = Vec3i(3, 3, 0);  // the short component rounded up
  EXPECT_NEAR(realized_scale(pm, pa, s), (3 * 1.5 + 3 * 1.0) / (1.5 * 1.5 + 1.0), 1e-12);
  s.constraints.erase(s.constraints.begin());  // only the zero-length constraint is left
  EXPECT_EQ(realized_scale(pm, pa, s), 0.0);
}

}  // namespace
}  // namespace hexquant
