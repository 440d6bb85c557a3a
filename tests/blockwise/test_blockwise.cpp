// SPDX-License-Identifier: MIT
// The blockwise integer-grid map: exact geometry pieces (clipping, affine maps), the collapse
// plan's independent layout check, and whole maps judged by the exact Def. 3 checker on generated
// shapes (Z>0 and Z>=0 at maximal coarseness) and on small dataset files.
#include <gtest/gtest.h>

#include "blockwise/blockwise.h"
#include "blockwise/clip.h"
#include "blockwise/layout.h"
#include "core/predicates.h"
#include "generate/generate.h"
#include "quantize/quantize.h"
#include "seamless/seamless.h"
#include "support/test_support.h"
#include "trace/trace.h"

namespace hexquant {
namespace {

using blockwise::Plane;
using blockwise::Polytope;

Vec3Q q3(long x, long y, long z) {
  return {Rational(x), Rational(y), Rational(z)};
}

Plane plane(const Vec3Q& n, const Rational& k) {
  Plane p{n, k};
  p.round();
  return p;
}

// The two halves of a tet cut by a plane tile it exactly, and every vertex of a half is inside.
TEST(BlockwiseClip, HalvesTileTheTet) {
  const std::array<Vec3Q, 4> t{q3(0, 0, 0), q3(3, 0, 0), q3(0, 2, 0), q3(0, 0, 5)};
  const Rational whole = det3(t[0], t[1], t[2], t[3]);
  for (const Vec3Q& n : {q3(1, 0, 0), q3(1, 1, 0), q3(2, -1, 3)}) {
    for (long k : {-1L, 0L, 1L, 2L}) {
      Polytope a = blockwise::make_tet(t), b = blockwise::make_tet(t);
      const Rational h = Rational(k) / 2;
      const bool ka = blockwise::clip(a, plane(n, h));
      const bool kb = blockwise::clip(b, plane(-n, Rational(-h)));
      const Rational va = ka ? blockwise::volume6(a) : Rational(0);
      const Rational vb = kb ? blockwise::volume6(b) : Rational(0);
      EXPECT_EQ(va + vb, whole);
      if (ka) {
        for (const Vec3Q& v : a.v) EXPECT_LE(sgn(plane(n, h).eval(v)), 0);
        for (const auto& f : a.faces) EXPECT_GE(f.size(), 3u);
      }
    }
  }
}

// Clipping keeps track of which faces of the original tet each vertex lies on.
TEST(BlockwiseClip, FaceBitsOfNewVertices) {
  const std::array<Vec3Q, 4> t{q3(0, 0, 0), q3(2, 0, 0), q3(0, 2, 0), q3(0, 0, 2)};
  Polytope p = blockwise::make_tet(t);
  ASSERT_TRUE(blockwise::clip(p, plane(q3(1, 0, 0), Rational(1))));  // keep x <= 1
  for (std::size_t i = 0; i < p.v.size(); ++i) {
    for (int f = 0; f < 4; ++f) {
      // Face f is opposite corner f of the tet.
      std::array<Vec3Q, 3> fv;
      for (int k = 0, m = 0; k < 4; ++k)
        if (k != f) fv[m++] = t[k];
      const bool on = orient3d(fv[0], fv[1], fv[2], p.v[i]) == Sign::Zero;
      EXPECT_EQ(on, ((p.on_tet_face[i] >> f) & 1) != 0) << "vertex " << i << " face " << f;
    }
  }
}

TEST(BlockwiseAffine, MapsTheFourPointsExactly) {
  const std::array<Vec3Q, 4> src{q3(0, 0, 0), q3(3, 1, 0), q3(0, 2, 1), q3(1, 0, 5)};
  const std::array<Vec3Q, 4> dst{q3(1, 1, 1), q3(2, 1, 1), q3(1, 4, 1), q3(1, 1, 7)};
  const blockwise::Affine a = blockwise::affine_through(src, dst);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.apply(src[i]), dst[i]);
}

struct Case {
  TracedComplex complex;
  Quantization q;
};

Case traced_case(const GenerateOptions& g, double scale, ArcRange range) {
  auto s = generate(g);
  EXPECT_TRUE(s.ok()) << s.error().message;
  auto c = motorcycle_complex_for(s->mesh, {});
  EXPECT_TRUE(c.ok()) << c.error().message;
  EXPECT_TRUE(validate(c->mc, c->mesh, c->analysis).ok());
  QuantizeOptions qo;
  qo.scale = scale;
  qo.range = range;
  auto q = quantize(c->mc, qo);
  EXPECT_TRUE(q.ok()) << q.error().message;
  EXPECT_TRUE(check_quantization(c->mc, q->length).valid);
  return {std::move(c).value(), std::move(q).value()};
}

BlockwiseOptions paranoid() {
  BlockwiseOptions o;
  o.check_tiling = true;
  return o;
}

/// Either a valid map of the quantized volume, or (Z>=0 only) a refusal naming zero arcs.
void expect_valid_or_named_refusal(const Case& c, const std::string& what, bool may_refuse) {
  auto b = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, c.q.length,
                                 paranoid());
  if (!b) {
    EXPECT_TRUE(may_refuse) << what << ": " << b.error().message;
    EXPECT_EQ(b.error().code, ErrorCode::StageFailed) << what;
    EXPECT_FALSE(b.error().offending.empty()) << what << ": the refusal names no arc";
    for (int a : b.error().offending) EXPECT_EQ(c.q.length[a], 0) << what;
    return;
  }
  const IgmReport& r = b->igm.report;
  EXPECT_TRUE(r.valid_igm) << what << ": " << r.check.reason;
  EXPECT_EQ(r.hexes, c.q.hexes) << what;
  EXPECT_EQ(r.expected_hexes, c.q.hexes) << what;
  // The map lives on a refinement: the input's vertices keep their ids and positions.
  const TetMesh& in = c.complex.mesh.mesh;
  const TetMesh& out = b->igm.map.mesh;
  ASSERT_GE(out.n_vertices(), in.n_vertices()) << what;
  for (int v = 0; v < in.n_vertices(); v += 7) EXPECT_EQ(out.position(v)[0], in.position(v)[0]);
  EXPECT_EQ(b->report.tets, out.n_tets());
}

// A box whose quantization is a multiple of its seamless box: the cone map is affine and no tet
// is cut.
TEST(Blockwise, BoxIsMappedWithoutRefinement) {
  GenerateOptions g;
  g.extents = {Rational(3), Rational(2), Rational(2)};
  const Case c = traced_case(g, 1.0, ArcRange::Positive);
  auto b = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, c.q.length,
                                 paranoid());
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_TRUE(b->igm.report.valid_igm) << b->igm.report.check.reason;
  EXPECT_EQ(b->igm.report.hexes, 12);
  EXPECT_EQ(b->report.tets, c.complex.mesh.mesh.n_tets());
  EXPECT_EQ(b->report.clipped_tets, 0);
}

// Z>0 never needs a collapse: every block is already a positive integer box, so the map exists
// on every input (the guaranteed path).
TEST(Blockwise, PositiveRangeIsAlwaysValid) {
  for (int seed = 1; seed <= 6; ++seed) {
    GenerateOptions g;
    g.shape = ShapeKind::Polycube;
    g.random_boxes = 3 + seed % 3;
    g.seed = static_cast<std::uint64_t>(seed);
    g.jitter = seed % 2 ? 0.3 : 0;
    for (double scale : {0.0, 1.5}) {
      const Case c = traced_case(g, scale, ArcRange::Positive);
      expect_valid_or_named_refusal(c, "polycube seed " + std::to_string(seed), false);
    }
  }
  for (int k : {3, 5, 6}) {
    GenerateOptions g;
    g.shape = ShapeKind::Prism;
    g.prism_valence = k;
    g.jitter = 0.2;
    const Case c = traced_case(g, 0.0, ArcRange::Positive);
    expect_valid_or_named_refusal(c, "prism-" + std::to_string(k), false);
  }
}

// Z>=0 at maximal coarseness: a valid map, or a refusal that names the zero arcs (never an
// invalid map reported as valid).
TEST(Blockwise, NonNegativeRangeAtMaximalCoarseness) {
  for (int seed = 1; seed <= 8; ++seed) {
    GenerateOptions g;
    g.shape = ShapeKind::Polycube;
    g.random_boxes = 3 + seed % 4;
    g.seed = static_cast<std::uint64_t>(seed);
    const Case c = traced_case(g, 0.0, ArcRange::NonNegative);
    expect_valid_or_named_refusal(c, "polycube seed " + std::to_string(seed), true);
  }
}

TEST(Blockwise, RefusesNegativeAndMissingLengths) {
  GenerateOptions g;
  g.extents = {Rational(2), Rational(1), Rational(1)};
  const Case c = traced_case(g, 1.0, ArcRange::Positive);
  std::vector<std::int64_t> len = c.q.length;
  len[3] = -1;
  auto b = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, len);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(b.error().message.find("arc 3"), std::string::npos) << b.error().message;
  len.pop_back();
  b = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, len);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::InvalidInput);
}

// Lengths that make a block inconsistent are refused by the plan, before any geometry.
TEST(Blockwise, RefusesInconsistentLengths) {
  GenerateOptions g;
  g.extents = {Rational(2), Rational(1), Rational(1)};
  const Case c = traced_case(g, 1.0, ArcRange::Positive);
  std::vector<std::int64_t> len = c.q.length;
  len[0] += 1;  // one block edge longer than the opposite one
  auto b = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, len);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::StageFailed) << b.error().message;
}

// The independent layout check rejects a layout whose transition is not integer.
TEST(BlockwiseLayout, CheckRejectsATamperedLayout) {
  GenerateOptions g;
  g.shape = ShapeKind::Polycube;
  g.random_boxes = 3;
  g.seed = 2;
  const Case c = traced_case(g, 1.0, ArcRange::Positive);
  auto lay = blockwise::plan_layout(c.complex.mc, c.q.length);
  ASSERT_TRUE(lay.ok()) << lay.error().message;
  EXPECT_TRUE(blockwise::check_layout(c.complex.mc, c.q.length, *lay).ok());
  // Move the occurrence of a node on one side of an interior patch by 1/3.
  bool moved = false;
  for (int n = 0; n < c.complex.mc.n_nodes() && !moved; ++n) {
    for (const NodeSectorLink& l : c.complex.mc.nodes[n].links) {
      if (l.b < 0) continue;
      lay->position[lay->occ.of(NodeId(n), l.a)][0] += Rational(1, 3);
      moved = true;
      break;
    }
  }
  ASSERT_TRUE(moved);
  EXPECT_FALSE(blockwise::check_layout(c.complex.mc, c.q.length, *lay).ok());
}

// A dataset file whose maximal coarseness has zero arcs that collapse: the plan moves planes and
// the map is valid (stored walls and traced).
TEST(BlockwiseData, SmallFileWithZeroArcs) {
  HEXQUANT_REQUIRE_DATA();
  const std::string path = test::data_path(
      "mc3d-samples/metamesh-guided-hexalab/"
      "2019_-_Symmetric_Moving_Frames_hex_brokenbullet_MC.hexex");
  auto pm = load_param_mesh(path);
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  SanitizeOptions so;
  so.align_walls = true;
  ASSERT_TRUE(ensure_truly_seamless(*pm, so).ok());
  for (bool stored : {true, false}) {
    ComplexSource src;
    src.walls_from_input = stored;
    auto c = motorcycle_complex_for(*pm, src);
    ASSERT_TRUE(c.ok()) << c.error().message;
    QuantizeOptions qo;
    qo.scale = 0;
    qo.range = ArcRange::NonNegative;
    auto q = quantize(c->mc, qo);
    ASSERT_TRUE(q.ok());
    EXPECT_GT(q->zero_arcs, 0);
    auto b = compute_blockwise_igm(c->mesh, c->analysis, c->mc, q->length);
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_TRUE(b->igm.report.valid_igm) << b->igm.report.check.reason;
    EXPECT_EQ(b->igm.report.hexes, q->hexes);
    EXPECT_GT(b->report.plan.moved_sheets, 0);
  }
}

// A polycube at maximal coarseness whose collapse plan tilts the faces of a zero block: a zero
// strip on a tilted side kinks by O(eps^2), and the corner averages are then outside the kernel
// of the layout images for every eps (the construction before kernel points refused it and the
// pipeline re-quantized with Z>0). With centres in the kernel the map is valid at the
// quantization itself.
TEST(Blockwise, KernelCentresReachTheQuantizationOfATiltedZeroBlock) {
  GenerateOptions g;
  g.shape = ShapeKind::Polycube;
  g.random_boxes = 7;
  g.seed = 35;
  const Case c = traced_case(g, 0.0, ArcRange::NonNegative);
  ASSERT_GT(c.q.zero_arcs, 0);
  BlockwiseOptions average_only = paranoid();
  average_only.kernel_centres = false;
  auto before = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, c.q.length,
                                      average_only);
  ASSERT_FALSE(before.ok());
  EXPECT_EQ(before.error().code, ErrorCode::StageFailed);
  auto b = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, c.q.length,
                                 paranoid());
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_TRUE(b->report.plan.affine);
  EXPECT_GT(b->report.kernel_centres + b->report.kernel_apexes, 0);
  EXPECT_TRUE(b->igm.report.valid_igm) << b->igm.report.check.reason;
  EXPECT_EQ(b->igm.report.hexes, c.q.hexes);
  EXPECT_EQ(b->igm.report.expected_hexes, c.q.hexes);
}

// A polycube at maximal coarseness where no per-face affine plan exists: a zero strip's long side
// must kink at a T-junction node (one zero slab on each side, each held by a singular arc), so
// the zero slab folds along the arc between two of its patches. The per-patch plan lets it; the
// cones are then found in the kernels and the exact checker decides.
TEST(Blockwise, FoldedPlanWhereNoPerFacePlanExists) {
  GenerateOptions g;
  g.shape = ShapeKind::Polycube;
  g.random_boxes = 3;
  g.seed = 32;
  const Case c = traced_case(g, 0.0, ArcRange::NonNegative);
  ASSERT_GT(c.q.zero_arcs, 0);
  BlockwiseOptions per_face = paranoid();
  per_face.folded_plan = false;
  auto before =
      compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, c.q.length, per_face);
  ASSERT_FALSE(before.ok());
  EXPECT_EQ(before.error().code, ErrorCode::StageFailed);
  for (int a : before.error().offending) EXPECT_EQ(c.q.length[a], 0);
  auto b = compute_blockwise_igm(c.complex.mesh, c.complex.analysis, c.complex.mc, c.q.length,
                                 paranoid());
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_TRUE(b->report.plan.folded);
  EXPECT_TRUE(b->igm.report.valid_igm) << b->igm.report.check.reason;
  EXPECT_EQ(b->igm.report.hexes, c.q.hexes);
  EXPECT_EQ(b->igm.report.expected_hexes, c.q.hexes);
  EXPECT_EQ(b->igm.report.method, "blockwise");
}

}  // namespace
}  // namespace hexquant
