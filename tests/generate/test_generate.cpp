// SPDX-License-Identifier: MIT
// Every generator: the exact analysis reports the structure the construction promises, before and
// after scrambling the charts; walls define the promised motorcycle complex; files round-trip.
#include <gtest/gtest.h>

#include "core/predicates.h"
#include "generate/generate.h"
#include "generate/generate_checks.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

struct Case {
  std::string label;
  GenerateOptions options;
};

GenerateOptions shape(ShapeKind kind, int resolution, int valence = 3) {
  GenerateOptions o;
  o.shape = kind;
  o.resolution = resolution;
  o.prism_valence = valence;
  return o;
}

std::vector<IntBox> l_shape() { return {{{0, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {1, 2, 1}}}; }

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"box r1", shape(ShapeKind::Box, 1)});
  c.push_back({"box r3", shape(ShapeKind::Box, 3)});
  {
    GenerateOptions o = shape(ShapeKind::Box, 2);
    o.extents = {Rational(17, 5), Rational(11, 5), Rational(17, 10)};
    c.push_back({"box 3.4x2.2x1.7 r2", o});
  }
  for (int r : {1, 2}) {
    GenerateOptions o = shape(ShapeKind::Polycube, r);
    o.boxes = l_shape();
    c.push_back({"L polycube r" + std::to_string(r), o});
  }
  {
    // A staircase with a concave corner where three boxes meet, and a box on top.
    GenerateOptions o = shape(ShapeKind::Polycube, 1);
    o.boxes = {{{0, 0, 0}, {3, 3, 1}}, {{0, 0, 1}, {2, 2, 2}}, {{0, 0, 2}, {1, 1, 3}},
               {{1, 2, 1}, {3, 3, 3}}};
    c.push_back({"staircase polycube", o});
  }
  for (std::uint64_t seed : {1u, 2u, 5u}) {
    GenerateOptions o = shape(ShapeKind::Polycube, 1);
    o.random_boxes = 6;
    o.seed = seed;
    c.push_back({"random polycube seed " + std::to_string(seed), o});
  }
  for (int k : {3, 5, 6})
    for (int r : {1, 2}) c.push_back({"prism-" + std::to_string(k) + " r" + std::to_string(r),
                                      shape(ShapeKind::Prism, r, k)});
  for (int segments : {3, 8})
    for (int r : {1, 2}) {
      GenerateOptions o = shape(ShapeKind::Ring, r);
      o.ring_segments = segments;
      c.push_back({"ring " + std::to_string(segments) + " r" + std::to_string(r), o});
    }
  return c;
}

void expect_structure(const GeneratedShape& g, const std::string& label) {
  const ParamMesh& pm = g.mesh;
  const ParamAnalysis pa = analyze(pm);
  const ExpectedStructure& e = g.expected;
  EXPECT_EQ(pa.inverted_tets, 0) << label;
  EXPECT_EQ(pa.degenerate_tets, 0) << label;
  EXPECT_EQ(pa.inverted_3d_tets, 0) << label;
  EXPECT_EQ(pa.degenerate_3d_tets, 0) << label;
  EXPECT_TRUE(pa.seamless()) << label;
  EXPECT_TRUE(pa.unaligned_boundary_faces.empty()) << label;
  EXPECT_TRUE(pa.unaligned_singular_edges.empty()) << label;
  EXPECT_TRUE(pa.undecided_edges.empty()) << label;
  const test::SingularCounts s = test::singular_counts(pa);
  EXPECT_EQ(s.interior, e.interior_singular_edges_by_quarter_turns) << label;
  EXPECT_EQ(s.boundary, e.boundary_singular_edges_by_quarter_turns) << label;
  EXPECT_EQ(static_cast<int>(pa.singular_nodes.size()), e.singular_nodes) << label;
  EXPECT_EQ(static_cast<int>(pa.singular_links.size()), e.singular_links) << label;
  EXPECT_EQ(test::exact_parametric_volume(pm), e.parametric_volume_exact) << label;
  EXPECT_EQ(e.parametric_volume, e.parametric_volume_exact.get_d()) << label;
}

TEST(Generate, AnalysisMatchesTheConstruction) {
  for (const Case& c : cases()) {
    auto g = generate(c.options);
    ASSERT_TRUE(g.ok()) << c.label << ": " << g.error().message;
    expect_structure(*g, c.label);
    EXPECT_EQ(analyze(g->mesh).non_identity_transitions() > 0,
              c.options.shape == ShapeKind::Prism || c.options.shape == ShapeKind::Ring)
        << c.label;
  }
}

TEST(Generate, ScramblingKeepsTheStructure) {
  for (const Case& c : cases()) {
    for (std::uint64_t seed : {1u, 17u, 123456789u}) {
      GenerateOptions o = c.options;
      o.scramble = true;
      o.scramble_seed = seed;
      auto g = generate(o);
      const std::string label = c.label + " scramble " + std::to_string(seed);
      ASSERT_TRUE(g.ok()) << label << ": " << g.error().message;
      expect_structure(*g, label);
      EXPECT_GT(analyze(g->mesh).non_identity_transitions(), 0) << label;
    }
  }
}

// The structure counts independent of the construction's own claims, for hand-checked shapes.
TEST(Generate, HandCountedStructure) {
  struct Want {
    GenerateOptions o;
    int interior_q, interior_n, convex, concave, nodes, links;
  };
  GenerateOptions l = shape(ShapeKind::Polycube, 2);
  l.boxes = l_shape();
  const std::vector<Want> wants = {
      {shape(ShapeKind::Box, 2), 0, 0, 24, 0, 8, 12},
      // L: 8 + 8 convex top/bottom unit edges, 5 convex and 1 concave vertical (x2 at r2).
      {l, 0, 0, 42, 2, 12, 18},
      {shape(ShapeKind::Prism, 1, 3), 3, 1, 15, 0, 8, 10},
      {shape(ShapeKind::Prism, 2, 5), 5, 2, 50, 0, 12, 16},
      {shape(ShapeKind::Ring, 1), 0, 0, 32, 0, 0, 4},
  };
  for (const Want& w : wants) {
    auto g = generate(w.o);
    ASSERT_TRUE(g.ok()) << g.error().message;
    const ParamAnalysis pa = analyze(g->mesh);
    const test::SingularCounts s = test::singular_counts(pa);
    if (w.interior_n) {
      EXPECT_EQ(s.interior, (std::map<int, int>{{w.interior_q, w.interior_n}})) << g->name;
    } else {
      EXPECT_TRUE(s.interior.empty()) << g->name;
    }
    std::map<int, int> boundary = {{1, w.convex}};
    if (w.concave) boundary[3] = w.concave;
    EXPECT_EQ(s.boundary, boundary) << g->name;
    EXPECT_EQ(static_cast<int>(pa.singular_nodes.size()), w.nodes) << g->name;
    EXPECT_EQ(static_cast<int>(pa.singular_links.size()), w.links) << g->name;
  }
}

TEST(Generate, WallsDefineTheExpectedComplex) {
  for (Case c : cases()) {
    c.options.walls = true;
    for (bool scramble : {false, true}) {
      c.options.scramble = scramble;
      c.options.scramble_seed = 99;
      auto g = generate(c.options);
      ASSERT_TRUE(g.ok()) << c.label << ": " << g.error().message;
      const ParamMesh& pm = g->mesh;
      const ExpectedStructure& e = g->expected;
      ASSERT_TRUE(pm.has_walls);
      EXPECT_EQ(pm.n_walls(), e.wall_faces) << c.label;
      for (int f = 0; f < pm.mesh.n_faces(); ++f) {
        if (pm.mesh.is_boundary_face(f)) {
          ASSERT_TRUE(pm.wall_face[f]) << c.label;
        }
      }
      const test::WallComplex w = test::wall_complex(pm, analyze(pm));
      if (c.options.shape == ShapeKind::Ring) {
        EXPECT_EQ(w.blocks, 1) << c.label;  // the toroidal block
        EXPECT_EQ(e.mc_blocks, -1);
        EXPECT_EQ(e.mc_patches, -1);
        continue;
      }
      EXPECT_EQ(w.blocks, e.mc_blocks) << c.label;
      EXPECT_EQ(w.patches, e.mc_patches) << c.label;
      EXPECT_EQ(w.arcs, e.mc_arcs) << c.label;
      EXPECT_EQ(w.nodes, e.mc_nodes) << c.label;
      // A ball: V - E + F - C = 1.
      EXPECT_EQ(e.mc_nodes - e.mc_arcs + e.mc_patches - e.mc_blocks, 1) << c.label;
    }
  }
}

TEST(Generate, WallComplexCountsOfTheBrief) {
  struct Want {
    GenerateOptions o;
    int blocks, patches, arcs, nodes, regions;
  };
  GenerateOptions l = shape(ShapeKind::Polycube, 1);
  l.boxes = l_shape();
  const std::vector<Want> wants = {{shape(ShapeKind::Box, 2), 1, 6, 12, 8, 6},
                                   {l, 3, 16, 28, 16, 8},
                                   {shape(ShapeKind::Prism, 2, 3), 3, 15, 25, 14, 5},
                                   {shape(ShapeKind::Prism, 1, 5), 5, 25, 41, 22, 7}};
  for (Want w : wants) {
    w.o.walls = true;
    auto g = generate(w.o);
    ASSERT_TRUE(g.ok()) << g.error().message;
    const ExpectedStructure& e = g->expected;
    EXPECT_EQ(e.mc_blocks, w.blocks) << g->name;
    EXPECT_EQ(e.mc_patches, w.patches) << g->name;
    EXPECT_EQ(e.mc_arcs, w.arcs) << g->name;
    EXPECT_EQ(e.mc_nodes, w.nodes) << g->name;
    EXPECT_EQ(e.boundary_regions, w.regions) << g->name;
  }
}

TEST(Generate, BoxWallsAreExactlyTheBoundary) {
  GenerateOptions o = shape(ShapeKind::Box, 2);
  o.walls = true;
  auto g = generate(o);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->mesh.n_walls(), g->mesh.mesh.n_boundary_faces());
  EXPECT_EQ(g->mesh.n_walls(), 6 * 2 * 2 * 2);
}

// Polycube walls lie on the planes through the box coordinates, and cover them inside the union.
TEST(Generate, PolycubeWallsLieOnTheDefiningGrid) {
  GenerateOptions o = shape(ShapeKind::Polycube, 2);
  o.boxes = l_shape();
  o.walls = true;
  auto g = generate(o);
  ASSERT_TRUE(g.ok());
  const TetMesh& m = g->mesh.mesh;
  int on_planes = 0;
  for (int f = 0; f < m.n_faces(); ++f) {
    const auto& v = m.face_vertices(f);
    bool on_plane = false;
    for (int a = 0; a < 3; ++a) {
      const double x = m.position(v[0])[a];
      on_plane = on_plane || (x == std::floor(x) && m.position(v[1])[a] == x &&
                              m.position(v[2])[a] == x);
    }
    EXPECT_EQ(on_plane, g->mesh.wall_face[f] != 0) << "face " << f;
    on_planes += on_plane;
  }
  // 16 unit grid faces, 2 * 2 * 2 tet faces each.
  EXPECT_EQ(on_planes, 16 * 8);
}

TEST(Generate, JitterMovesOnlyInteriorVerticesIn3D) {
  for (ShapeKind k : {ShapeKind::Box, ShapeKind::Prism, ShapeKind::Ring}) {
    GenerateOptions o = shape(k, 3, 5);
    auto plain = generate(o);
    o.jitter = 0.4;
    o.seed = 11;
    auto moved = generate(o);
    ASSERT_TRUE(plain.ok() && moved.ok());
    const TetMesh& a = plain->mesh.mesh;
    const TetMesh& b = moved->mesh.mesh;
    ASSERT_EQ(a.tets(), b.tets());
    EXPECT_TRUE(plain->mesh.chart == moved->mesh.chart);  // parametrization untouched, exactly
    EXPECT_GT(moved->jittered_vertices, 0);
    int differ = 0;
    for (int v = 0; v < a.n_vertices(); ++v) {
      const bool same = a.position(v) == b.position(v);
      if (a.is_boundary_vertex(v)) {
        EXPECT_TRUE(same);
      }
      differ += !same;
    }
    EXPECT_EQ(differ, moved->jittered_vertices);
    expect_structure(*moved, moved->name + " jittered");
    // Deterministic from the seed.
    auto again = generate(o);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->mesh.mesh.positions(), b.positions());
  }
}

TEST(Generate, RandomPolycubesAreDeterministicBalls) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    GenerateOptions o = shape(ShapeKind::Polycube, 1);
    o.random_boxes = 7;
    o.seed = seed;
    o.walls = true;
    auto g = generate(o);
    ASSERT_TRUE(g.ok()) << g.error().message;
    EXPECT_EQ(g->boxes.size(), 7u);
    const ExpectedStructure& e = g->expected;
    EXPECT_EQ(e.mc_nodes - e.mc_arcs + e.mc_patches - e.mc_blocks, 1);
    // The tet mesh is a ball too: Euler characteristic 1 and a connected boundary surface.
    const TetMesh& m = g->mesh.mesh;
    EXPECT_EQ(m.n_vertices() - m.n_edges() + m.n_faces() - m.n_tets(), 1);
    std::vector<int> parent(m.n_faces());
    for (int f = 0; f < m.n_faces(); ++f) parent[f] = f;
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (int ed = 0; ed < m.n_edges(); ++ed) {
      if (!m.is_boundary_edge(ed)) continue;
      const auto faces = m.edge_faces(ed);
      parent[find(faces.front())] = find(faces.back());
    }
    int surfaces = 0;
    for (int f = 0; f < m.n_faces(); ++f) surfaces += m.is_boundary_face(f) && find(f) == f;
    EXPECT_EQ(surfaces, 1);
    auto again = generate(o);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->boxes, g->boxes);
  }
}

TEST(Generate, RejectsNonManifoldAndDisconnectedPolycubes) {
  struct Bad {
    std::vector<IntBox> boxes;
    std::string message;
  };
  const std::vector<Bad> bad = {
      // Cells (0,0,0) and (1,1,0) meet only along an edge, joined through the layer above.
      {{{{0, 0, 0}, {1, 1, 2}}, {{1, 1, 0}, {2, 2, 2}}, {{0, 1, 1}, {1, 2, 2}}}, "grid edge"},
      // Cells (0,0,0) and (1,1,1) meet only at a vertex, joined far from it.
      {{{{0, 0, 0}, {1, 1, 1}}, {{-1, 0, 0}, {0, 1, 3}}, {{0, 0, 2}, {2, 1, 3}}, {{1, 1, 1}, {2, 2, 3}}},
       "grid vertex (1,1,1)"},
      {{{{0, 0, 0}, {1, 1, 1}}, {{2, 0, 0}, {3, 1, 1}}}, "face-connected"},
  };
  for (const Bad& b : bad) {
    GenerateOptions o = shape(ShapeKind::Polycube, 1);
    o.boxes = b.boxes;
    auto g = generate(o);
    ASSERT_FALSE(g.ok()) << format_boxes(b.boxes);
    EXPECT_EQ(g.error().code, ErrorCode::Usage);
    EXPECT_NE(g.error().message.find(b.message), std::string::npos) << g.error().message;
  }
}

TEST(Generate, OptionParsingAndValidation) {
  int k = 0;
  EXPECT_TRUE(parse_shape("prism-5", k).ok());
  EXPECT_EQ(k, 5);
  EXPECT_FALSE(parse_shape("prism-4", k).ok());
  EXPECT_FALSE(parse_shape("prism-", k).ok());
  EXPECT_FALSE(parse_shape("sphere", k).ok());
  auto boxes = parse_boxes("0,0,0,2,1,1; 0,1,0,1,2,1");
  ASSERT_TRUE(boxes.ok());
  EXPECT_EQ(*boxes, l_shape());
  EXPECT_EQ(format_boxes(*boxes), "0,0,0,2,1,1;0,1,0,1,2,1");
  for (const char* s : {"", "1,2,3", "0,0,0,1,1,1,1", "0,0,0,0,1,1", "a,0,0,1,1,1", "0,0,0,1,1,1;x"})
    EXPECT_FALSE(parse_boxes(s).ok()) << s;
  GenerateOptions o;
  o.resolution = 0;
  EXPECT_FALSE(validate(o).ok());
  o.resolution = 1;
  o.jitter = 0.7;
  EXPECT_FALSE(validate(o).ok());
  o.jitter = 0;
  o.extents[1] = Rational(-1);
  EXPECT_FALSE(validate(o).ok());
  o = shape(ShapeKind::Box, 400);
  EXPECT_FALSE(validate(o).ok());  // 3.84e8 tets
  o = shape(ShapeKind::Polycube, 1);
  EXPECT_FALSE(validate(o).ok());  // neither boxes nor --random
  o = shape(ShapeKind::Ring, 1);
  o.ring_segments = 2;
  EXPECT_FALSE(validate(o).ok());
}

TEST(Generate, FilesRoundTripExactly) {
  const std::string dir = test::temp_dir();
  for (Case c : cases()) {
    c.options.walls = true;
    c.options.scramble = true;
    c.options.scramble_seed = 5;
    auto g = generate(c.options);
    ASSERT_TRUE(g.ok());
    const std::string path = dir + "/rt.hexex";
    ASSERT_TRUE(write_hexex(path, to_hexex(g->mesh)).ok());
    auto back = load_param_mesh(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->mesh.positions(), g->mesh.mesh.positions()) << c.label;
    EXPECT_EQ(back->mesh.tets(), g->mesh.mesh.tets()) << c.label;
    EXPECT_TRUE(back->chart == g->mesh.chart) << c.label;
    EXPECT_EQ(back->wall_face, g->mesh.wall_face) << c.label;
    EXPECT_TRUE(back->rational_tokens);
  }
}

}  // namespace
}  // namespace hexquant
