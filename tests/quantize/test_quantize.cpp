// SPDX-License-Identifier: MIT
// Quantization (paper Sec. 5, Algorithm 1) on synthetic inputs with known optima, on every dataset
// file, and the independent validity check on hand-made invalid quantizations.
#include <gtest/gtest.h>

#include <algorithm>

#include "generate/generate.h"
#include "mc/mc.h"
#include "quantize/quantize.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

struct Built {
  ParamMesh pm;
  ParamAnalysis pa;
  MotorcycleComplex mc;
};

Built build_mc(ParamMesh pm) {
  Built b;
  b.pm = std::move(pm);
  b.pa = analyze(b.pm);
  auto mc = build_motorcycle_complex(b.pm, b.pa);
  EXPECT_TRUE(mc.ok()) << mc.error().message;
  if (mc.ok()) b.mc = std::move(mc).value();
  return b;
}

Built generated(GenerateOptions o) {
  o.walls = true;
  auto g = generate(o);
  EXPECT_TRUE(g.ok()) << g.error().message;
  return build_mc(std::move(g->mesh));
}

// Every constraint of the model, checked directly on the lengths (not through the program).
void expect_constraints_hold(const MotorcycleComplex& mc, const std::vector<std::int64_t>& l,
                             ArcRange range, const std::string& what) {
  ASSERT_EQ(static_cast<int>(l.size()), mc.n_arcs()) << what;
  const std::int64_t lower = range == ArcRange::Positive ? 1 : 0;
  if (range != ArcRange::Integer) {
    for (std::int64_t x : l) ASSERT_GE(x, lower) << what;
  }
  for (int p = 0; p < mc.n_patches(); ++p) {  // (7)
    const auto sides = halfpatch_sides(mc, HalfPatchId(PatchId(p), 0));
    ASSERT_EQ(sides.size(), 4u);
    for (int i = 0; i < 2; ++i) {
      std::int64_t a = 0, b = 0;
      for (HalfArcId ha : sides[i].halfarcs) a += l[ha.arc().idx];
      for (HalfArcId ha : sides[i + 2].halfarcs) b += l[ha.arc().idx];
      ASSERT_EQ(a, b) << what << ": patch " << p;
    }
  }
  for (const Block& b : mc.blocks) {  // (8)
    for (const auto& edge : b.edges) {
      std::int64_t s = 0;
      for (HalfArcId ha : edge) s += l[ha.arc().idx];
      ASSERT_GE(s, 0) << what;
    }
  }
  for (const SingularLink& link : mc.singular_links) {  // (10)
    std::int64_t s = 0;
    for (HalfArcId ha : link.halfarcs) s += l[ha.arc().idx];
    ASSERT_GE(s, 1) << what;
  }
}

TEST(Quantize, BoxOfRealExtentsRoundsToTwelveHexes) {
  GenerateOptions o;
  o.shape = ShapeKind::Box;
  o.extents = {Rational(17, 5), Rational(11, 5), Rational(17, 10)};  // 3.4 x 2.2 x 1.7
  o.resolution = 2;
  const Built b = generated(o);
  ASSERT_EQ(b.mc.n_blocks(), 1);
  QuantizeOptions qo;
  qo.scale = 1;
  const auto q = quantize(b.mc, qo);
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_EQ(q->hexes, 12);  // 3 x 2 x 2
  EXPECT_TRUE(q->optimal);
  // Objective (9): four parallel edges per axis at distances 0.4, 0.2, 0.3 from the optimum.
  EXPECT_NEAR(q->objective, 4 * (0.4 * 0.4 + 0.2 * 0.2 + 0.3 * 0.3), 1e-9);
  EXPECT_TRUE(check_quantization(b.mc, q->length).valid);
  // A target hex count derives the scale from the parametric volume: s = cbrt(N / V).
  QuantizeOptions qn;
  qn.target_hexes = 12.716 * 8;  // V = 12.716, s = 2
  const auto q2 = quantize(b.mc, qn);
  ASSERT_TRUE(q2.ok());
  EXPECT_NEAR(q2->scale, 2.0, 1e-12);
  EXPECT_EQ(q2->hexes, 7 * 4 * 3);
}

// Paper Fig. 6: two singular links (concave edges on opposite sides of a bar, parallel to w)
// offset by 0.1 in v and 1.0 apart in u can be aligned with Z>=0 (the offset arcs become 0) but
// not with Z>0 (they are at least 1).
TEST(Quantize, OffsetSingularitiesAlignOnlyWithZeros) {
  GenerateOptions o;
  o.shape = ShapeKind::Polycube;  // in units of 0.1: bar, left arm up to v = 1.0, right arm to 1.1
  o.boxes = {{{10, 0, 0}, {20, 30, 10}}, {{0, 0, 0}, {10, 10, 10}}, {{20, 0, 0}, {30, 11, 10}}};
  const Built b = generated(o);
  // The grid arcs between v = 10 and v = 11: input length 1, scaled by 0.1 below.
  std::vector<int> offset_arcs;
  for (int a = 0; a < b.mc.n_arcs(); ++a)
    if (b.mc.arcs[a].length == 1) offset_arcs.push_back(a);
  ASSERT_FALSE(offset_arcs.empty());
  QuantizeOptions qo;
  qo.scale = 0.1;
  qo.range = ArcRange::NonNegative;
  const auto q0 = quantize(b.mc, qo);
  ASSERT_TRUE(q0.ok()) << q0.error().message;
  qo.range = ArcRange::Positive;
  const auto q1 = quantize(b.mc, qo);
  ASSERT_TRUE(q1.ok()) << q1.error().message;
  for (int a : offset_arcs) {
    EXPECT_EQ(q0->length[a], 0);
    EXPECT_GE(q1->length[a], 1);
  }
  EXPECT_LT(q0->hexes, q1->hexes);
  EXPECT_TRUE(check_quantization(b.mc, q0->length).valid);
  EXPECT_TRUE(check_quantization(b.mc, q1->length).valid);
}

// Scrambling the charts changes neither the hex count nor the multiset of arc lengths.
TEST(Quantize, InvariantUnderRecharting) {
  for (int k : {3, 5}) {
    GenerateOptions o;
    o.shape = ShapeKind::Prism;
    o.prism_valence = k;
    o.resolution = 2;
    const Built plain = generated(o);
    for (std::uint64_t seed : {1u, 7u}) {
      o.scramble = true;
      o.scramble_seed = seed;
      const Built scrambled = generated(o);
      for (double s : {0.0, 1.0, 2.5}) {
        for (ArcRange r : {ArcRange::Positive, ArcRange::NonNegative, ArcRange::Integer}) {
          QuantizeOptions qo;
          qo.scale = s;
          qo.range = r;
          const auto a = quantize(plain.mc, qo);
          const auto b = quantize(scrambled.mc, qo);
          ASSERT_TRUE(a.ok() && b.ok());
          EXPECT_EQ(a->hexes, b->hexes) << "prism-" << k << " s=" << s;
          auto la = a->length, lb = b->length;
          std::sort(la.begin(), la.end());
          std::sort(lb.begin(), lb.end());
          EXPECT_EQ(la, lb) << "prism-" << k << " s=" << s;
        }
      }
    }
  }
}

// The independent check rejects hand-made invalid quantizations (paper Fig. 8).
TEST(QuantizationCheck, RejectsCollapsedLink) {
  GenerateOptions o;
  o.shape = ShapeKind::Prism;
  o.prism_valence = 3;
  const Built b = generated(o);
  QuantizeOptions qo;
  const auto q = quantize(b.mc, qo);
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE(check_quantization(b.mc, q->length).valid);
  // Collapse the interior singular link (and keep every patch rectangular: the axis arc and the
  // parallel block edges of all three blocks are the arcs along w, which all become 0).
  std::vector<std::int64_t> l = q->length;
  int interior = -1;
  for (std::size_t i = 0; i < b.mc.singular_links.size(); ++i)
    if (!b.mc.singular_links[i].boundary) interior = static_cast<int>(i);
  ASSERT_GE(interior, 0);
  const int axis_arc = b.mc.singular_links[interior].halfarcs[0].arc().idx;
  for (int a = 0; a < b.mc.n_arcs(); ++a) {
    if (dir_axis(b.mc.arcs[a].dir()) == dir_axis(b.mc.arcs[axis_arc].dir())) l[a] = 0;
  }
  const QuantizationCheck c = check_quantization(b.mc, l);
  EXPECT_TRUE(c.consistent);
  EXPECT_FALSE(c.valid);
  bool names_link = false;
  for (const auto& v : c.violations) names_link |= v.find("collapses") != std::string::npos;
  EXPECT_TRUE(names_link);
}

TEST(QuantizationCheck, RejectsMergedSingularities) {
  // Paper Fig. 8 center: without the lazy constraints, the radial arcs of a valence-3 prism are
  // zero at s = 0 and the interior singular link coincides with the boundary creases and the
  // outer boundary regions; the check must see it, the full algorithm must prevent it.
  for (int k : {3, 5}) {
    GenerateOptions o;
    o.shape = ShapeKind::Prism;
    o.prism_valence = k;
    const Built b = generated(o);
    QuantizeOptions qo;
    qo.scale = 0;
    qo.range = ArcRange::NonNegative;
    qo.lazy_constraints = false;
    const auto bad = quantize(b.mc, qo);
    ASSERT_TRUE(bad.ok());
    const QuantizationCheck cb = check_quantization(b.mc, bad->length);
    EXPECT_TRUE(cb.consistent);
    EXPECT_FALSE(cb.valid);
    qo.lazy_constraints = true;
    const auto good = quantize(b.mc, qo);
    ASSERT_TRUE(good.ok());
    EXPECT_TRUE(check_quantization(b.mc, good->length).valid);
    EXPECT_GT(good->constraints.separation, 0);
    EXPECT_GT(good->hexes, bad->hexes);
    EXPECT_EQ(good->hexes, k);  // one unit cube per sector
    bool names_coincidence = false;
    for (const auto& v : cb.violations)
      names_coincidence |= v.find("coincide") != std::string::npos;
    EXPECT_TRUE(names_coincidence);
  }
}

TEST(QuantizationCheck, RejectsInconsistentLengths) {
  GenerateOptions o;
  o.shape = ShapeKind::Box;
  const Built b = generated(o);
  std::vector<std::int64_t> l(b.mc.n_arcs(), 1);
  l[0] = 2;  // one edge of the box longer than its parallels: patches not rectangular
  const QuantizationCheck c = check_quantization(b.mc, l);
  EXPECT_FALSE(c.consistent);
  EXPECT_FALSE(c.valid);
  l[0] = -1;
  EXPECT_FALSE(check_quantization(b.mc, l).consistent);
}

// Every dataset file, s = 0 and s = 1, all three ranges: the solve terminates, every constraint
// holds, the independent check accepts, and there is at least one hex.
TEST(QuantizeDatasets, EveryFileEveryRange) {
  HEXQUANT_REQUIRE_DATA();
  const auto files = test::sample_files();
  ASSERT_EQ(files.size(), 38u);
  for (const auto& rel : files) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok());
    const Built b = build_mc(std::move(pm).value());
    for (double s : {0.0, 1.0}) {
      for (ArcRange r : {ArcRange::Positive, ArcRange::NonNegative, ArcRange::Integer}) {
        const std::string what = rel + " s=" + std::to_string(s) + " " + to_string(r);
        QuantizeOptions qo;
        qo.scale = s;
        qo.range = r;
        const auto q = quantize(b.mc, qo);
        ASSERT_TRUE(q.ok()) << what << ": " << q.error().message;
        expect_constraints_hold(b.mc, q->length, r, what);
        EXPECT_GE(q->hexes, 1) << what;
        EXPECT_EQ(q->hexes, quantized_hexes(b.mc, q->length)) << what;
        const QuantizationCheck c = check_quantization(b.mc, q->length);
        EXPECT_TRUE(c.valid) << what << ": " << (c.violations.empty() ? "" : c.violations[0]);
      }
    }
  }
}

}  // namespace
}  // namespace hexquant
