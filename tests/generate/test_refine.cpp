// SPDX-License-Identifier: MIT
// refine(): tets x8, singular edges x2, nodes and links unchanged, exact parametric volume, walls
// x4, features carried, every tet positive, seamless.
#include <gtest/gtest.h>

#include "generate/generate.h"
#include "generate/generate_checks.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

const char* kCylinder =
    "mc3d-samples/metamesh-guided-hexalab/"
    "2017_-_Explicit_Cylindrical_Maps_for_General_Tubular_Shapes_cylinder_grid_MC.hexex";

void expect_refined(const ParamMesh& in, const ParamMesh& out, int levels, const std::string& label) {
  const ParamAnalysis a = analyze(in), b = analyze(out);
  const int e = 1 << levels, f = e * e, t = f * e;
  EXPECT_EQ(out.mesh.n_tets(), t * in.mesh.n_tets()) << label;
  EXPECT_EQ(b.inverted_tets, 0) << label;
  EXPECT_EQ(b.degenerate_tets, 0) << label;
  EXPECT_EQ(b.inverted_3d_tets, t * a.inverted_3d_tets) << label;
  EXPECT_EQ(b.degenerate_3d_tets, t * a.degenerate_3d_tets) << label;
  EXPECT_TRUE(b.seamless()) << label;
  EXPECT_TRUE(b.unaligned_boundary_faces.empty()) << label;
  EXPECT_TRUE(b.undecided_edges.empty()) << label;
  const test::SingularCounts sa = test::singular_counts(a), sb = test::singular_counts(b);
  auto scaled = [e](std::map<int, int> m) {
    for (auto& [q, n] : m) n *= e;
    return m;
  };
  EXPECT_EQ(sb.interior, scaled(sa.interior)) << label;
  EXPECT_EQ(sb.boundary, scaled(sa.boundary)) << label;
  EXPECT_EQ(b.singular_nodes.size(), a.singular_nodes.size()) << label;
  EXPECT_EQ(b.singular_links.size(), a.singular_links.size()) << label;
  EXPECT_EQ(test::exact_parametric_volume(out), test::exact_parametric_volume(in)) << label;
  EXPECT_EQ(out.has_walls, in.has_walls);
  if (in.has_walls) {
    EXPECT_EQ(out.n_walls(), f * in.n_walls()) << label;
    // Wall children keep separating the same blocks.
    EXPECT_EQ(test::wall_complex(out, b).blocks, test::wall_complex(in, a).blocks) << label;
  }
  // Transitions are those of the parents: as many non-identity faces per parent face.
  EXPECT_EQ(b.non_identity_transitions(), f * a.non_identity_transitions()) << label;
}

TEST(Refine, GeneratedShapes) {
  for (ShapeKind k : {ShapeKind::Prism, ShapeKind::Polycube, ShapeKind::Ring}) {
    GenerateOptions o;
    o.shape = k;
    o.boxes = {{{0, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {1, 2, 1}}};
    o.ring_segments = 4;
    o.walls = true;
    o.scramble = true;
    o.scramble_seed = 3;
    o.jitter = 0.2;
    o.resolution = 2;
    auto g = generate(o);
    ASSERT_TRUE(g.ok()) << g.error().message;
    for (int levels : {1, 2}) {
      RefineStats stats;
      auto r = refine(g->mesh, levels, &stats);
      ASSERT_TRUE(r.ok()) << r.error().message;
      EXPECT_EQ(stats.tets_in, g->mesh.mesh.n_tets());
      EXPECT_EQ(stats.children_non_positive_3d, 0);
      expect_refined(g->mesh, *r, levels, g->name + " levels " + std::to_string(levels));
      // The construction's promises still hold, with edges doubled per level.
      const test::WallComplex w = test::wall_complex(*r, analyze(*r));
      if (k != ShapeKind::Ring) {
        EXPECT_EQ(w.patches, g->expected.mc_patches);
        EXPECT_EQ(w.arcs, g->expected.mc_arcs);
        EXPECT_EQ(w.nodes, g->expected.mc_nodes);
      }
    }
  }
}

TEST(Refine, ZeroLevelsIsTheIdentity) {
  GenerateOptions o;
  o.shape = ShapeKind::Box;
  auto g = generate(o);
  ASSERT_TRUE(g.ok());
  auto r = refine(g->mesh, 0);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->mesh.tets(), g->mesh.mesh.tets());
  EXPECT_TRUE(r->chart == g->mesh.chart);
  EXPECT_FALSE(refine(g->mesh, -1).ok());
}

TEST(Refine, RealDatasetOneLevel) {
  HEXQUANT_REQUIRE_DATA();
  auto pm = load_param_mesh(test::data_path(kCylinder));
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  ASSERT_EQ(pm->mesh.n_tets(), 783);
  RefineStats stats;
  auto r = refine(*pm, 1, &stats);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->mesh.n_tets(), 8 * 783);
  EXPECT_EQ(stats.children_non_positive_3d, 0);
  expect_refined(*pm, *r, 1, "cylinder_grid");
  // The original vertices keep their positions; the new ones are edge midpoints.
  for (int v = 0; v < pm->mesh.n_vertices(); ++v)
    ASSERT_EQ(r->mesh.position(v), pm->mesh.position(v));
  EXPECT_EQ(r->mesh.n_vertices(), pm->mesh.n_vertices() + pm->mesh.n_edges());
}

TEST(Refine, FeaturesAreCarried) {
  HEXQUANT_REQUIRE_DATA();
  auto pm = load_param_mesh(test::data_path("mc3d-samples/hex-me/s01c_cube_MC.hexex"));
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  ASSERT_TRUE(pm->has_features);
  auto r = refine(*pm, 1);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->has_features);
  auto count = [](const std::vector<char>& v) {
    return static_cast<int>(std::count(v.begin(), v.end(), 1));
  };
  EXPECT_EQ(count(r->feature_face), 4 * count(pm->feature_face));
  EXPECT_EQ(count(r->feature_edge), 2 * count(pm->feature_edge));
  EXPECT_EQ(count(r->feature_vertex), count(pm->feature_vertex));
  for (int v = 0; v < pm->mesh.n_vertices(); ++v) EXPECT_EQ(r->feature_vertex[v], pm->feature_vertex[v]);
  expect_refined(*pm, *r, 1, "s01c_cube");
}

TEST(Refine, RefinedFileRoundTrips) {
  GenerateOptions o;
  o.shape = ShapeKind::Prism;
  o.prism_valence = 5;
  o.walls = true;
  o.scramble = true;
  o.scramble_seed = 8;
  auto g = generate(o);
  ASSERT_TRUE(g.ok());
  auto r = refine(g->mesh, 2);
  ASSERT_TRUE(r.ok());
  const std::string path = test::temp_dir() + "/refined.hexex";
  ASSERT_TRUE(write_hexex(path, to_hexex(*r)).ok());
  auto back = load_param_mesh(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->mesh.tets(), r->mesh.tets());
  EXPECT_EQ(back->mesh.positions(), r->mesh.positions());
  EXPECT_TRUE(back->chart == r->chart);
  EXPECT_EQ(back->wall_face, r->wall_face);
}

}  // namespace
}  // namespace hexquant
