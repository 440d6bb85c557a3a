// SPDX-License-Identifier: MIT
// Every MC3D sample builds a complex that passes the validator and the incidence invariants.
#include <gtest/gtest.h>

#include "mc/mc_invariants.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

TEST(McDatasets, EverySampleBuildsAValidComplex) {
  HEXQUANT_REQUIRE_DATA();
  const auto files = test::sample_files();
  ASSERT_FALSE(files.empty());
  for (const auto& rel : files) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    test::BuiltMc b;
    ASSERT_TRUE(test::build_mc(std::move(pm).value(), b)) << rel;
    test::expect_invariants(b, rel);
    // Every feature edge on a wall lies on an arc, every feature face on a feature patch.
    const ParamMesh& p = b.pm;
    for (int e = 0; e < p.mesh.n_edges(); ++e) {
      if (p.feature_edge[e]) {
        EXPECT_TRUE(b.mc.edge_arc[e].is_valid()) << rel << " edge " << e;
      }
    }
    for (int f = 0; f < p.mesh.n_faces(); ++f) {
      if (!p.feature_face[f]) continue;
      const HalfPatchId hp = b.mc.halfface_halfpatch[2 * f];
      ASSERT_TRUE(hp.is_valid()) << rel << " face " << f;
      EXPECT_TRUE(b.mc.patch(hp.patch()).feature) << rel << " face " << f;
    }
  }
}

TEST(McDatasets, WallsOnlyOnTheBoundaryGiveOneBlock) {
  HEXQUANT_REQUIRE_DATA();
  // Their walls are exactly the boundary faces (data README), so the complex is one box.
  for (const char* rel :
       {"mc3d-samples/hex-me/s01c_cube_MC.hexex", "mc3d-samples/hex-me/s01u_cube_MC.hexex"}) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    ASSERT_EQ(pm->n_walls(), pm->mesh.n_boundary_faces());
    test::BuiltMc b;
    ASSERT_TRUE(test::build_mc(std::move(pm).value(), b));
    EXPECT_TRUE(b.validation.ok());
    EXPECT_EQ(b.mc.n_blocks(), 1);
    EXPECT_EQ(b.mc.n_patches(), 6);
    EXPECT_EQ(b.mc.n_arcs(), 12);
    EXPECT_EQ(b.mc.n_nodes(), 8);
  }
}

}  // namespace
}  // namespace hexquant
