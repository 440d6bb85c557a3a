// SPDX-License-Identifier: MIT
#include "mc/mc_invariants.h"

#include <algorithm>
#include <set>

#include "core/predicates.h"

namespace hexquant::test {

::testing::AssertionResult build_mc(ParamMesh pm, BuiltMc& out) {
  out.pm = std::move(pm);
  out.pa = analyze(out.pm);
  auto r = build_motorcycle_complex(out.pm, out.pa);
  if (!r) return ::testing::AssertionFailure() << "build failed: " << r.error().message;
  out.mc = std::move(r).value();
  out.validation = validate(out.mc, out.pm, out.pa);
  return ::testing::AssertionSuccess();
}

void expect_invariants(const BuiltMc& b, const std::string& what) {
  const MotorcycleComplex& mc = b.mc;
  const TetMesh& m = b.pm.mesh;
  SCOPED_TRACE(what);
  EXPECT_TRUE(b.validation.ok()) << (b.validation.failures.empty() ? "" : b.validation.failures[0]);

  // Euler characteristic of the complex equals that of the tet mesh.
  EXPECT_EQ(euler_characteristic(mc), euler_characteristic(m));

  // Patches: one or two blocks; 4 sides with equal opposite exact lengths on both halfpatches.
  for (int p = 0; p < mc.n_patches(); ++p) {
    const Patch& patch = mc.patches[p];
    ASSERT_TRUE(patch.blocks[0].is_valid());
    EXPECT_EQ(patch.boundary, !patch.blocks[1].is_valid());
    for (int s = 0; s < (patch.boundary ? 1 : 2); ++s) {
      const HalfPatchId hp(PatchId(p), s);
      const auto sides = halfpatch_sides(mc, hp);
      ASSERT_EQ(sides.size(), 4u) << "patch " << p;
      const Dir n = halfpatch_normal(mc, hp);
      for (int r = 0; r < 4; ++r) {
        EXPECT_EQ(sides[(r + 1) % 4].dir, cross_dir(n, sides[r].dir)) << "patch " << p;
        EXPECT_EQ(sides[(r + 2) % 4].dir, negate_dir(sides[r].dir)) << "patch " << p;
        // Every halfarc of the side has this direction in the halfpatch's block.
        for (HalfArcId ha : sides[r].halfarcs) {
          const Dir d = halfarc_direction(mc, ha, halfpatch_block(mc, hp));
          if (d != kNoDir) {
            EXPECT_EQ(d, sides[r].dir) << "patch " << p;
          }
        }
      }
      for (int r = 0; r < 2; ++r) {
        Rational a = 0, c = 0;
        for (HalfArcId ha : sides[r].halfarcs) a += mc.arc(ha.arc()).length;
        for (HalfArcId ha : sides[r + 2].halfarcs) c += mc.arc(ha.arc()).length;
        EXPECT_EQ(a, c) << "eq. (7) on patch " << p;
      }
      const auto corners = patch_corners(mc, hp);
      for (NodeId n2 : corners) EXPECT_TRUE(n2.is_valid());
    }
    if (!patch.boundary) {
      EXPECT_EQ(rotate_dir(patch.transition.rotation, patch.side[0]), negate_dir(patch.side[1]));
    }
  }

  // Blocks: 6 non-empty sides, 12 non-empty edges, 8 corners; boxes sum to the volume.
  Rational box_volume = 0, tet_volume = 0;
  for (int t = 0; t < m.n_tets(); ++t)
    tet_volume += det3(b.pm.param(t, 0), b.pm.param(t, 1), b.pm.param(t, 2), b.pm.param(t, 3));
  for (const Block& block : mc.blocks) {
    for (const auto& side : block.sides) EXPECT_FALSE(side.empty());
    for (const auto& edge : block.edges) EXPECT_FALSE(edge.empty());
    for (NodeId n : block.corners) EXPECT_TRUE(n.is_valid());
    box_volume += Rational(6) * (block.hi[0] - block.lo[0]) * (block.hi[1] - block.lo[1]) *
                  (block.hi[2] - block.lo[2]);
    // Parallel block edges have equal length (sum of their arcs).
    for (int axis = 0; axis < 3; ++axis) {
      for (int e = 4 * axis; e < 4 * axis + 4; ++e) {
        Rational len = 0;
        for (HalfArcId ha : block.edges[e]) len += mc.arc(ha.arc()).length;
        EXPECT_EQ(len, block.hi[axis] - block.lo[axis]);
      }
    }
  }
  EXPECT_EQ(box_volume, tet_volume);

  // Arcs: on at least one patch and one block; nodes: degree >= 3.
  for (int a = 0; a < mc.n_arcs(); ++a) {
    EXPECT_FALSE(mc.arcs[a].patches.empty()) << "arc " << a;
    EXPECT_FALSE(mc.arcs[a].wedges.empty()) << "arc " << a;
    EXPECT_GT(mc.arcs[a].length, 0) << "arc " << a;
  }
  for (int n = 0; n < mc.n_nodes(); ++n) {
    EXPECT_GE(mc.nodes[n].outgoing.size(), 3u) << "node " << n;
  }

  // Transitions around nodes and arcs carry positions and directions between block charts.
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    const auto around = blocks_around_node(mc, NodeId(n));
    EXPECT_EQ(around.size(), node.sectors.size()) << "node " << n;
    for (const BlockInChart& bc : around) {
      EXPECT_EQ(bc.from_reference.apply(node.sectors[0].position),
                node.sectors[bc.occurrence].position);
    }
  }
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    for (const BlockInChart& bc : blocks_around_arc(mc, ArcId(a))) {
      const ArcWedge& w = arc.wedges[bc.occurrence];
      EXPECT_EQ(bc.from_reference.apply(arc.wedges[0].from), w.from) << "arc " << a;
      EXPECT_EQ(rotate_dir(bc.from_reference.rotation, arc.wedges[0].dir), w.dir) << "arc " << a;
    }
  }

  // Block-local data (what a q-chart BFS uses): every arc occurrence runs from an occurrence of
  // its start node to one of its end node, by its exact length along its direction.
  for (int bi = 0; bi < mc.n_blocks(); ++bi) {
    const Block& block = mc.blocks[bi];
    auto occurs = [&](NodeId n, const Vec3Q& x) {
      return std::any_of(block.nodes.begin(), block.nodes.end(),
                         [&](const BlockNode& bn) { return bn.node == n && bn.position == x; });
    };
    for (const BlockArc& ba : block.arcs) {
      const Arc& arc = mc.arc(ba.arc);
      ASSERT_NE(ba.dir, kNoDir);
      Vec3Q to = ba.from;
      to[dir_axis(ba.dir)] += dir_sign(ba.dir) * arc.length;
      EXPECT_TRUE(occurs(arc.from, ba.from)) << "block " << bi << " arc " << ba.arc.idx;
      EXPECT_TRUE(occurs(arc.to, to)) << "block " << bi << " arc " << ba.arc.idx;
      ASSERT_TRUE(ba.location.dim == 1 || ba.location.dim == 2);
      if (ba.location.dim == 1) {
        EXPECT_EQ(dir_axis(ba.dir), block_edge_axis(ba.location.index));
      } else {
        EXPECT_NE(dir_axis(ba.dir), dir_axis(ba.location.index));
      }
    }
    for (const BlockNode& bn : block.nodes)
      EXPECT_EQ(bn.location, locate_in_box(bn.position, block.lo, block.hi));
  }

  // Singular links match the tet mesh's; boundary regions partition the boundary patches.
  EXPECT_EQ(mc.singular_links.size(), b.pa.singular_links.size());
  std::set<int> in_region;
  for (const auto& r : mc.boundary_regions)
    for (PatchId p : r.patches) EXPECT_TRUE(in_region.insert(p.idx).second);
  int n_boundary = 0;
  for (const Patch& p : mc.patches) n_boundary += p.boundary;
  EXPECT_EQ(static_cast<int>(in_region.size()), n_boundary);
}

}  // namespace hexquant::test
