// SPDX-License-Identifier: MIT
// Integer-grid maps of generated inputs with hand-made path constraints: the result is a valid
// IGM and its integer values reproduce the constraints exactly.
#include <gtest/gtest.h>

#include "igm/fixtures.h"
#include "igm/igm.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

using test::BoxSpec;
using test::make_constraint;
using test::tet_with_vertex;

IgmOptions fast_options() {
  IgmOptions o;
  o.injectivity.stiffening_iterations = 5;
  return o;
}

// Every property of a quantized IGM that does not depend on the solver's doubles.
void expect_quantized_igm(const ParamMesh& in, const IgmResult& r, const PathConstraintSet& pcs,
                          const Rational& expected_volume) {
  const ParamMesh& out = r.map;
  const ParamAnalysis pa = analyze(out);
  const IgmCheck check = check_integer_grid_map(out, pa);
  EXPECT_TRUE(check.valid) << check.reason;
  EXPECT_TRUE(r.report.valid_igm);
  EXPECT_EQ(r.report.inverted_tets, 0);
  EXPECT_EQ(r.report.collapsed_tets, 0);
  EXPECT_GT(r.report.min_det, 0);
  EXPECT_EQ(check.volume, expected_volume);
  EXPECT_EQ(r.report.volume, expected_volume);
  // Constraints (13) hold exactly, and the root sits at the origin of its chart.
  const auto residuals = path_constraint_residuals(out, pa, pcs);
  for (std::size_t i = 0; i < residuals.size(); ++i)
    EXPECT_EQ(residuals[i], Vec3Q()) << "constraint " << i;
  EXPECT_EQ(out.param_of(pcs.root_tet, pcs.root_vertex), Vec3Q());
  // The rotations of the input are kept on every face.
  const ParamAnalysis pa_in = analyze(in);
  for (int f = 0; f < in.mesh.n_faces(); ++f)
    EXPECT_EQ(pa.face_rotation[f], pa_in.face_rotation[f]) << f;
  EXPECT_EQ(pa.singular_edges.size(), pa_in.singular_edges.size());
}

struct BoxCase {
  BoxSpec spec;
  ParamMesh pm;
  PathConstraintSet pcs;
};

// Root at the corner (0,0,0); constraints to the three adjacent corners along the box edges.
BoxCase box_case(Vec3i extents) {
  BoxCase c{{}, {}, {}};
  c.spec.scale = Rational(1);  // with s = 2: target extents 3, 2, 2.4
  c.pm = test::make_box(c.spec);
  const TetMesh& m = c.pm.mesh;
  const int root = test::box_vertex(c.spec, 0, 0, 0);
  c.pcs.root_vertex = root;
  c.pcs.root_tet = tet_with_vertex(m, root);
  c.pcs.scale = 2;
  c.pcs.hexes = extents[0] * extents[1] * extents[2];
  const int corners[3] = {test::box_vertex(c.spec, c.spec.nx, 0, 0),
                          test::box_vertex(c.spec, 0, c.spec.ny, 0),
                          test::box_vertex(c.spec, 0, 0, c.spec.nz)};
  for (int a = 0; a < 3; ++a) {
    Vec3i off(0, 0, 0);
    off[a] = extents[a];
    c.pcs.constraints.push_back(
        make_constraint(m, root, c.pcs.root_tet, corners[a], tet_with_vertex(m, corners[a]), off));
  }
  return c;
}

TEST(IgmQuantized, BoxMapsOntoTheConstrainedGrid) {
  BoxCase c = box_case({3, 2, 2});
  const ParamAnalysis pa = analyze(c.pm);
  auto r = compute_integer_grid_map(c.pm, pa, c.pcs, fast_options());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_quantized_igm(c.pm, *r, c.pcs, Rational(12));
  EXPECT_EQ(r->report.hexes, 12);
  EXPECT_EQ(r->report.integer_unknowns, 6);           // the six planes of the box
  EXPECT_LT(r->report.max_constraint_residual, 1.0);  // 2.4 -> 2: the quantization error
  // Every box vertex on a face of the box lies exactly on the constrained plane.
  const BoxSpec& s = c.spec;
  const TetMesh& m = c.pm.mesh;
  const int extent[3] = {3, 2, 2};
  for (int t = 0; t < m.n_tets(); ++t) {
    for (int i = 0; i < 4; ++i) {
      const int v = m.tet(t)[i];
      const int idx[3] = {v % (s.nx + 1), (v / (s.nx + 1)) % (s.ny + 1),
                          v / ((s.nx + 1) * (s.ny + 1))};
      const int n[3] = {s.nx, s.ny, s.nz};
      for (int a = 0; a < 3; ++a) {
        if (idx[a] == 0) {
          EXPECT_EQ(r->map.param(t, i)[a], 0);
        }
        if (idx[a] == n[a]) {
          EXPECT_EQ(r->map.param(t, i)[a], extent[a]);
        }
      }
    }
  }
}

TEST(IgmQuantized, OffsetsOtherThanTheRoundedOnesAreImposed) {
  BoxCase c = box_case({5, 1, 4});
  const ParamAnalysis pa = analyze(c.pm);
  auto r = compute_integer_grid_map(c.pm, pa, c.pcs, fast_options());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_quantized_igm(c.pm, *r, c.pcs, Rational(20));
}

TEST(IgmQuantized, ScrambledChartsGiveTheSameGrid) {
  BoxCase plain = box_case({3, 2, 2});
  std::vector<Rotation> rot;
  const ParamMesh scr = test::scramble_charts(plain.pm, 7, &rot);
  const ParamAnalysis pa = analyze(scr);
  ASSERT_TRUE(pa.seamless());
  ASSERT_GT(pa.non_identity_transitions(), scr.mesh.n_faces() / 2);
  // The same constraints, expressed in the scrambled charts of their end tets.
  PathConstraintSet pcs = plain.pcs;
  for (PathConstraint& pc : pcs.constraints) {
    const Rotation r = rot[pc.tet_to];
    pc.offset = r.apply(pc.offset);
    std::array<bool, 3> cons{};
    for (int i = 0; i < 3; ++i) cons[i] = plain.pcs.constraints[0].constrained[r.axis(i)];
    pc.constrained = cons;
  }
  auto r = compute_integer_grid_map(scr, pa, pcs, fast_options());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_quantized_igm(scr, *r, pcs, Rational(12));
  // Same geometry as the unscrambled map up to each tet's chart change: compare edge vectors.
  auto r0 = compute_integer_grid_map(plain.pm, analyze(plain.pm), plain.pcs, fast_options());
  ASSERT_TRUE(r0.ok());
  for (int t = 0; t < scr.mesh.n_tets(); ++t) {
    for (int i = 1; i < 4; ++i) {
      const Vec3d e_scr = to_double(r->map.param(t, i) - r->map.param(t, 0));
      const Vec3d e_plain = to_double(rot[t].apply(r0->map.param(t, i) - r0->map.param(t, 0)));
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(e_scr[k], e_plain[k], 1e-7);
    }
  }
}

// Prism around a singular edge of valence k: constraints from the root on the axis to every
// outer corner and to the top of the axis.
struct PrismCase {
  test::Prism prism;
  PathConstraintSet pcs;
  Rational volume;
};

PrismCase prism_case(int k, const std::vector<int>& lengths, int height) {
  test::PrismSpec spec;
  spec.k = k;
  PrismCase c{test::make_prism(spec), {}, {}};
  const TetMesh& m = c.prism.pm.mesh;
  const auto in_wedge = [&](int w) {
    return [&, w](int t) { return c.prism.wedge_of_tet[t] == w; };
  };
  c.pcs.root_vertex = c.prism.axis_bottom;
  c.pcs.root_tet = tet_with_vertex(m, c.prism.axis_bottom, in_wedge(0));
  c.pcs.scale = 2;
  for (int i = 0; i < k; ++i) {
    const int corner = c.prism.outer_corner[i];
    c.pcs.constraints.push_back(make_constraint(m, c.pcs.root_vertex, c.pcs.root_tet, corner,
                                                tet_with_vertex(m, corner, in_wedge(i)),
                                                Vec3i(lengths[i], lengths[(i + 1) % k], 0)));
    c.volume += Rational(lengths[i] * lengths[(i + 1) % k] * height);
  }
  c.pcs.constraints.push_back(make_constraint(
      m, c.pcs.root_vertex, c.pcs.root_tet, c.prism.axis_top, tet_with_vertex(m, c.prism.axis_top),
      Vec3i(0, 0, height), {false, false, true}));
  return c;
}

// The axis is an interior singular edge chain of valence k (k quarter turns).
void expect_axis_singular(const ParamMesh& pm, const ParamAnalysis& pa, int k, int m) {
  int interior = 0;
  for (int e : pa.singular_edges) {
    if (pa.edges[e].boundary) continue;
    ++interior;
    EXPECT_EQ(pa.edges[e].quarter_turns, k);
  }
  EXPECT_EQ(interior, m);
  (void)pm;
}

TEST(IgmQuantized, PrismAroundValence3SingularEdge) {
  PrismCase c = prism_case(3, {3, 2, 3}, 2);
  const ParamAnalysis pa = analyze(c.prism.pm);
  expect_axis_singular(c.prism.pm, pa, 3, 2);
  auto r = compute_integer_grid_map(c.prism.pm, pa, c.pcs, fast_options());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_quantized_igm(c.prism.pm, *r, c.pcs, c.volume);
  EXPECT_EQ(c.volume, 42);
  // Bottom, top and one plane per spoke, and the two coordinates of the singular axis.
  EXPECT_EQ(r->report.integer_unknowns, 3 + 2 + 2);
}

TEST(IgmQuantized, PrismAroundValence5SingularEdge) {
  PrismCase c = prism_case(5, {3, 3, 2, 3, 3}, 2);
  const ParamAnalysis pa = analyze(c.prism.pm);
  expect_axis_singular(c.prism.pm, pa, 5, 2);
  auto r = compute_integer_grid_map(c.prism.pm, pa, c.pcs, fast_options());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_quantized_igm(c.prism.pm, *r, c.pcs, c.volume);
  EXPECT_EQ(c.volume, 78);
  EXPECT_EQ(r->report.integer_unknowns, 5 + 2 + 2);
}

TEST(IgmQuantized, ScrambledPrism) {
  PrismCase c = prism_case(5, {3, 3, 2, 3, 3}, 2);
  std::vector<Rotation> rot;
  const ParamMesh scr = test::scramble_charts(c.prism.pm, 3, &rot);
  for (PathConstraint& pc : c.pcs.constraints) {
    const Rotation r = rot[pc.tet_to];
    const auto cons = pc.constrained;
    pc.offset = r.apply(pc.offset);
    for (int i = 0; i < 3; ++i) pc.constrained[i] = cons[r.axis(i)];
  }
  const ParamAnalysis pa = analyze(scr);
  expect_axis_singular(scr, pa, 5, 2);
  auto r = compute_integer_grid_map(scr, pa, c.pcs, fast_options());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_quantized_igm(scr, *r, c.pcs, c.volume);
}

// A ring: x = 0 and x = a identified, the seam carries the translation -a (5/2 * scale 2 = 5).
struct RingCase {
  test::Ring ring;
  PathConstraintSet pcs;
};

RingCase ring_case(int length, std::array<bool, 3> cycle_components) {
  RingCase c{test::make_ring(8, 2, 2, Rational(5, 2), Rational(1), Rational(1)), {}};
  const test::Ring& g = c.ring;
  const TetMesh& m = g.pm.mesh;
  const int root = g.vertex(0, 0, 0);
  auto in_cell = [&](int x) { return [&, x](int t) { return g.cell_x_of_tet[t] == x; }; };
  auto seam = [&](int f) {
    const int a = m.halfface_tet(2 * f), b = m.halfface_tet(2 * f + 1);
    if (b < 0) return false;
    const int xa = g.cell_x_of_tet[a], xb = g.cell_x_of_tet[b];
    return (xa == 0 && xb == g.nx - 1) || (xb == 0 && xa == g.nx - 1);
  };
  c.pcs.root_vertex = root;
  c.pcs.root_tet = tet_with_vertex(m, root, in_cell(0));
  c.pcs.scale = 2;
  const int outer = g.vertex(0, g.ny, 0), top = g.vertex(0, 0, g.nz);
  c.pcs.constraints.push_back(make_constraint(m, root, c.pcs.root_tet, outer,
                                              tet_with_vertex(m, outer, in_cell(0)), Vec3i(0, 2, 0),
                                              {false, true, true}));
  c.pcs.constraints.push_back(make_constraint(m, root, c.pcs.root_tet, top,
                                              tet_with_vertex(m, top, in_cell(0)), Vec3i(0, 0, 2),
                                              {false, true, true}));
  // The cycle: the long way around to the copy of the root across the seam.
  c.pcs.constraints.push_back(make_constraint(m, root, c.pcs.root_tet, root,
                                              tet_with_vertex(m, root, in_cell(g.nx - 1)),
                                              Vec3i(length, 0, 0), cycle_components, seam));
  return c;
}

TEST(IgmQuantized, RingTranslationBecomesTheCycleLength) {
  for (int length : {5, 4, 7}) {
    RingCase c = ring_case(length, {true, true, true});
    const ParamAnalysis pa = analyze(c.ring.pm);
    ASSERT_GT(pa.non_identity_transitions(), 0);
    auto r = compute_integer_grid_map(c.ring.pm, pa, c.pcs, fast_options());
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_quantized_igm(c.ring.pm, *r, c.pcs, Rational(4 * length));
    EXPECT_EQ(r->report.integer_unknowns, 4 + 1);  // four planes and the seam translation
    // The seam translation is exactly the cycle length.
    const ParamAnalysis pa_out = analyze(r->map);
    ASSERT_FALSE(pa_out.transitions.empty());
    for (const auto& [f, tr] : pa_out.transitions) {
      EXPECT_TRUE(tr.rotation.is_identity());
      EXPECT_EQ(abs(tr.translation[0]), length);
      EXPECT_EQ(tr.translation[1], 0);
      EXPECT_EQ(tr.translation[2], 0);
    }
  }
}

TEST(IgmQuantized, ReportsIntegerUnknownsLeftFree) {
  // Without the cycle the seam translation along the ring is free. (Its other two components
  // are implied: the planes y = 0 and z = 0 close up around the ring.)
  RingCase c = ring_case(5, {true, false, false});
  auto only_x = compute_integer_grid_map(c.ring.pm, analyze(c.ring.pm), c.pcs, fast_options());
  ASSERT_TRUE(only_x.ok()) << only_x.error().message;
  EXPECT_TRUE(only_x->report.valid_igm);
  EXPECT_EQ(only_x->report.volume, 20);
  c.pcs.constraints.pop_back();
  auto r = compute_integer_grid_map(c.ring.pm, analyze(c.ring.pm), c.pcs, fast_options());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::StageFailed);
  EXPECT_NE(r.error().message.find("free"), std::string::npos) << r.error().message;
  // A prism without the constraint to the top of the axis leaves the top plane free.
  PrismCase p = prism_case(3, {3, 2, 3}, 2);
  p.pcs.constraints.pop_back();
  auto rp = compute_integer_grid_map(p.prism.pm, analyze(p.prism.pm), p.pcs, fast_options());
  ASSERT_FALSE(rp.ok());
  EXPECT_NE(rp.error().message.find("free"), std::string::npos) << rp.error().message;
}

TEST(IgmQuantized, RejectsInconsistentConstraints) {
  BoxCase c = box_case({3, 2, 2});
  PathConstraint dup = c.pcs.constraints[0];
  dup.offset = Vec3i(4, 0, 0);
  c.pcs.constraints.push_back(dup);
  auto r = compute_integer_grid_map(c.pm, analyze(c.pm), c.pcs, fast_options());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::StageFailed);
  EXPECT_NE(r.error().message.find("path constraint 3"), std::string::npos) << r.error().message;
}

TEST(IgmQuantized, RejectsBrokenPaths) {
  BoxCase c = box_case({3, 2, 2});
  c.pcs.constraints[1].halffaces.pop_back();
  auto r = compute_integer_grid_map(c.pm, analyze(c.pm), c.pcs, fast_options());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("path constraint 1"), std::string::npos) << r.error().message;
}

TEST(IgmQuantized, RejectsNonSeamlessInput) {
  BoxCase c = box_case({3, 2, 2});
  std::vector<Vec3Q> chart = c.pm.chart;
  chart[0][0] += Rational(1, 1000);
  auto broken = make_param_mesh(c.pm.mesh.positions(), c.pm.mesh.tets(), chart);
  ASSERT_TRUE(broken.ok());
  auto r = compute_integer_grid_map(*broken, analyze(*broken), c.pcs, fast_options());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
}

// Rounding baseline on the same inputs: the integers are the rounded scaled extents.
TEST(IgmRounding, BoxExtentsAreRounded) {
  BoxSpec spec;
  spec.scale = Rational(1);
  const ParamMesh pm = test::make_box(spec);
  const ParamAnalysis pa = analyze(pm);
  RoundingOptions o;
  o.injectivity.stiffening_iterations = 5;
  for (double s : {2.0, 1.9, 3.1}) {
    o.scale = s;
    auto r = compute_rounding_igm(pm, pa, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const long ex = std::lround(1.5 * s), ey = std::lround(1.0 * s), ez = std::lround(1.2 * s);
    EXPECT_TRUE(r->report.valid_igm) << r->report.check.reason;
    EXPECT_EQ(r->report.volume, Rational(ex * ey * ez)) << "scale " << s;
    EXPECT_EQ(r->report.non_integer_dependents, 0);
  }
}

TEST(IgmRounding, ConjugateGradientUpdatesAndFixedIntegerStiffening) {
  const test::Prism p = test::make_prism({});
  const ParamAnalysis pa = analyze(p.pm);
  RoundingOptions o;
  o.scale = 2;
  o.injectivity.stiffening_iterations = 3;
  o.full_resolve = false;
  o.stiffen_around_rounding = false;
  auto r = compute_rounding_igm(p.pm, pa, o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->report.valid_igm) << r->report.check.reason;
  EXPECT_EQ(r->report.volume, Rational(3 * 3 * 3 * 2));  // 3 wedges of 3 x 3 x 2
}

TEST(IgmRounding, ScrambledBoxAndPrismAndRing) {
  RoundingOptions o;
  o.injectivity.stiffening_iterations = 5;
  o.scale = 2;
  {
    BoxSpec spec;
    const ParamMesh scr = test::scramble_charts(test::make_box(spec), 11);
    auto r = compute_rounding_igm(scr, analyze(scr), o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r->report.valid_igm) << r->report.check.reason;
    EXPECT_EQ(r->report.volume, Rational(3 * 2 * 2));
  }
  {
    test::PrismSpec spec;
    spec.k = 5;
    const test::Prism p = test::make_prism(spec);  // side 7/5 * 2 -> 3, height 9/10 * 2 -> 2
    auto r = compute_rounding_igm(p.pm, analyze(p.pm), o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r->report.valid_igm) << r->report.check.reason;
    EXPECT_EQ(r->report.volume, Rational(5 * 3 * 3 * 2));
  }
  {
    const test::Ring g = test::make_ring(8, 2, 2, Rational(9, 4), Rational(1), Rational(1));
    auto r = compute_rounding_igm(g.pm, analyze(g.pm), o);  // 4.5 -> 4 or 5 around
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r->report.valid_igm) << r->report.check.reason;
    EXPECT_TRUE(r->report.volume == 16 || r->report.volume == 20) << to_string(r->report.volume);
  }
}

TEST(CoarsestSearch, FindsTheThresholdOfAMonotonePredicate) {
  const auto valid_above = [](double threshold) {
    return [threshold](double n) -> Result<bool> { return n >= threshold; };
  };
  const CoarsestSearch s = find_coarsest_valid(valid_above(137), 1, 1e5, 0.05);
  EXPECT_GE(s.hexes, 137);
  EXPECT_LE(s.hexes, 137 * 1.05 * 1.05);
  EXPECT_LE(s.evaluations, 24);
  for (const auto& [n, ok] : s.probes) EXPECT_EQ(ok, n >= 137);
  EXPECT_EQ(find_coarsest_valid(valid_above(1e9), 1, 1e5).hexes, 0);  // never valid in range
  EXPECT_EQ(find_coarsest_valid(valid_above(0), 1, 1e5).hexes, 1);
  // Errors count as invalid.
  const CoarsestSearch e = find_coarsest_valid(
      [](double) -> Result<bool> { return make_error(ErrorCode::StageFailed, "x"); }, 1, 10);
  EXPECT_EQ(e.hexes, 0);
}

}  // namespace
}  // namespace hexquant
