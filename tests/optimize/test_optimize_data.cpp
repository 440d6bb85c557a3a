// SPDX-License-Identifier: MIT
// The geometry stage on real meshes: dev files whose extracted meshes have inverted hexes, the
// quantized extractions of ../shared/data/mc3d-tests, and the hexquant optimize command.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "optimize/fixtures.h"
#include "pipeline/pipeline.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

namespace fs = std::filesystem;

/// Optimizes `mesh` against the map's surface and asserts what issue 14 promises: every hex
/// positive and certified, the invariants against the input, the extract structural checks
/// still pass, the mean scaled Jacobian not lower by more than 0.01.
void expect_fixed(const HexMesh& mesh, const ParamMesh& map, const std::string& what) {
  SCOPED_TRACE(what);
  const ParamAnalysis pa = analyze(map);
  const SurfaceReference ref = surface_reference(map, pa);
  auto r = optimize_hex_mesh(mesh, ref);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->report.after.quality.nonpositive, 0);
  EXPECT_EQ(r->report.after.certified, mesh.n_hexes());
  EXPECT_TRUE(r->report.unfixed.empty());
  EXPECT_GE(r->report.after.quality.mean_sj, r->report.before.quality.mean_sj - 0.01);
  test::expect_invariants(mesh, *r, ref);
  // Independent of the stage: the exact per-hex test and the extraction's own checks.
  for (char p : test::positive_hexes(r->mesh)) EXPECT_TRUE(p);
  const HexMeshReport check = check_hex_mesh(r->mesh, map_reference(map, pa));
  for (const auto& c : check.checks) EXPECT_TRUE(c.pass) << c.name << ": " << c.detail;
}

// Dev files whose meshes at N = 1000 (stored walls) have inverted hexes (issue 14: n13u 2,
// hanger 1).
TEST(OptimizeData, InvertedHexesOfDevFilesAreFixed) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* rel :
       {"mc3d-samples/hex-me/n13u_acute_line_MC.hexex",
        "mc3d-samples/metamesh-guided-hexalab/2019_-_Dual_Sheet_Meshing_-_An_Interactive_"
        "Approach_to_Robust_Hexahedralization_hanger_MC.hexex"}) {
    if (!fs::exists(test::data_path(rel))) {
      ADD_FAILURE() << rel << " is missing";
      continue;
    }
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    PipelineOptions o;
    o.target_hexes = 1000;
    o.walls_from_input = true;
    o.optimize = false;
    auto p = run_pipeline(std::move(*pm), o);
    ASSERT_TRUE(p.ok() && p->ok() && p->mesh) << rel;
    EXPECT_GT(p->mesh_report->quality.nonpositive, 0) << rel << ": no inverted hex to fix";
    expect_fixed(*p->mesh, p->igm->map, rel);
  }
}

// The quantized integer-grid maps of other tools: their extractions stay all positive.
TEST(OptimizeData, QuantizedExtractionsStayPositiveOnTheSurface) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* rel : {"mc3d-tests/hand_q.hexex", "mc3d-tests/rockerarm_q.hexex"}) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    auto ex = extract_hex_mesh(*pm, analyze(*pm));
    ASSERT_TRUE(ex.ok()) << ex.error().message;
    expect_fixed(ex->mesh, *pm, rel);
  }
}

TEST(OptimizeCli, ReportsBeforeAfterAndWritesOnlyWhenPositive) {
  HEXQUANT_REQUIRE_DATA();
  const std::string dir = test::temp_dir();
  const std::string map = test::data_path("mc3d-tests/hand_q.hexex");
  auto x = test::run_cli({"extract", map, "-o", dir + "/hand.vtk", "-q"});
  ASSERT_EQ(x.exit_code, 0) << x.err;
  auto r = test::run_cli(
      {"optimize", dir + "/hand.vtk", "--reference", map, "-o", dir + "/hand_opt.mesh", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["written"].get<bool>());
  for (const char* side : {"before", "after"})
    for (const char* k :
         {"min_scaled_jacobian", "mean_scaled_jacobian", "min_scaled_jacobian_centre",
          "nonpositive_jacobian_hexes", "volume_ratio", "hausdorff_relative"})
      EXPECT_TRUE(j["optimize"][side].contains(k)) << side << " " << k;
  EXPECT_EQ(j["optimize"]["after"]["nonpositive_jacobian_hexes"].get<int>(), 0);
  EXPECT_TRUE(fs::exists(dir + "/hand_opt.mesh"));
  // A missing reference is a usage error (CLI11: no JSON), a malformed input exit 2 with the
  // error as JSON; nothing is written.
  r = test::run_cli({"optimize", dir + "/hand.vtk", "-o", dir + "/a.mesh", "--json"});
  EXPECT_EQ(r.exit_code, 64) << r.err;
  std::ofstream(dir + "/bad.vtk") << "garbage\n";
  r = test::run_cli(
      {"optimize", dir + "/bad.vtk", "--reference", map, "-o", dir + "/b.mesh", "--json"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(r.json()["ok"].get<bool>());
  EXPECT_FALSE(fs::exists(dir + "/a.mesh"));
  EXPECT_FALSE(fs::exists(dir + "/b.mesh"));
}

}  // namespace
}  // namespace hexquant
