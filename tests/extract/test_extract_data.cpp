// SPDX-License-Identifier: MIT
// Other tools' integer-grid maps (../shared/data/mc3d-tests/*_q.hexex) and the CLI.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "extract/extract.h"
#include "extract/igm_builders.h"
#include "io/hexex.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

struct DataCase {
  const char* file;
  int expected_hexes;       // parametric volume, fixed by the file
  int inverted_3d_tets;     // as documented in ../shared/data/README.md
};

class QDataset : public ::testing::TestWithParam<DataCase> {};

TEST_P(QDataset, ExtractsAValidHexMesh) {
  HEXQUANT_REQUIRE_DATA();
  const DataCase& dc = GetParam();
  auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + dc.file + ".hexex"));
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  const ParamAnalysis pa = analyze(*pm);
  EXPECT_EQ(pa.inverted_3d_tets, dc.inverted_3d_tets);
  EXPECT_EQ(parametric_volume(*pm), Rational(dc.expected_hexes));
  const IgmCheck igm = check_integer_grid_map(*pm, pa);
  EXPECT_TRUE(igm.grid_ok()) << igm.grid_reason;
  auto r = extract_hex_mesh(*pm, pa);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->stats.skipped_cells(), 0);
  EXPECT_EQ(r->mesh.n_hexes(), dc.expected_hexes);
  const HexMeshReport rep = check_hex_mesh(r->mesh, map_reference(*pm, pa));
  for (const auto& c : rep.checks) EXPECT_TRUE(c.pass) << c.name << ": " << c.detail;
  EXPECT_TRUE(rep.valid_mesh);
  // Measured facts: no inverted hex even on rockerarm_q (its 5 tets inverted in 3D are
  // parametrically positive and do not fold a hex); the boundary stays close to the tet
  // boundary and the volumes agree to within 1%.
  EXPECT_EQ(rep.quality.negative, 0);
  EXPECT_GT(rep.quality.min_sj, 0);
  EXPECT_NEAR(rep.hex_volume / rep.tet_volume, 1.0, 0.01);
  EXPECT_LT(rep.hausdorff_relative, 0.02);
}

TEST_P(QDataset, RandomRechartingGivesTheSameVertices) {
  HEXQUANT_REQUIRE_DATA();
  const DataCase& dc = GetParam();
  auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + dc.file + ".hexex"));
  ASSERT_TRUE(pm.ok());
  auto a = extract_hex_mesh(*pm, analyze(*pm));
  const ParamMesh re = test::rechart(*pm, 5, 50);
  auto b = extract_hex_mesh(re, analyze(re));
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->mesh.n_hexes(), b->mesh.n_hexes());
  auto va = a->mesh.vertices, vb = b->mesh.vertices;
  auto less = [](const Vec3d& x, const Vec3d& y) { return x.c < y.c; };
  std::sort(va.begin(), va.end(), less);
  std::sort(vb.begin(), vb.end(), less);
  EXPECT_TRUE(va == vb);  // pre-images are chart independent, bit for bit
  EXPECT_NEAR(hex_quality(a->mesh).mean_sj, hex_quality(b->mesh).mean_sj, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Mc3dTests, QDataset,
                         ::testing::Values(DataCase{"hand_q", 956, 0},
                                           DataCase{"fancy_ring_q", 1220, 0},
                                           DataCase{"rockerarm_q", 1749, 5}),
                         [](const auto& info) { return std::string(info.param.file); });

// ---------------------------------------------------------------------------------------------
// CLI

std::string write_igm(const ParamMesh& pm, const std::string& name) {
  const std::string path = test::temp_dir() + "/" + name + ".hexex";
  EXPECT_TRUE(write_hexex(path, to_hexex(pm)).ok());
  return path;
}

TEST(CliExtract, ReportsJsonAndWritesEachFormat) {
  const std::string in = write_igm(test::kuhn_box(3, 2, 2), "box");
  for (const char* ext : {".mesh", ".vtk", ".ovm"}) {
    const std::string out = test::temp_dir() + "/box_out" + ext;
    const auto r = test::run_cli({"extract", in, "-o", out, "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = r.json();
    for (const char* k : {"hexes", "vertices", "min_scaled_jacobian", "mean_scaled_jacobian",
                          "negative_jacobian_hexes", "valid_mesh", "parametric_volume", "seconds",
                          "scaled_jacobian_histogram", "checks", "extraction", "stage_seconds"})
      EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["hexes"], 12);
    EXPECT_EQ(j["vertices"], 36);
    EXPECT_EQ(j["min_scaled_jacobian"].get<double>(), 1.0);
    EXPECT_EQ(j["negative_jacobian_hexes"], 0);
    EXPECT_EQ(j["valid_mesh"], true);
    EXPECT_EQ(j["parametric_volume"].get<double>(), 12.0);
    EXPECT_EQ(j["written"], true);
    EXPECT_TRUE(std::filesystem::exists(out));
  }
}

TEST(CliExtract, TableOutput) {
  const std::string in = write_igm(test::prism(3, 1, 2), "prism3");
  const auto r = test::run_cli({"extract", in, "-o", test::temp_dir() + "/p.mesh"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("check singular_structure"), std::string::npos);
  EXPECT_NE(r.out.find("2 x valence 3"), std::string::npos) << r.out;
}

TEST(CliExtract, NotAnIntegerGridMapExits3UnlessForced) {
  ParamMesh base = test::cube5(2);
  std::vector<Vec3Q> chart = base.chart;
  for (int i = 0; i < 4; ++i) chart[4 + i][1] += Rational(1, 3);
  auto pm = make_param_mesh(base.mesh.positions(), base.mesh.tets(), chart);
  ASSERT_TRUE(pm.ok());
  const std::string in = write_igm(*pm, "half");
  const std::string out = test::temp_dir() + "/half.mesh";
  const auto r = test::run_cli({"extract", in, "-o", out});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("not an integer-grid map"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fractional translation"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // --force extracts what it can; the result fails its checks (exit 1) but is written.
  const auto f = test::run_cli({"extract", in, "-o", out, "--force", "--json"});
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("verdict"), std::string::npos);
  EXPECT_EQ(f.json()["valid_mesh"], false);
  EXPECT_EQ(f.json()["written"], true);
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(CliExtract, FailedChecksWriteNothingWithoutForce) {
  // A fold: extraction skips cells, so the hex count check fails.
  const ParamMesh base = test::kuhn_box(3, 3, 3, 2);
  const int centre = base.mesh.n_vertices() / 2;
  std::vector<Vec3Q> chart = base.chart;
  for (int t = 0; t < base.mesh.n_tets(); ++t)
    for (int i = 0; i < 4; ++i)
      if (base.mesh.tet(t)[i] == centre) chart[4 * t + i][0] = Rational(23, 10);
  auto pm = make_param_mesh(base.mesh.positions(), base.mesh.tets(), chart);
  ASSERT_TRUE(pm.ok());
  const std::string in = write_igm(*pm, "fold");
  const std::string out = test::temp_dir() + "/fold.vtk";
  const auto r = test::run_cli({"extract", in, "-o", out, "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("hex_count"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  EXPECT_EQ(r.json()["written"], false);
  EXPECT_GT(r.json()["extraction"]["near_inverted"].get<int>(), 0);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliExtract, BadArgumentsAndInputs) {
  const std::string in = write_igm(test::cube5(1), "c");
  EXPECT_EQ(test::run_cli({"extract", in, "-o", test::temp_dir() + "/x.stl"}).exit_code, 64);
  EXPECT_EQ(test::run_cli({"extract", in}).exit_code, 64);
  EXPECT_EQ(test::run_cli({"extract", test::fixture_path("malformed/truncated_tets.hexex"), "-o",
                           test::temp_dir() + "/y.mesh"})
                .exit_code,
            2);
  const auto h = test::run_cli({"extract", "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--force"), std::string::npos);
}

TEST(CliExtract, Datasets) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = test::run_cli({"extract", test::data_path("mc3d-tests/fancy_ring_q.hexex"), "-o",
                                test::temp_dir() + "/ring.mesh", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["hexes"], 1220);
  EXPECT_EQ(j["valid_mesh"], true);
  EXPECT_EQ(j["hex_singular_edges"]["boundary"]["3"], 244);
}

}  // namespace
}  // namespace hexquant
