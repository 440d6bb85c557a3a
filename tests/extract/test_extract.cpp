// SPDX-License-Identifier: MIT
// Extraction on synthetic integer-grid maps with known hex meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "extract/extract.h"
#include "extract/igm_builders.h"

namespace hexquant {
namespace {

struct Extracted {
  ExtractResult result;
  HexMeshReport report;
};

Extracted run(const ParamMesh& pm, bool force = false) {
  const ParamAnalysis pa = analyze(pm);
  ExtractOptions o;
  o.force = force;
  auto r = extract_hex_mesh(pm, pa, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  Extracted e{std::move(r).value(), {}};
  e.report = check_hex_mesh(e.result.mesh, map_reference(pm, pa));
  return e;
}

void expect_all_checks_pass(const HexMeshReport& rep) {
  for (const auto& c : rep.checks) EXPECT_TRUE(c.pass) << c.name << ": " << c.detail;
  EXPECT_TRUE(rep.valid_mesh);
}

void expect_unit_cubes(const HexMesh& m) {
  for (int h = 0; h < m.n_hexes(); ++h) {
    const auto x = hex_corners(m, h);
    EXPECT_DOUBLE_EQ(scaled_jacobian(x), 1.0) << "hex " << h;
  }
}

std::int64_t count(const HexMeshReport& r, bool boundary, int valence) {
  const auto it = r.singular_edges.find({boundary, valence});
  return it == r.singular_edges.end() ? 0 : it->second;
}

TEST(Extract, UnitCubeFiveTetsScaled) {
  for (int n : {1, 2, 3, 5}) {
    const Extracted e = run(test::cube5(n));
    EXPECT_EQ(e.result.mesh.n_hexes(), n * n * n) << "n = " << n;
    EXPECT_EQ(e.result.mesh.n_vertices(), (n + 1) * (n + 1) * (n + 1));
    EXPECT_EQ(e.result.stats.skipped_cells(), 0);
    expect_all_checks_pass(e.report);
    EXPECT_DOUBLE_EQ(e.report.quality.min_sj, 1.0);
    EXPECT_DOUBLE_EQ(e.report.quality.mean_sj, 1.0);
    // Hex vertices are the pre-images of the grid points: (i, j, k) / n.
    for (const Vec3d& p : e.result.mesh.vertices)
      for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(p[c] * n, std::round(p[c] * n));
  }
}

TEST(Extract, UnitCubeSixTetsScaled) {
  for (int n : {1, 4}) {
    const Extracted e = run(test::cube6(n));
    EXPECT_EQ(e.result.mesh.n_hexes(), n * n * n);
    expect_all_checks_pass(e.report);
    expect_unit_cubes(e.result.mesh);
  }
}

TEST(Extract, Box3x2x2) {
  const Extracted e = run(test::kuhn_box(3, 2, 2));
  EXPECT_EQ(e.result.mesh.n_hexes(), 12);
  EXPECT_EQ(e.result.mesh.n_vertices(), 4 * 3 * 3);
  expect_all_checks_pass(e.report);
  expect_unit_cubes(e.result.mesh);
  EXPECT_EQ(e.report.quality.negative, 0);
  EXPECT_EQ(e.report.quality.histogram[QualityStats::kBins - 1], 12);
  // A box's only singular edges are its 12 convex edges: 4 * (3 + 2 + 2) hex edges.
  EXPECT_EQ(count(e.report, true, 1), 28);
  EXPECT_EQ(e.report.singular_edges.size(), 1u);
  EXPECT_NEAR(e.report.hex_volume, 12.0, 1e-12);
}

TEST(Extract, FineTetsCoarseGrid) {
  // 2 x 2 x 2 sub-cubes per hex (48 tets per hex) and grid points on tet vertices only.
  const Extracted e = run(test::kuhn_box(3, 2, 2, 2));
  EXPECT_EQ(e.result.mesh.n_hexes(), 12);
  expect_all_checks_pass(e.report);
  expect_unit_cubes(e.result.mesh);
  // Large tets: scale 3 puts grid points inside tets, on faces and edges.
  const Extracted big = run(test::kuhn_box(2, 1, 1, 1, 3));
  EXPECT_EQ(big.result.mesh.n_hexes(), 2 * 27);
  expect_all_checks_pass(big.report);
  expect_unit_cubes(big.result.mesh);
}

TEST(Extract, RandomRechartingGivesTheSameMesh) {
  const ParamMesh base = test::kuhn_box(3, 2, 2, 2);
  const Extracted ref = run(base);
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const ParamMesh pm = test::rechart(base, seed);
    const ParamAnalysis pa = analyze(pm);
    ASSERT_GT(pa.non_identity_transitions(), pm.mesh.n_faces() / 2);  // really re-charted
    const Extracted e = run(pm);
    EXPECT_EQ(e.result.mesh.n_hexes(), 12);
    expect_all_checks_pass(e.report);
    expect_unit_cubes(e.result.mesh);
    // Same vertices exactly (pre-images do not depend on the charts).
    auto a = ref.result.mesh.vertices, b = e.result.mesh.vertices;
    auto less = [](const Vec3d& x, const Vec3d& y) { return x.c < y.c; };
    std::sort(a.begin(), a.end(), less);
    std::sort(b.begin(), b.end(), less);
    EXPECT_TRUE(a == b);
  }
  const Extracted big = run(test::rechart(test::cube5(4), 7));
  EXPECT_EQ(big.result.mesh.n_hexes(), 64);
  expect_all_checks_pass(big.report);
  expect_unit_cubes(big.result.mesh);
}

TEST(Extract, LargeCoordinatesAndDenominators) {
  const ParamMesh base = test::kuhn_box(2, 2, 1, 2);
  const Extracted ref = run(base);
  EXPECT_EQ(ref.result.stats.exact_fallback_tets, 0);
  // Translations near 2^45: each tet's chart is shifted by an integer offset first, so the
  // 128-bit path still applies.
  const Extracted big = run(test::rechart(base, 9, std::int64_t{1} << 45));
  EXPECT_EQ(big.result.stats.exact_fallback_tets, 0);
  EXPECT_EQ(big.result.mesh.n_hexes(), 4);
  expect_all_checks_pass(big.report);
  auto a = ref.result.mesh.vertices, b = big.result.mesh.vertices;
  auto less = [](const Vec3d& x, const Vec3d& y) { return x.c < y.c; };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  EXPECT_TRUE(a == b);
  // Huge denominators need the GMP path: interior vertices off the grid planes moved by
  // multiples of 3^-30 (> 2^36: GMP for the piece extractor) or 3^-42 (> 2^60: GMP for the
  // raster extractor too). Both extractors give the same mesh.
  for (const char* den : {"205891132094649", "109418989131512359209"}) {  // 3^30, 3^42
    std::vector<Vec3Q> chart = base.chart;
    const Rational eps(1, mpz_class(den));
    for (auto& u : chart) {
      bool all_half = true;
      for (int c = 0; c < 3; ++c) all_half = all_half && u[c].get_den() == 2;
      if (all_half)
        for (int c = 0; c < 3; ++c) u[c] += (c + 1) * eps;
    }
    auto pm = make_param_mesh(base.mesh.positions(), base.mesh.tets(), chart);
    ASSERT_TRUE(pm.ok());
    const ParamAnalysis pa = analyze(*pm);
    for (ExtractMethod method : {ExtractMethod::Pieces, ExtractMethod::Raster}) {
      ExtractOptions o;
      o.method = method;
      auto r = extract_hex_mesh(*pm, pa, o);
      ASSERT_TRUE(r.ok());
      const bool gmp_expected = method == ExtractMethod::Pieces || den[0] == '1';
      EXPECT_EQ(r->stats.exact_fallback_tets > 0, gmp_expected) << den << " " << to_string(method);
      EXPECT_EQ(r->mesh.n_hexes(), 4);
      expect_all_checks_pass(check_hex_mesh(r->mesh, map_reference(*pm, pa)));
    }
  }
}

TEST(Extract, PrismAroundSingularEdge) {
  for (int k : {3, 5, 6}) {
    const int n = 2, h = 3;
    const ParamMesh pm = test::prism(k, n, h);
    const ParamAnalysis pa = analyze(pm);
    ASSERT_TRUE(pa.seamless());
    ASSERT_EQ(pa.inverted_tets, 0);
    const Extracted e = run(pm);
    EXPECT_EQ(e.result.mesh.n_hexes(), k * n * n * h) << "k = " << k;
    expect_all_checks_pass(e.report);
    // One interior singular chain: h hex edges with k hexes around; nothing else interior.
    EXPECT_EQ(count(e.report, false, k), h);
    for (const auto& [key, n_edges] : e.report.singular_edges) {
      if (!key.first) {
        EXPECT_EQ(key.second, k);
      }
    }
    // Convex boundary edges: k vertical outer corners of height h, and 2n edges per sector on
    // the rims at w = 0 and w = h.
    EXPECT_EQ(count(e.report, true, 1), k * h + 4 * n * k);
    EXPECT_GT(e.report.quality.min_sj, 0);
  }
}

TEST(Extract, PrismWithFineTetsAndRecharting) {
  const ParamMesh pm = test::rechart(test::prism(3, 2, 2, 2), 11);
  const Extracted e = run(pm);
  EXPECT_EQ(e.result.mesh.n_hexes(), 3 * 4 * 2);
  expect_all_checks_pass(e.report);
  EXPECT_EQ(count(e.report, false, 3), 2);
}

TEST(Extract, FlatSliverIsBridgedAndMerged) {
  const ParamMesh pm = test::cube5_with_sliver();
  const ParamAnalysis pa = analyze(pm);
  ASSERT_EQ(pa.degenerate_tets, 1);
  ASSERT_EQ(pa.inverted_tets, 0);
  ASSERT_EQ(pa.inverted_3d_tets, 0);
  const Extracted e = run(pm);
  EXPECT_EQ(e.result.mesh.n_hexes(), 27);
  EXPECT_EQ(e.result.mesh.n_vertices(), 64);
  EXPECT_GE(e.result.stats.merged_vertices, 1);
  EXPECT_GE(e.result.stats.bridged_degenerate_faces, 1);
  EXPECT_EQ(e.result.stats.skipped_cells(), 0);
  expect_all_checks_pass(e.report);
  EXPECT_GT(e.report.quality.min_sj, 0.9);
}

TEST(Extract, FoldIsSkippedAndReported) {
  // Move the parameter of the centre vertex of the middle hex far enough to invert tets.
  const ParamMesh base = test::kuhn_box(5, 5, 5, 2);
  const int centre = base.mesh.n_vertices() / 2;  // (2.5, 2.5, 2.5)
  ASSERT_EQ(base.mesh.position(centre)[0], 2.5);
  std::vector<Vec3Q> chart = base.chart;
  for (int t = 0; t < base.mesh.n_tets(); ++t)
    for (int i = 0; i < 4; ++i)
      if (base.mesh.tet(t)[i] == centre) chart[4 * t + i][0] = Rational(34, 10);
  auto pm = make_param_mesh(base.mesh.positions(), base.mesh.tets(), chart);
  ASSERT_TRUE(pm.ok());
  const ParamAnalysis pa = analyze(*pm);
  ASSERT_GT(pa.inverted_tets, 0);
  const Extracted e = run(*pm);
  const ExtractStats& st = e.result.stats;
  EXPECT_GT(st.skipped_cells_near_inverted, 0);
  EXPECT_LT(st.hexes, 125);
  EXPECT_GE(st.hexes, 125 - 27 - 9);  // only the hexes touching the fold region are lost
  // What is emitted is untouched by the fold: exact unit cubes, no quad with three hexes.
  expect_unit_cubes(e.result.mesh);
  EXPECT_TRUE(e.report.find("hex_cells")->pass);
  EXPECT_TRUE(e.report.find("quad_faces")->pass);
  EXPECT_FALSE(e.report.find("hex_count")->pass);
  EXPECT_FALSE(e.report.valid_mesh);
}

// Random perturbations of vertex parameters (one chart, so the map stays seamless), some snapped
// to multiples of 1/2 to produce degenerate tets: the extraction must not fail, and whatever it
// emits must be well-formed.
TEST(Extract, RandomDefectsNeverBreakIt) {
  const ParamMesh base = test::kuhn_box(3, 3, 3, 2);
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> pick(0, base.mesh.n_vertices() - 1), step(-3, 3);
  int with_inverted = 0, with_degenerate = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Rational> shift(3 * base.mesh.n_vertices(), Rational(0));
    for (int k = 0; k < 1 + trial % 6; ++k) {
      const int v = pick(rng);
      for (int c = 0; c < 3; ++c)
        shift[3 * v + c] = trial % 2 ? Rational(step(rng), 2) : Rational(step(rng), 7);
    }
    std::vector<Vec3Q> chart = base.chart;
    for (int t = 0; t < base.mesh.n_tets(); ++t)
      for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) {
          chart[4 * t + i][c] += shift[3 * base.mesh.tet(t)[i] + c];
          chart[4 * t + i][c].canonicalize();
        }
    auto pm = make_param_mesh(base.mesh.positions(), base.mesh.tets(), chart);
    ASSERT_TRUE(pm.ok());
    const ParamAnalysis pa = analyze(*pm);
    with_inverted += pa.inverted_tets > 0;
    with_degenerate += pa.degenerate_tets > 0;
    ExtractOptions o;
    o.force = true;  // perturbed boundary vertices leave the integer planes
    auto r = extract_hex_mesh(*pm, pa, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const ExtractStats& st = r->stats;
    EXPECT_EQ(st.cells, st.hexes + st.skipped_cells()) << "trial " << trial;
    EXPECT_LE(st.hexes, 27 + 27);
    for (const auto& h : r->mesh.hexes) {
      auto s = h;
      std::sort(s.begin(), s.end());
      EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end());
      for (int v : h) ASSERT_TRUE(v >= 0 && v < r->mesh.n_vertices());
    }
    for (const Vec3d& p : r->mesh.vertices)
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(p[c]));
    const HexMeshReport rep = check_hex_mesh(r->mesh, map_reference(*pm, pa));
    EXPECT_TRUE(rep.find("hex_cells")->pass || r->mesh.hexes.empty());
    if (pa.inverted_tets == 0 && pa.degenerate_tets == 0 &&
        check_integer_grid_map(*pm, pa).grid_ok()) {
      EXPECT_TRUE(rep.valid_mesh) << "trial " << trial;
    }
  }
  EXPECT_GT(with_inverted, 5);
  EXPECT_GT(with_degenerate, 2);
}

TEST(IgmCheck, AcceptsIntegerGridMaps) {
  for (const ParamMesh& pm :
       {test::kuhn_box(2, 2, 1), test::prism(5, 1, 1), test::rechart(test::cube5(2), 3)}) {
    const IgmCheck c = check_integer_grid_map(pm, analyze(pm));
    EXPECT_TRUE(c.grid_ok()) << c.grid_reason;
  }
}

TEST(IgmCheck, RejectsNonIntegerTranslation) {
  // Tet 1 of the 5-tet cube in a chart translated by (1/2, 0, 0).
  ParamMesh base = test::cube5(2);
  std::vector<Vec3Q> chart = base.chart;
  for (int i = 0; i < 4; ++i) chart[4 + i][0] += Rational(1, 2);
  auto pm = make_param_mesh(base.mesh.positions(), base.mesh.tets(), chart);
  ASSERT_TRUE(pm.ok());
  const ParamAnalysis pa = analyze(*pm);
  const IgmCheck c = check_integer_grid_map(*pm, pa);
  EXPECT_FALSE(c.grid_ok());
  EXPECT_EQ(c.non_integer_transitions, 4);
  EXPECT_NE(c.grid_reason.find("fractional translation"), std::string::npos) << c.grid_reason;
  auto r = extract_hex_mesh(*pm, pa);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
  // Forced: the cells that cross the non-integer faces cannot be closed; nothing crashes.
  ExtractOptions o;
  o.force = true;
  auto f = extract_hex_mesh(*pm, pa, o);
  ASSERT_TRUE(f.ok());
  EXPECT_GT(f->stats.skipped_cells(), 0);
  EXPECT_LT(f->stats.hexes, 8);
}

TEST(IgmCheck, RejectsOffGridBoundaryAndSingularity) {
  {
    const ParamMesh pm = test::kuhn_box(1, 1, 1, 2, 1);  // fine, but scale the map by 5/2:
    std::vector<Vec3Q> chart = pm.chart;
    for (auto& u : chart)
      for (int c = 0; c < 3; ++c) u[c] *= Rational(5, 2);
    auto scaled = make_param_mesh(pm.mesh.positions(), pm.mesh.tets(), chart);
    ASSERT_TRUE(scaled.ok());
    const IgmCheck c = check_integer_grid_map(*scaled, analyze(*scaled));
    EXPECT_FALSE(c.grid_ok());
    EXPECT_GT(c.non_integer_boundary_faces, 0);
  }
  {
    const ParamMesh pm = test::shifted_prism(3, 1, 1, Rational(1, 2), Rational(1, 2));
    const ParamAnalysis pa = analyze(pm);
    const IgmCheck c = check_integer_grid_map(pm, pa);
    EXPECT_EQ(c.non_integer_transitions, 0);
    EXPECT_GT(c.non_integer_singular_edges, 0);
    EXPECT_FALSE(c.grid_ok());
  }
}

TEST(Extract, ParametricVolumeIsExact) {
  EXPECT_EQ(parametric_volume(test::kuhn_box(3, 2, 2, 2)), Rational(12));
  EXPECT_EQ(parametric_volume(test::cube5(3)), Rational(27));
  EXPECT_EQ(parametric_volume(test::prism(5, 2, 3)), Rational(5 * 4 * 3));
}

}  // namespace
}  // namespace hexquant
