// SPDX-License-Identifier: MIT
// Every real input reads and its exact derived structure holds the documented facts.
#include <gtest/gtest.h>

#include "param/param.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

TEST(Datasets, EverySampleFileIsAValidExactSeamlessMap) {
  HEXQUANT_REQUIRE_DATA();
  const auto files = test::sample_files();
  ASSERT_EQ(files.size(), 38u);
  for (const auto& rel : files) {
    const auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    const ParamAnalysis pa = analyze(*pm);
    EXPECT_TRUE(pm->rational_tokens) << rel;
    EXPECT_EQ(pa.inverted_tets, 0) << rel;
    EXPECT_EQ(pa.degenerate_tets, 0) << rel;
    EXPECT_TRUE(pa.seamless()) << rel;
    EXPECT_TRUE(pa.unaligned_boundary_faces.empty()) << rel;
    EXPECT_TRUE(pa.unaligned_singular_edges.empty()) << rel;
    EXPECT_TRUE(pa.undecided_edges.empty()) << rel;
    EXPECT_TRUE(pm->has_walls) << rel;
    // Every boundary face is a wall facet (data README).
    for (int f = 0; f < pm->mesh.n_faces(); ++f) {
      if (pm->mesh.is_boundary_face(f)) {
        ASSERT_TRUE(pm->wall_face[f]) << rel;
      }
    }
    // Singular links partition the singular edges; nodes have singular degree 1 or >= 3.
    std::size_t link_edges = 0;
    for (const auto& l : pa.singular_links) link_edges += l.edges.size();
    EXPECT_EQ(link_edges, pa.singular_edges.size()) << rel;
    for (int v : pa.singular_nodes) EXPECT_NE(pa.singular_degree[v], 2);
    // Interior singular edges have a non-identity holonomy about their own axis.
    for (int e : pa.singular_edges) {
      if (!pa.edges[e].boundary) {
        EXPECT_FALSE(pa.edges[e].identity_holonomy) << rel;
        EXPECT_TRUE(pa.edges[e].quarter_turns == 3 || pa.edges[e].quarter_turns == 5) << rel;
      }
    }
  }
}

TEST(Datasets, IntegerGridMapsReadAsExact) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* name : {"hand_q", "fancy_ring_q", "rockerarm_q"}) {
    const auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + name + ".hexex"));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    EXPECT_FALSE(pm->rational_tokens);
    const ParamAnalysis pa = analyze(*pm);
    EXPECT_TRUE(pa.seamless()) << name;
    EXPECT_EQ(pa.inverted_tets, 0) << name;
    // Decimal tokens are read exactly: all parameters are integers or halves.
    for (const Vec3Q& x : pm->chart)
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(x[c].get_den() == 1 || x[c].get_den() == 2);
    for (const auto& [f, tr] : pa.transitions)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(tr.translation[c].get_den(), 1) << name;
  }
  const auto rocker = load_param_mesh(test::data_path("mc3d-tests/rockerarm_q.hexex"));
  EXPECT_EQ(analyze(*rocker).inverted_3d_tets, 5);
  const auto ring = load_param_mesh(test::data_path("mc3d-tests/fancy_ring_q.hexex"));
  EXPECT_EQ(ring->mesh.n_unused_vertices(), 873);
}

// hand.hexex and fancy_ring.hexex are written in decimals by a floating-point pipeline. Read
// exactly, their values are in fact exactly seamless (TrulySeamless3D's double-exact output);
// an independent Fraction-based check agrees. Info must report this without crashing.
TEST(Datasets, FloatingPointMapsRead) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* name : {"hand", "fancy_ring"}) {
    const auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + name + ".hexex"));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    EXPECT_FALSE(pm->rational_tokens);
    const ParamAnalysis pa = analyze(*pm);
    EXPECT_EQ(pa.inverted_tets, 0);
    EXPECT_TRUE(pa.seamless()) << name;
    EXPECT_GT(pa.non_identity_transitions(), 0) << name;
  }
}

}  // namespace
}  // namespace hexquant
