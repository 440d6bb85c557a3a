// SPDX-License-Identifier: MIT
// Inputs whose motorcycle complex is known by construction, in identity and scrambled charts.
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "mc/mc_invariants.h"
#include "mc/synthetic.h"

namespace hexquant {
namespace {

using test::BuiltMc;
using test::Cell;

struct Counts {
  int blocks, patches, arcs, nodes;
};

void expect_counts(const BuiltMc& b, const Counts& c) {
  EXPECT_EQ(b.mc.n_blocks(), c.blocks);
  EXPECT_EQ(b.mc.n_patches(), c.patches);
  EXPECT_EQ(b.mc.n_arcs(), c.arcs);
  EXPECT_EQ(b.mc.n_nodes(), c.nodes);
}

// Builds `s` with all integer-plane walls, in the identity chart and in two scrambled charts;
// the counts must be the same in every chart.
void check_all_charts(const test::Synthetic& s, const Counts& c, const std::string& what) {
  for (std::uint32_t seed : {0u, 1u, 2u}) {
    test::Synthetic t = s;
    if (seed) test::scramble(t, seed);
    BuiltMc b;
    ASSERT_TRUE(test::build_mc(test::make_mesh(t, s, test::on_integer_plane), b));
    if (seed) {
      EXPECT_GT(b.pa.non_identity_transitions(), 0);
    }
    expect_counts(b, c);
    test::expect_invariants(b, what + " seed " + std::to_string(seed));
  }
}

// Counts of the unit-grid complex of a set of cells (all cell boundaries are walls): distinct
// grid vertices, edges, faces and cells.
Counts grid_counts(const std::vector<Cell>& cells) {
  std::set<Cell> v;
  std::set<std::tuple<int, int, int, int>> e, f;
  for (const Cell& c : cells) {
    for (int i = 0; i < 8; ++i)
      v.insert({c[0] + (i & 1), c[1] + ((i >> 1) & 1), c[2] + ((i >> 2) & 1)});
    for (int axis = 0; axis < 3; ++axis) {
      const int b = (axis + 1) % 3, d = (axis + 2) % 3;
      for (int i = 0; i < 4; ++i) {
        Cell p = c;
        p[b] += i & 1;
        p[d] += i >> 1;
        e.insert({p[0], p[1], p[2], axis});
      }
      for (int i = 0; i < 2; ++i) {
        Cell p = c;
        p[axis] += i;
        f.insert({p[0], p[1], p[2], axis});
      }
    }
  }
  return {static_cast<int>(cells.size()), static_cast<int>(f.size()), static_cast<int>(e.size()),
          static_cast<int>(v.size())};
}

TEST(McSynthetic, UnitCubeIsOneBlock) {
  for (int subdiv : {1, 2}) {
    const auto s = test::polycube({{0, 0, 0}}, subdiv);
    check_all_charts(s, {1, 6, 12, 8}, "cube subdiv " + std::to_string(subdiv));
    BuiltMc b;
    ASSERT_TRUE(test::build_mc(test::make_mesh(s, test::on_integer_plane), b));
    // Boundary regions: one per face, each bounded by one loop of 4 singular arcs; 12 links.
    EXPECT_EQ(b.mc.boundary_regions.size(), 6u);
    for (const auto& r : b.mc.boundary_regions) {
      ASSERT_EQ(r.loops.size(), 1u);
      EXPECT_EQ(r.loops[0].size(), 4u);
      EXPECT_FALSE(r.annular);
    }
    EXPECT_EQ(b.mc.singular_links.size(), 12u);
    EXPECT_EQ(b.mc.critical.nodes.size(), 8u);
    for (const Arc& a : b.mc.arcs) {
      EXPECT_TRUE(a.singular);
      EXPECT_EQ(a.quarter_turns, 1);
      EXPECT_EQ(a.length, 1);
      EXPECT_EQ(a.halfedges.size(), static_cast<std::size_t>(subdiv));
    }
    // The box is the unit cube in the chart of the root tet (identity chart here).
    EXPECT_EQ(b.mc.blocks[0].lo, Vec3Q(0, 0, 0));
    EXPECT_EQ(b.mc.blocks[0].hi, Vec3Q(1, 1, 1));
  }
}

TEST(McSynthetic, TwoCubesWithASharedWall) {
  const std::vector<Cell> cells{{0, 0, 0}, {1, 0, 0}};
  check_all_charts(test::polycube(cells), {2, 11, 20, 12}, "two cubes");
  check_all_charts(test::polycube(cells, 2), {2, 11, 20, 12}, "two cubes subdiv 2");
}

TEST(McSynthetic, LOfThreeCubes) {
  const std::vector<Cell> cells{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  check_all_charts(test::polycube(cells), {3, 16, 28, 16}, "L");
  BuiltMc b;
  ASSERT_TRUE(test::build_mc(test::make_mesh(test::polycube(cells), test::on_integer_plane), b));
  // Boundary regions are cut by the convex and concave creases only: 8 (mc.md §9, test 37).
  EXPECT_EQ(b.mc.boundary_regions.size(), 8u);
  int concave = 0;
  for (const Arc& a : b.mc.arcs) concave += a.singular && a.quarter_turns == 3;
  EXPECT_EQ(concave, 1);
}

TEST(McSynthetic, PolycubesFollowTheirGrid) {
  const std::vector<std::vector<Cell>> shapes{
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}},
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 0}},  // U
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {2, 1, 1}},  // staircase
      {{0, 0, 0},
       {1, 0, 0},
       {2, 0, 0},
       {0, 1, 0},
       {2, 1, 0},
       {0, 2, 0},
       {1, 2, 0},
       {2, 2, 0}}};  // ring
  for (std::size_t i = 0; i < shapes.size(); ++i)
    check_all_charts(test::polycube(shapes[i]), grid_counts(shapes[i]),
                     "polycube " + std::to_string(i));
}

TEST(McSynthetic, TJunctions) {
  // Two cubes at the bottom, one 2x1x1 block on top: its bottom side holds two patches and two of
  // its block edges consist of two arcs each.
  const std::vector<Cell> cells{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}};
  const auto s = test::polycube(cells, 2);
  auto rule = [](const std::array<Vec3Q, 3>& p) {
    if (!test::on_integer_plane(p)) return false;
    const bool at_x1 = p[0][0] == 1 && p[1][0] == 1 && p[2][0] == 1;
    const bool above = p[0][2] >= 1 && p[1][2] >= 1 && p[2][2] >= 1;
    return !(at_x1 && above);
  };
  for (std::uint32_t seed : {0u, 7u}) {
    test::Synthetic t = s;
    if (seed) test::scramble(t, seed);
    BuiltMc b;
    ASSERT_TRUE(test::build_mc(test::make_mesh(t, s, rule), b));
    expect_counts(b, {3, 16, 28, 16});
    test::expect_invariants(b, "T-junctions seed " + std::to_string(seed));
    int t_nodes = 0;
    for (const Node& n : b.mc.nodes) t_nodes += n.t_junction;
    EXPECT_EQ(t_nodes, 2);
    int long_edges = 0, split_sides = 0;
    for (const Block& blk : b.mc.blocks) {
      for (const auto& e : blk.edges) long_edges += e.size() == 2;
      for (const auto& side : blk.sides) split_sides += side.size() == 2;
    }
    EXPECT_EQ(long_edges, 2);
    EXPECT_EQ(split_sides, 1);
    // Only the arc under the middle of the top block is flat in a block (inside its bottom side),
    // and it is on block edges of the two lower blocks.
    int flat_somewhere = 0, flat_everywhere = 0;
    for (int a = 0; a < b.mc.n_arcs(); ++a) {
      bool any = false;
      for (int bi = 0; bi < b.mc.n_blocks(); ++bi)
        any = any || is_flat_in_block(b.mc, ArcId(a), BlockId(bi));
      flat_somewhere += any;
      flat_everywhere += is_flat_arc(b.mc, ArcId(a));
    }
    EXPECT_EQ(flat_somewhere, 1);
    EXPECT_EQ(flat_everywhere, 0);
  }
}

TEST(McSynthetic, ValenceThreeAndFivePrisms) {
  check_all_charts(test::prism(3), {3, 15, 25, 14}, "prism-3");
  check_all_charts(test::prism(5, 2), {5, 25, 41, 22}, "prism-5");
  for (int k : {3, 5}) {
    BuiltMc b;
    ASSERT_TRUE(test::build_mc(test::make_mesh(test::prism(k), test::on_integer_plane), b));
    int interior_singular = 0;
    for (const Arc& a : b.mc.arcs) {
      if (a.singular && !a.boundary) {
        ++interior_singular;
        EXPECT_EQ(a.quarter_turns, k);
        EXPECT_EQ(a.wedges.size(), static_cast<std::size_t>(k));
      }
    }
    EXPECT_EQ(interior_singular, 1);
    if (k == 3) {
      // mc.md §9 test 38: 8 critical nodes (axis ends, rhombus tips), 10 links, 5 regions.
      EXPECT_EQ(b.mc.critical.nodes.size(), 8u);
      EXPECT_EQ(b.mc.singular_links.size(), 10u);
      EXPECT_EQ(b.mc.boundary_regions.size(), 5u);
    }
  }
}

TEST(McSynthetic, RingCutOnceIsOneSelfAdjacentBlock) {
  const auto s = test::ring(6);
  auto cut = [](const std::array<Vec3Q, 3>& p) {
    return (p[0][0] == 0 && p[1][0] == 0 && p[2][0] == 0) ||
           (p[0][0] == 6 && p[1][0] == 6 && p[2][0] == 6);
  };
  for (std::uint32_t seed : {0u, 3u}) {
    test::Synthetic t = s;
    if (seed) test::scramble(t, seed);
    BuiltMc b;
    ASSERT_TRUE(test::build_mc(test::make_mesh(t, s, cut), b));
    // One block [0,6]x[0,1]^2 glued to itself across the cut; the four boundary circles are loop
    // arcs through one node each; every boundary region is an annulus.
    expect_counts(b, {1, 5, 8, 4});
    test::expect_invariants(b, "ring seed " + std::to_string(seed));
    EXPECT_EQ(euler_characteristic(b.mc), 0);
    EXPECT_TRUE(b.mc.blocks[0].self_adjacent);
    int self = 0, loops = 0;
    for (const Patch& p : b.mc.patches) self += p.self_adjacent();
    for (const Arc& a : b.mc.arcs) loops += a.from == a.to;
    EXPECT_EQ(self, 1);
    EXPECT_EQ(loops, 4);
    EXPECT_EQ(b.mc.boundary_regions.size(), 4u);
    for (const auto& r : b.mc.boundary_regions) EXPECT_TRUE(r.annular);
    for (const auto& l : b.mc.singular_links) EXPECT_TRUE(l.cyclic);
  }
}

TEST(McSynthetic, UncutRingIsRejectedAsToroidal) {
  BuiltMc b;
  const auto r =
      test::build_mc(test::make_mesh(test::ring(6), [](const auto&) { return false; }), b);
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("block 0"), std::string::npos) << r.message();
  EXPECT_NE(std::string(r.message()).find("toroidal"), std::string::npos) << r.message();
}

}  // namespace
}  // namespace hexquant
