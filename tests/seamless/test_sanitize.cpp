// SPDX-License-Identifier: MIT
// Sanitization: no-op on exact maps; floating-point maps (real and synthetic, perturbed by
// 1e-9 .. 1e-7 of the parametric bounding box) come back truly seamless, positively oriented,
// close to the input and with the singular structure of the unperturbed map; maps that are not
// nearly seamless give the named failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/predicates.h"
#include "seamless/seamless.h"
#include "seamless/synthetic.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

// Asserts every postcondition of a successful sanitization of `noisy`, whose exact original is
// `exact` (same mesh): exact check, orientation, displacement, singular structure.
void expect_sanitized(const ParamMesh& exact, const ParamMesh& noisy, const SanitizeResult& r,
                      const std::string& what) {
  const SanitizeReport& rep = r.report;
  EXPECT_TRUE(rep.ran) << what;
  EXPECT_FALSE(rep.already_seamless) << what;
  // Independent re-verification (not the report's own verdict).
  const ParamAnalysis pa = analyze(r.mesh);
  const SeamlessCheck c = check_truly_seamless(r.mesh, pa);
  EXPECT_TRUE(c.ok()) << what << ": " << c.message();
  EXPECT_TRUE(rep.verification.ok()) << what;
  for (int t = 0; t < r.mesh.mesh.n_tets(); ++t) {
    ASSERT_EQ(
        orient3d(r.mesh.param(t, 0), r.mesh.param(t, 1), r.mesh.param(t, 2), r.mesh.param(t, 3)),
        Sign::Positive)
        << what << ": tet " << t;
  }
  // Displacement, recomputed from the charts (no re-charting here).
  const double diag = test::param_bbox_diagonal(noisy);
  double max_d = 0;
  for (std::size_t i = 0; i < noisy.chart.size(); ++i) {
    const Vec3Q d = r.mesh.chart[i] - noisy.chart[i];
    max_d = std::max(max_d, norm(to_double(d)));
  }
  EXPECT_LE(max_d, 1e-5 * diag) << what;
  EXPECT_NEAR(rep.max_displacement, max_d, 1e-12 * diag) << what;
  EXPECT_NEAR(rep.max_displacement_relative, max_d / diag, 1e-12) << what;
  // The singular structure of the exact original (= the snapped classification).
  const ParamAnalysis pa0 = analyze(exact);
  EXPECT_EQ(test::singular_valences(pa), test::singular_valences(pa0)) << what;
  EXPECT_EQ(pa.singular_nodes.size(), pa0.singular_nodes.size()) << what;
  // The cut structure too: the non-identity faces of the original are exactly the cut faces.
  EXPECT_EQ(rep.cut_faces, pa0.non_identity_transitions()) << what;
  EXPECT_EQ(pa.non_identity_transitions(), pa0.non_identity_transitions()) << what;
  EXPECT_TRUE(rep.double_exact) << what;
  EXPECT_TRUE(is_double_exact(r.mesh)) << what;
}

// The seamlessness part of sanitization alone (no snapping to the structure, which moves vertices
// by up to its tolerance of the local edge length; test_structure.cpp covers it).
SanitizeOptions seamless_only() {
  SanitizeOptions o;
  o.structure_tolerance = 0;
  return o;
}

ParamMesh load(const std::string& rel) {
  auto pm = load_param_mesh(test::data_path(rel));
  EXPECT_TRUE(pm.ok()) << pm.error().message;
  return std::move(pm).value();
}

TEST(Sanitize, ExactTestMapsAreANoOp) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* name : {"mc3d-tests/hand.hexex", "mc3d-tests/fancy_ring.hexex"}) {
    const ParamMesh pm = load(name);
    auto r = sanitize(pm, seamless_only());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_FALSE(r->report.ran);
    EXPECT_TRUE(r->report.already_seamless);
    EXPECT_TRUE(r->report.verification.ok());
    EXPECT_EQ(r->report.max_displacement, 0.0);
    EXPECT_TRUE(r->mesh.chart == pm.chart) << name;
    EXPECT_TRUE(r->report.double_exact);  // TrulySeamless3D wrote them double-exact
  }
}

TEST(Sanitize, PerturbedHand) {
  HEXQUANT_REQUIRE_DATA();
  const ParamMesh exact = load("mc3d-tests/hand.hexex");
  for (double a : {1e-9, 1e-7}) {
    const ParamMesh noisy = test::perturb(exact, a, 1);
    ASSERT_FALSE(check_truly_seamless(noisy, analyze(noisy)).ok());
    auto r = sanitize(noisy, seamless_only());
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_sanitized(exact, noisy, *r, "hand " + std::to_string(a));
    EXPECT_GT(r->report.cut_sheets, 0);
    EXPECT_GT(r->report.nodes, 0);
    EXPECT_GT(r->report.equations, 0);
  }
}

TEST(Sanitize, PerturbedFancyRing) {
  HEXQUANT_REQUIRE_DATA();
  const ParamMesh exact = load("mc3d-tests/fancy_ring.hexex");
  const ParamMesh noisy = test::perturb(exact, 1e-8, 2);
  auto r = sanitize(noisy, seamless_only());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_sanitized(exact, noisy, *r, "fancy_ring");
  // A ring: one cut sheet closes the chart around the hole.
  EXPECT_EQ(r->report.cut_sheets, 1);
}

TEST(Sanitize, PerturbedSamplesWithFeatures) {
  HEXQUANT_REQUIRE_DATA();
  // s01b has interior feature faces; s07c and s02c have cut sheets and feature curves.
  for (const char* rel :
       {"mc3d-samples/hex-me/s01b_cube_MC.hexex", "mc3d-samples/hex-me/s07c_notch_MC.hexex",
        "mc3d-samples/hex-me/s02c_prism_MC.hexex"}) {
    const ParamMesh exact = load(rel);
    const ParamMesh noisy = test::perturb(exact, 1e-8, 3);
    auto r = sanitize(noisy, seamless_only());
    ASSERT_TRUE(r.ok()) << rel << ": " << r.error().message;
    expect_sanitized(exact, noisy, *r, rel);
    EXPECT_GT(r->report.branches, 0);
  }
  const ParamMesh s01b = load("mc3d-samples/hex-me/s01b_cube_MC.hexex");
  auto r = sanitize(test::perturb(s01b, 1e-8, 3), seamless_only());
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r->report.feature_sheets, 0);
}

TEST(Sanitize, NeedleFacesAreDecidedByTheirNeighbours) {
  HEXQUANT_REQUIRE_DATA();
  // Both files have needle faces (e.g. longest edge 13.4, width 2e-6 in femur_polycube): two
  // coordinates, or two rotations, fit such a face nearly equally, so the per-face criterion
  // alone would call it ambiguous; its neighbours decide.
  const struct {
    const char* file;
    double noise;
  } cases[] = {
      {"mc3d-samples/metamesh-guided-hexalab/"
       "2016_-_Polycube_simplification_for_coarse_layouts_of_surfaces_and_volumes_femur_polycube_"
       "out_MC.hexex",
       1e-9},
      {"mc3d-samples/hex-me/n13u_acute_line_MC.hexex", 1e-7},
  };
  for (const auto& c : cases) {
    const ParamMesh exact = load(c.file);
    const ParamMesh noisy = test::perturb(exact, c.noise, 99);
    auto r = sanitize(noisy, seamless_only());
    ASSERT_TRUE(r.ok()) << c.file << ": " << r.error().message;
    expect_sanitized(exact, noisy, *r, c.file);
  }
}

TEST(Sanitize, SingularPrismsWithNoise) {
  for (int wedges : {3, 5}) {
    const ParamMesh exact = test::wedge_prism(wedges, 3, 3);
    const auto v = test::singular_valences(analyze(exact));
    ASSERT_EQ(v.at({false, wedges}), 3) << "the z axis: 3 interior edges of valence " << wedges;
    for (double a : {1e-9, 1e-8, 1e-7}) {
      const ParamMesh noisy = test::perturb(exact, a, 4);
      auto r = sanitize(noisy, seamless_only());
      ASSERT_TRUE(r.ok()) << r.error().message;
      expect_sanitized(exact, noisy, *r, "prism " + std::to_string(wedges));
    }
  }
}

TEST(Sanitize, BoundaryFoldIsAlignedExplicitly) {
  // A slit prism: the z axis is a boundary edge chain of 4 quarter turns (a full-turn fold),
  // seen by a single boundary plane per side, so its alignment needs an explicit constraint.
  const ParamMesh exact = test::wedge_prism(4, 3, 2, /*slit=*/true);
  ASSERT_EQ(test::singular_valences(analyze(exact)).at({true, 4}), 2);
  const ParamMesh noisy = test::perturb(exact, 1e-7, 15);
  auto r = sanitize(noisy, seamless_only());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_sanitized(exact, noisy, *r, "slit prism");
  EXPECT_EQ(r->report.extra_edge_constraints, 0);
}

TEST(Sanitize, IdentityHolonomySingularEdgeIsAlignedInASecondRound) {
  // Eight quarter wedges: the z axis turns twice around (8 quarter turns) with identity
  // holonomy, so the transitions do not pin it to a line; the check finds it unaligned after the
  // first solve and the second round aligns it explicitly.
  const ParamMesh exact = test::wedge_prism(8, 2, 2);
  const auto pa0 = analyze(exact);
  ASSERT_EQ(test::singular_valences(pa0).at({false, 8}), 2);
  const ParamMesh noisy = test::perturb(exact, 1e-7, 16);
  auto r = sanitize(noisy, seamless_only());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_sanitized(exact, noisy, *r, "8-wedge prism");
  EXPECT_EQ(r->report.extra_edge_constraints, 2);
}

TEST(Sanitize, ScrambledChartsWithNoise) {
  // Random rotations + dyadic translations per region and per tet: the map stays exactly
  // seamless with many more non-identity transitions.
  for (int regions : {6, 0}) {
    const ParamMesh exact = test::scramble(test::wedge_prism(3, 3, 2), regions, 5);
    ASSERT_TRUE(check_truly_seamless(exact, analyze(exact)).ok());
    const ParamMesh noisy = test::perturb(exact, 1e-8, 6);
    auto r = sanitize(noisy, seamless_only());
    ASSERT_TRUE(r.ok()) << r.error().message;
    expect_sanitized(exact, noisy, *r, "scrambled " + std::to_string(regions));
  }
}

TEST(Sanitize, RechartingLeavesOnlyTheCutGraph) {
  const ParamMesh exact = test::scramble(test::wedge_prism(5, 3, 2), 0, 7);
  const ParamMesh noisy = test::perturb(exact, 1e-8, 8);
  auto plain = sanitize(noisy);
  SanitizeOptions o;
  o.recharts = true;
  auto rech = sanitize(noisy, o);
  ASSERT_TRUE(plain.ok() && rech.ok());
  EXPECT_TRUE(rech->report.recharted);
  EXPECT_TRUE(rech->report.verification.ok());
  // Every interior face is a cut face in the per-tet scramble; a spanning tree removes most.
  const int interior = exact.mesh.n_faces() - exact.mesh.n_boundary_faces();
  EXPECT_EQ(plain->report.cut_faces, interior);
  EXPECT_LT(rech->report.cut_faces, interior / 10);
  EXPECT_LT(rech->report.cut_sheets, plain->report.cut_sheets);
  const ParamAnalysis pa = analyze(rech->mesh);
  EXPECT_TRUE(check_truly_seamless(rech->mesh, pa).ok());
  EXPECT_EQ(test::singular_valences(pa), test::singular_valences(analyze(exact)));
  EXPECT_EQ(pa.non_identity_transitions(), rech->report.cut_faces);
  EXPECT_LE(rech->report.max_displacement_relative, 1e-5);
  EXPECT_GT(rech->report.max_displacement_relative, 0.0);
}

TEST(Sanitize, IdempotentOnItsOwnOutput) {
  const ParamMesh exact = test::wedge_prism(3, 2, 2);
  auto r1 = sanitize(test::perturb(exact, 1e-8, 9));
  ASSERT_TRUE(r1.ok());
  auto r2 = sanitize(r1->mesh);
  ASSERT_TRUE(r2.ok());
  EXPECT_FALSE(r2->report.ran);
  SanitizeOptions force;
  force.force = true;
  auto r3 = sanitize(r1->mesh, force);
  ASSERT_TRUE(r3.ok()) << r3.error().message;
  EXPECT_TRUE(r3->report.ran);
  EXPECT_TRUE(r3->report.already_seamless);
  EXPECT_TRUE(r3->mesh.chart == r1->mesh.chart);  // the grid values are a fixed point
  EXPECT_EQ(r3->report.max_displacement, 0.0);
}

TEST(Sanitize, EnsureTrulySeamlessInPlace) {
  const ParamMesh exact = test::wedge_prism(5, 2, 2);
  ParamMesh pm = test::perturb(exact, 1e-8, 10);
  ParamAnalysis pa;
  auto s = ensure_truly_seamless(pm, {}, &pa);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(s->ran);
  EXPECT_TRUE(check_truly_seamless(pm, analyze(pm)).ok());
  EXPECT_EQ(pa.singular_edges.size(), analyze(exact).singular_edges.size());
  EXPECT_GT(s->max_displacement, 0.0);
  const std::string line = s->line();
  EXPECT_EQ(line.rfind("sanitize: ran, max displacement ", 0), 0u) << line;
  EXPECT_NE(line.find(" of bbox), "), std::string::npos) << line;
  // A second call is a no-op.
  auto s2 = ensure_truly_seamless(pm);
  ASSERT_TRUE(s2.ok());
  EXPECT_FALSE(s2->ran);
  EXPECT_EQ(s2->line().rfind("sanitize: skipped (already truly seamless), ", 0), 0u);
}

// --- Failures -------------------------------------------------------------------------------

TEST(SanitizeFailure, LargeNoiseIsNotNearlySeamless) {
  const ParamMesh exact = test::box_grid(3, 3, 2);
  const ParamMesh noisy = test::perturb_local(exact, 0.1, 11);  // 1e-1 of the edge lengths
  auto r = sanitize(noisy, seamless_only());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::SanitizeFailed);
  EXPECT_NE(r.error().message.find("input is not nearly seamless"), std::string::npos);
  EXPECT_NE(r.error().message.find("face "), std::string::npos) << r.error().message;
  EXPECT_FALSE(r.error().offending.empty());
}

TEST(SanitizeFailure, RotatedFaceIsAmbiguous) {
  // Rotate the chart of one interior tet by 45 degrees about w: its faces match the identity and
  // the quarter turn equally well.
  ParamMesh pm = test::perturb(test::box_grid(3, 3, 3), 1e-9, 12);
  int t = -1;
  for (int k = 0; k < pm.mesh.n_tets() && t < 0; ++k) {
    bool interior = true;
    for (int i = 0; i < 4; ++i)
      interior = interior && !pm.mesh.is_boundary_face(pm.mesh.tet_face(k, i));
    if (interior) t = k;
  }
  ASSERT_GE(t, 0) << "a tet without boundary faces";
  const double c = std::cos(std::numbers::pi / 4), s = std::sin(std::numbers::pi / 4);
  for (int i = 0; i < 4; ++i) {
    Vec3d& x = pm.chart_d[4 * t + i];
    x = {c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]};
    pm.chart[4 * t + i] = {from_double(x[0]), from_double(x[1]), from_double(x[2])};
  }
  auto r = sanitize(pm);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::SanitizeFailed);
  EXPECT_NE(r.error().message.find("rotation snapping is ambiguous at face "), std::string::npos)
      << r.error().message;
  // The offending faces are exactly the four faces of the rotated tet.
  std::vector<int> faces;
  for (int i = 0; i < 4; ++i) faces.push_back(pm.mesh.tet_face(t, i));
  std::vector<int> got = r.error().offending;
  std::sort(faces.begin(), faces.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, faces);
}

TEST(SanitizeFailure, FlippedInputTetsAreListed) {
  ParamMesh pm = test::perturb(test::box_grid(2, 1, 1), 1e-9, 13);
  std::swap(pm.chart[4 * 3 + 1], pm.chart[4 * 3 + 2]);
  std::swap(pm.chart_d[4 * 3 + 1], pm.chart_d[4 * 3 + 2]);
  auto r = sanitize(pm);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("input has 1 flipped and 0 degenerate tets"), std::string::npos)
      << r.error().message;
  EXPECT_EQ(r.error().offending, std::vector<int>{3});
}

// True iff every tet of `pm` is positive (exact orient3d).
bool all_positive(const ParamMesh& pm) {
  for (int t = 0; t < pm.mesh.n_tets(); ++t)
    if (orient3d(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3)) != Sign::Positive)
      return false;
  return true;
}

TEST(Sanitize, SliverUnderTheSnappedPlaneIsRepaired) {
  // 2x2x2 box whose center vertex sits at height 1e-9 over the bottom face: the tets between it
  // and the bottom are slivers. The bottom face is wavy at the 1e-9 level (valid input: the
  // sliver apexes lie above their own triangles), but its snapped plane, the mean height
  // 2.1e-9, passes above the center vertex: the solve flips the 8 slivers (femur_polycube_out
  // at 1e-7 in small). The center's coordinates are free (no equation fixes them), so the
  // repair lifts it over the plane, by about the noise.
  ParamMesh pm = test::box_grid(2, 2, 2);
  for (int t = 0; t < pm.mesh.n_tets(); ++t) {
    for (int i = 0; i < 4; ++i) {
      Vec3d x = pm.chart_d[4 * t + i];
      if (x[2] == 0) x[2] = (x[0] == 1 && x[1] == 1) ? -5e-9 : 3e-9;
      if (x == Vec3d{1, 1, 1}) x[2] = 1e-9;
      pm.chart_d[4 * t + i] = x;
      pm.chart[4 * t + i] = {from_double(x[0]), from_double(x[1]), from_double(x[2])};
    }
  }
  pm.rational_tokens = false;
  const ParamAnalysis pa = analyze(pm);
  ASSERT_EQ(pa.inverted_tets + pa.degenerate_tets, 0);
  auto r = sanitize(pm);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->report.repaired_tets, 8);
  EXPECT_EQ(r->report.repaired_vertices, 1);
  EXPECT_TRUE(check_truly_seamless(r->mesh, analyze(r->mesh)).ok());
  EXPECT_TRUE(all_positive(r->mesh));
  // Within the noise: every value moved by at most a few times the 8e-9 of the input's waves.
  EXPECT_LE(r->report.max_displacement, 5e-8);
  // The bottom is one plane below the center vertex, the center's x and y are kept.
  for (int t = 0; t < r->mesh.mesh.n_tets(); ++t) {
    for (int i = 0; i < 4; ++i) {
      const Vec3d x = r->mesh.param_d(t, i), x0 = pm.param_d(t, i);
      if (x0[0] == 1 && x0[1] == 1 && x0[2] == 1e-9) {
        EXPECT_EQ(x[0], 1.0);
        EXPECT_EQ(x[1], 1.0);
      }
    }
  }
}

TEST(Sanitize, SliverFlippedByTheMeanOfItsCopiesIsRepaired) {
  // The pattern of a float-born sliver thinner than the noise: the center vertex of a 2x2x2 box
  // lies at 2^-23 (1.2e-7) from the side x = 2, so the tets between it and that side are slivers.
  // Each sliver's own copy of the center is at that height (the sliver is positive), the copies
  // in the other tets 3 x 2^-23 beyond the side (those tets are fat and stay positive). Every tet
  // of the input is positive, but the mean of the copies lies beyond the side: the slivers flip.
  ParamMesh pm = test::box_grid(2, 2, 2);
  const double h = std::ldexp(1.0, -23);
  const TetMesh& m = pm.mesh;
  int center = -1;
  for (int t = 0; t < m.n_tets() && center < 0; ++t)
    for (int i = 0; i < 4; ++i)
      if (pm.param_d(t, i) == Vec3d{1, 1, 1}) center = m.tet(t)[i];
  ASSERT_GE(center, 0);
  // Exact map: the center at (2 - h, 1, 1) in every copy.
  for (int t : m.vertex_tets(center)) {
    const int c = 4 * t + m.local_vertex(t, center);
    pm.chart_d[c] = {2 - h, 1, 1};
  }
  int slivers = 0;
  for (int t : m.vertex_tets(center)) {
    const int c = 4 * t + m.local_vertex(t, center);
    bool sliver = true;  // the face opposite the center lies on x = 2
    for (int i = 0; i < 4; ++i)
      if (4 * t + i != c) sliver = sliver && pm.chart_d[4 * t + i][0] == 2;
    slivers += sliver;
    if (!sliver) pm.chart_d[c][0] = 2 + 3 * h;
  }
  ASSERT_GT(slivers, 0);
  for (std::size_t i = 0; i < pm.chart.size(); ++i)
    pm.chart[i] = {from_double(pm.chart_d[i][0]), from_double(pm.chart_d[i][1]),
                   from_double(pm.chart_d[i][2])};
  pm.rational_tokens = false;
  ASSERT_TRUE(all_positive(pm));
  // The mean of the copies of the center is beyond the side.
  double mean = 0;
  for (int t : m.vertex_tets(center)) mean += pm.param_of(t, center)[0].get_d();
  mean /= static_cast<double>(m.vertex_tets(center).size());
  ASSERT_GT(mean, 2.0);
  auto r = sanitize(pm);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->report.repaired_tets, slivers);
  EXPECT_EQ(r->report.repaired_vertices, 1);
  EXPECT_TRUE(check_truly_seamless(r->mesh, analyze(r->mesh)).ok());
  EXPECT_TRUE(all_positive(r->mesh));
  // The center is one point inside the box, within a few noise amplitudes of its copies.
  for (int t : m.vertex_tets(center)) {
    const Vec3d x = r->mesh.param_d(t, m.local_vertex(t, center));
    EXPECT_LT(x[0], 2.0);
    EXPECT_GT(x[0], 2 - 10 * h);
  }
  EXPECT_LE(r->report.max_displacement, 10 * h);
}

TEST(Sanitize, TinyTetUnderTheNoiseTakesTheChartOfItsNeighbours) {
  // An interior tet of a 3x3x3 box shrunk to 1e-5 of its size (every chart the identity), then
  // noise of 5e-6 (1e-6 of the bbox): the noise is as large as the tet, so each of its faces fits
  // many of the 24 rotations nearly equally, and every other face around its edges is one of its
  // own faces too (femur_shell1 and femur_polycube_out at 1e-6 in small): no edge holonomy
  // decides them. The tet is enclosed by undecided faces: its chart is a gauge, decided by the
  // charts of its neighbours, and the map keeps the identity there.
  const ParamMesh grid = test::box_grid(3, 3, 3);
  const TetMesh& m = grid.mesh;
  int tiny = -1;
  for (int t = 0; t < m.n_tets() && tiny < 0; ++t) {
    bool deep = true;
    for (int v : m.tet(t)) deep = deep && !m.is_boundary_vertex(v);
    if (deep) tiny = t;
  }
  ASSERT_GE(tiny, 0) << "a tet with interior vertices only";
  Vec3d c{0, 0, 0};
  for (int i = 0; i < 4; ++i) c += 0.25 * grid.param_d(tiny, i);
  const double s = 1e-5;
  ParamMesh exact = grid;
  for (int t = 0; t < m.n_tets(); ++t)
    for (int i = 0; i < 4; ++i) {
      const int v = m.tet(t)[i];
      if (std::find(m.tet(tiny).begin(), m.tet(tiny).end(), v) == m.tet(tiny).end()) continue;
      const Vec3d x = c + s * (grid.param_d(t, i) - c);
      exact.chart_d[4 * t + i] = x;
      exact.chart[4 * t + i] = {from_double(x[0]), from_double(x[1]), from_double(x[2])};
    }
  ASSERT_TRUE(all_positive(exact));
  const ParamMesh noisy = test::perturb_positive(exact, 1e-6, 21);
  ASSERT_TRUE(all_positive(noisy));
  // The construction: each face of the tiny tet is ambiguous by the snapping criterion (second
  // best residual < snap_margin x best).
  const SanitizeOptions o;
  for (int i = 0; i < 4; ++i) {
    const int f = m.tet_face(tiny, i);
    const auto& fv = m.face_vertices(f);
    const int ta = m.halfface_tet(2 * f), tb = m.halfface_tet(2 * f + 1);
    std::vector<double> res;
    for (int r = 0; r < Rotation::kCount; ++r) {
      const Rotation rot = Rotation::from_index(r);
      double sq = 0;
      for (int j = 0; j < 3; ++j) {
        const int a = fv[j], b = fv[(j + 1) % 3];
        const Vec3d d =
            rot.apply(noisy.param_d(ta, m.local_vertex(ta, b)) -
                      noisy.param_d(ta, m.local_vertex(ta, a))) -
            (noisy.param_d(tb, m.local_vertex(tb, b)) - noisy.param_d(tb, m.local_vertex(tb, a)));
        sq += dot(d, d);
      }
      res.push_back(std::sqrt(sq));
    }
    std::sort(res.begin(), res.end());
    EXPECT_LT(res[1], o.snap_margin * res[0]) << "face " << f << " is ambiguous";
  }
  auto r = sanitize(noisy);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ParamAnalysis pa = analyze(r->mesh);
  EXPECT_TRUE(check_truly_seamless(r->mesh, pa).ok());
  EXPECT_TRUE(all_positive(r->mesh));
  // The same map as the exact one: no cut face, no singularity.
  EXPECT_EQ(pa.non_identity_transitions(), 0);
  EXPECT_EQ(test::singular_valences(pa), test::singular_valences(analyze(exact)));
  EXPECT_LE(r->report.max_displacement, 1e-4);
}

TEST(SanitizeFailure, UnalignedBoundaryIsNotNearlySeamless) {
  // A boundary vertex lifted by 8% of the edge length: its boundary faces are not aligned.
  ParamMesh pm = test::perturb(test::box_grid(2, 2, 2), 1e-9, 14);
  for (int t = 0; t < pm.mesh.n_tets(); ++t) {
    for (int i = 0; i < 4; ++i) {
      Vec3d& x = pm.chart_d[4 * t + i];
      if (std::fabs(x[0] - 1) < 1e-6 && std::fabs(x[1] - 1) < 1e-6 && std::fabs(x[2]) < 1e-6) {
        x[2] = 0.08;
        pm.chart[4 * t + i][2] = from_double(0.08);
      }
    }
  }
  auto r = sanitize(pm);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("is not nearly axis-aligned"), std::string::npos)
      << r.error().message;
}

// --- Pieces ---------------------------------------------------------------------------------

TEST(SanitizeUtil, DoubleExactness) {
  ParamMesh pm = test::box_grid(1, 1, 1);
  EXPECT_TRUE(is_double_exact(pm));
  pm.chart[0][0] = Rational(1, 3);
  pm.chart[0][0].canonicalize();
  EXPECT_FALSE(is_double_exact(pm));
}

}  // namespace
}  // namespace hexquant
