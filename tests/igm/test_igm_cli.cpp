// SPDX-License-Identifier: MIT
// hexquant igm: exit codes, the JSON report, written maps, --check.
#include <gtest/gtest.h>

#include <filesystem>

#include "igm/fixtures.h"
#include "igm/igm.h"
#include "io/hexex.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

using test::run_cli;

// The box [0,1.5]x[0,1]x[0,1.2] with the identity map (parametric volume 1.8).
std::string write_box(const std::string& dir) {
  const ParamMesh pm = test::make_box({});
  const std::string path = dir + "/box.hexex";
  EXPECT_TRUE(write_hexex(path, to_hexex(pm)).ok());
  return path;
}

TEST(IgmCli, CheckAcceptsAnIntegerGridMap) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = run_cli({"igm", test::data_path("mc3d-tests/hand_q.hexex"), "--check", "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_TRUE(j["valid_igm"].get<bool>());
  EXPECT_EQ(j["inverted_tets"].get<int>(), 0);
  EXPECT_TRUE(j.contains("hexes") && j.contains("seconds"));
}

TEST(IgmCli, CheckRejectsASeamlessMap) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = run_cli(
      {"igm", test::data_path("mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex"),
       "--check"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("fractional translation"), std::string::npos) << r.out;
}

TEST(IgmCli, RoundingWritesAValidMap) {
  const std::string dir = test::temp_dir();
  const std::string box = write_box(dir), out = dir + "/igm.hexex";
  // s = cbrt(12 / 1.8): extents 2.82, 1.88, 2.26 round to 3, 2, 2.
  const auto r =
      run_cli({"igm", box, "--hexes", "12", "--quantizer", "rounding", "-o", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"hexes", "inverted_tets_before", "inverted_tets", "valid_igm", "seconds"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["hexes"].get<int>(), 12);
  EXPECT_TRUE(j["valid_igm"].get<bool>());
  EXPECT_EQ(j["inverted_tets"].get<int>(), 0);
  const auto c = run_cli({"igm", out, "--check", "--json"});
  EXPECT_EQ(c.exit_code, 0) << c.out;
  EXPECT_EQ(c.json()["hexes"].get<double>(), 12.0);
  // --exact writes p/q tokens that read back to the same map.
  const std::string exact = dir + "/igm_exact.hexex";
  ASSERT_EQ(run_cli({"igm", box, "--scale", "2", "-o", exact, "--exact", "-q"}).exit_code, 0);
  auto back = load_param_mesh(exact);
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(check_integer_grid_map(*back, analyze(*back)).valid);
}

TEST(IgmCli, QuantizedFromAConstraintFile) {
  const std::string dir = test::temp_dir();
  const std::string box = write_box(dir), cfile = dir + "/box.constraints", out = dir + "/q.hexex";
  test::BoxSpec spec;
  const ParamMesh pm = test::make_box(spec);
  PathConstraintSet pcs;
  pcs.scale = 2;
  pcs.hexes = 5 * 2 * 2;
  pcs.root_vertex = 0;
  pcs.root_tet = test::tet_with_vertex(pm.mesh, 0);
  const int corners[3] = {test::box_vertex(spec, spec.nx, 0, 0),
                          test::box_vertex(spec, 0, spec.ny, 0),
                          test::box_vertex(spec, 0, 0, spec.nz)};
  const Vec3i offsets[3] = {{5, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  for (int a = 0; a < 3; ++a)
    pcs.constraints.push_back(test::make_constraint(pm.mesh, 0, pcs.root_tet, corners[a],
                                                    test::tet_with_vertex(pm.mesh, corners[a]),
                                                    offsets[a]));
  ASSERT_TRUE(write_path_constraints(cfile, pcs).ok());
  const auto r =
      run_cli({"igm", box, "--quantizer", "qgp", "--constraints", cfile, "-o", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["hexes"].get<int>(), 20);
  EXPECT_TRUE(r.json()["valid_igm"].get<bool>());
  EXPECT_EQ(run_cli({"igm", out, "--check"}).exit_code, 0);
}

TEST(IgmCli, UsageAndInputErrors) {
  const std::string dir = test::temp_dir();
  const std::string box = write_box(dir);
  // Without --constraints, qgp quantizes in-process (scale 1 by default).
  const auto q = run_cli({"igm", box, "--json", "-q"});
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_TRUE(q.json()["valid_igm"].get<bool>());
  EXPECT_EQ(q.json()["hexes"], q.json()["quantization"]["quantized_hexes"]);
  EXPECT_EQ(run_cli({"igm", box, "--hexes", "10", "--scale", "2"}).exit_code, 64);
  const std::string bad = dir + "/bad.constraints";
  ASSERT_TRUE(
      write_file_atomic(bad, "hexquant-path-constraints 1\nhexes 1\nscale 1\nroot 0\n").ok());
  const auto r = run_cli({"igm", box, "--quantizer", "qgp", "--constraints", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.constraints:4:"), std::string::npos) << r.err;
  const auto json = run_cli({"igm", box, "--quantizer", "qgp", "--constraints", bad, "--json"});
  EXPECT_FALSE(json.json()["ok"].get<bool>());
  EXPECT_EQ(run_cli({"igm", box, "--quantizer", "rounding", "--constraints", bad}).exit_code, 64);
}

TEST(IgmCli, RejectsAMapThatIsNotExactlySeamless) {
  const std::string dir = test::temp_dir();
  ParamMesh pm = test::make_box({});
  pm.chart[0][0] += Rational(1, 1000);  // breaks the transitions of tet 0's faces
  const std::string path = dir + "/broken.hexex";
  ASSERT_TRUE(write_hexex(path, to_hexex(pm)).ok());
  const auto r =
      run_cli({"igm", path, "--hexes", "10", "--quantizer", "rounding", "-q", "--no-sanitize"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("not exactly seamless"), std::string::npos) << r.err;
  // By default both paths sanitize first (a 1e-3 perturbation snaps back).
  const auto q = run_cli({"igm", path, "--hexes", "10", "--json", "-q"});
  EXPECT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.json()["sanitize"]["ran"], true);
  const auto b = run_cli({"igm", path, "--hexes", "10", "--quantizer", "rounding", "--json", "-q"});
  EXPECT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(b.json()["sanitize"]["ran"], true);
}

// The decimal frame-field map hand.hexex reads as an exactly seamless map: the baseline runs on it.
TEST(IgmCli, RoundingOnTheDecimalHandMap) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = run_cli({"igm", test::data_path("mc3d-tests/hand.hexex"), "--hexes", "1000", "--quantizer", "rounding",
                          "--stiffening", "3", "--json", "-q"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["valid_igm"].get<bool>(), r.exit_code == 0);
  EXPECT_EQ(j["check"]["non_integer_transitions"].get<int>(), 0);
}

}  // namespace
}  // namespace hexquant
