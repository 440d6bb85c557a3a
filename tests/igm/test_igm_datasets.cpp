// SPDX-License-Identifier: MIT
// The integer-grid map on real seamless maps (../shared/data/mc3d-samples, small files).
#include <gtest/gtest.h>

#include "igm/fixtures.h"
#include "igm/igm.h"
#include "io/hexex.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

const char* kSmallSamples[] = {
    "mc3d-samples/metamesh-guided-hexalab/"
    "2017_-_Explicit_Cylindrical_Maps_for_General_Tubular_Shapes_cylinder_grid_MC.hexex",
    "mc3d-samples/hex-me/s01c_cube_MC.hexex",
    "mc3d-samples/hex-me/s02c_prism_MC.hexex",
    "mc3d-samples/metamesh-guided-hexalab/"
    "2019_-_Dual_Sheet_Meshing_-_An_Interactive_Approach_to_Robust_Hexahedralization_double-torus_"
    "MC.hexex",
    "mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex",
};

// Writes the map exactly, reads it back and checks it from scratch.
IgmCheck independent_check(const ParamMesh& map) {
  auto file = parse_hexex(format_hexex(to_hexex(map)), "roundtrip");
  EXPECT_TRUE(file.ok());
  auto pm = make_param_mesh(std::move(file).value());
  EXPECT_TRUE(pm.ok());
  return check_integer_grid_map(*pm, analyze(*pm));
}

// The baseline runs on every small sample at N = 1000 and its verdict is the checker's. Valid or
// not is recorded, not asserted: rounding is expected to fail on some inputs (fanpart: a valence-5
// singular line 0.05 units from a boundary plane collapses onto it at this scale).
TEST(IgmDatasets, RoundingBaselineVerdictMatchesTheChecker) {
  HEXQUANT_REQUIRE_DATA();
  int valid = 0, runs = 0;
  for (const char* rel : kSmallSamples) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    const ParamAnalysis pa = analyze(*pm);
    RoundingOptions o;
    o.scale = scale_for_hex_count(1000, pa.parametric_volume);
    o.injectivity.stiffening_iterations = 5;
    o.injectivity.untangle_rounds = 20;
    auto r = compute_rounding_igm(*pm, pa, o);
    ASSERT_TRUE(r.ok()) << rel << ": " << r.error().message;
    ++runs;
    const IgmReport& rep = r->report;
    const IgmCheck c = independent_check(r->map);
    EXPECT_EQ(c.valid, rep.valid_igm) << rel;
    EXPECT_EQ(c.inverted_tets + c.degenerate_tets, rep.inverted_tets) << rel;
    EXPECT_EQ(c.volume, rep.volume) << rel;
    // Transitions, boundary and singular values are integers by construction, valid or not.
    EXPECT_EQ(c.non_integer_transitions + c.non_integer_boundary_faces, 0) << rel;
    EXPECT_EQ(rep.non_integer_dependents, 0) << rel;
    EXPECT_TRUE(rep.double_exact) << rel;
    EXPECT_LE(rep.collapsed_tets, rep.inverted_tets) << rel;  // a collapsed tet has volume 0
    EXPECT_GT(rep.hexes, 500) << rel;
    EXPECT_LT(rep.hexes, 2000) << rel;
    if (rep.valid_igm) {
      EXPECT_EQ(rep.volume.get_den(), 1) << rel;
      EXPECT_EQ(rep.inverted_tets, 0) << rel;
    }
    valid += rep.valid_igm;
    RecordProperty(std::string("valid_") + std::to_string(runs), rep.valid_igm ? "yes" : "no");
  }
  RecordProperty("valid_rounding_maps", std::to_string(valid) + "/" + std::to_string(runs));
}

// The quantized path on real data: constraints that pin the integers of a valid rounded map
// (a stand-in for the quantizer) give a valid map with exactly those integers.
TEST(IgmDatasets, QuantizedMapReproducesGivenIntegers) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* rel : {kSmallSamples[1], kSmallSamples[3]}) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok());
    const ParamAnalysis pa = analyze(*pm);
    RoundingOptions ro;
    ro.scale = scale_for_hex_count(600, pa.parametric_volume);
    ro.injectivity.stiffening_iterations = 5;
    auto rounded = compute_rounding_igm(*pm, pa, ro);
    ASSERT_TRUE(rounded.ok());
    ASSERT_TRUE(rounded->report.valid_igm) << rel;
    const ParamAnalysis pa_r = analyze(rounded->map);
    ASSERT_FALSE(pa_r.singular_nodes.empty());
    const int root = pa_r.singular_nodes[0];
    PathConstraintSet pcs =
        test::constraints_from_igm(rounded->map, pa_r, root, pm->mesh.vertex_tets(root)[0]);
    pcs.scale = ro.scale;
    pcs.hexes = rounded->report.hexes;
    IgmOptions io;
    io.injectivity.stiffening_iterations = 5;
    auto r = compute_integer_grid_map(*pm, pa, pcs, io);
    ASSERT_TRUE(r.ok()) << rel << ": " << r.error().message;
    EXPECT_TRUE(r->report.valid_igm) << rel << ": " << r->report.check.reason;
    EXPECT_EQ(r->report.volume, rounded->report.volume) << rel;
    const ParamAnalysis pa_q = analyze(r->map);
    for (const Vec3Q& res : path_constraint_residuals(r->map, pa_q, pcs))
      EXPECT_EQ(res, Vec3Q()) << rel;
    EXPECT_LT(r->report.max_constraint_residual, 1.0) << rel;  // offsets are roundings of s u
  }
}

// An integer-grid map (made by another tool, per-tet charts) rounded at scale 1: every integer is
// already integral, so the baseline keeps the map's grid and hex count.
TEST(IgmDatasets, RoundingAnIntegerGridMapKeepsItsGrid) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* name : {"hand_q", "fancy_ring_q"}) {
    auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + name + ".hexex"));
    ASSERT_TRUE(pm.ok());
    const ParamAnalysis pa = analyze(*pm);
    const IgmCheck in = check_integer_grid_map(*pm, pa);
    ASSERT_TRUE(in.valid);
    RoundingOptions o;
    o.scale = 1;
    o.injectivity.stiffening_iterations = 3;
    auto r = compute_rounding_igm(*pm, pa, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r->report.valid_igm) << name << ": " << r->report.check.reason;
    EXPECT_EQ(r->report.volume, in.volume) << name;
    EXPECT_EQ(r->report.inverted_tets_before, 0) << name;
    EXPECT_LT(r->report.cut_faces, pa.non_identity_transitions()) << name;  // re-charted
  }
}

}  // namespace
}  // namespace hexquant
