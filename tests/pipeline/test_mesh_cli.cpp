// SPDX-License-Identifier: MIT
// hexquant mesh: the JSON report, exit codes, what is written and what is not.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/test_support.h"

namespace hexquant {
namespace {

namespace fs = std::filesystem;
using test::run_cli;

std::string generated_box(const std::string& dir) {
  const std::string path = dir + "/box.hexex";
  const auto g = run_cli({"generate", "box", "--extents", "3", "2", "2", "-o", path, "-q"});
  EXPECT_EQ(g.exit_code, 0) << g.err;
  return path;
}

TEST(MeshCli, BoxReportHasTheDocumentedKeys) {
  const std::string dir = test::temp_dir();
  const std::string out = dir + "/box.mesh";
  const auto r = run_cli({"mesh", generated_box(dir), "-o", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"hexes", "quantized_hexes", "min_scaled_jacobian", "mean_scaled_jacobian",
                        "negative_jacobian_hexes", "valid_mesh", "seconds", "stage_seconds"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["hexes"].get<int>(), 12);
  EXPECT_EQ(j["quantized_hexes"].get<int>(), 12);
  EXPECT_TRUE(j["valid_mesh"].get<bool>());
  EXPECT_EQ(j["negative_jacobian_hexes"].get<int>(), 0);
  for (const char* s :
       {"read", "complex", "quantize", "path_constraints", "igm", "extract", "check"})
    EXPECT_TRUE(j["stage_seconds"].contains(s)) << s;
  // Progress goes to stderr, one line per stage.
  EXPECT_NE(r.err.find("quantize:"), std::string::npos);
  EXPECT_NE(r.err.find("extract:"), std::string::npos);
  // The written mesh is a MEDIT file with 12 hexahedra.
  std::ifstream in(out);
  std::string tok;
  int hexes = -1;
  while (in >> tok)
    if (tok == "Hexahedra") in >> hexes;
  EXPECT_EQ(hexes, 12);
}

TEST(MeshCli, RoundingBaselineAndOtherFormats) {
  const std::string dir = test::temp_dir();
  const std::string in = generated_box(dir);
  const auto r = run_cli({"mesh", in, "-o", dir + "/box.vtk", "--quantizer", "rounding", "--scale",
                          "2", "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["hexes"].get<int>(), 96);  // 6 x 4 x 4 at scale 2
  EXPECT_EQ(r.json()["quantizer"].get<std::string>(), "rounding");
  EXPECT_TRUE(fs::exists(dir + "/box.vtk"));
}

TEST(MeshCli, ErrorsAreClearAndNothingIsWritten) {
  const std::string dir = test::temp_dir();
  const std::string in = generated_box(dir);
  // Unknown output format: usage error before any work.
  auto r = run_cli({"mesh", in, "-o", dir + "/x.stl"});
  EXPECT_EQ(r.exit_code, 64) << r.err;
  // Walls requested from a file that has none.
  r = run_cli({"mesh", in, "-o", dir + "/y.mesh", "--walls-from-input", "--json"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_FALSE(r.json()["ok"].get<bool>());
  EXPECT_NE(r.err.find("wall"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/y.mesh"));
  // --hexes and --scale exclude each other.
  r = run_cli({"mesh", in, "-o", dir + "/z.mesh", "--hexes", "10", "--scale", "2"});
  EXPECT_EQ(r.exit_code, 64);
}

TEST(MeshCli, MalformedInputNamesFileAndLine) {
  HEXQUANT_REQUIRE_DATA();
  const std::string dir = test::temp_dir();
  const auto r = run_cli(
      {"mesh", test::data_path("mc3d-tests/minimal_missing_uvw.hexex"), "-o", dir + "/m.mesh"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("minimal_missing_uvw.hexex:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/m.mesh"));
}

TEST(MeshCli, DevFileFromStoredWalls) {
  HEXQUANT_REQUIRE_DATA();
  const std::string dir = test::temp_dir();
  const auto r = run_cli({"mesh", test::data_path("mc3d-samples/hex-me/s02c_prism_MC.hexex"), "-o",
                          dir + "/p.ovm", "--hexes", "500", "--range", "positive",
                          "--walls-from-input", "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["hexes"].get<int>(), j["quantized_hexes"].get<int>());
  EXPECT_TRUE(j["valid_mesh"].get<bool>());
  EXPECT_EQ(j["range"].get<std::string>(), "positive");
  EXPECT_EQ(j["quantization"]["zero_arcs"].get<int>(), 0);  // Z>0: no arc collapses
}

// The integer-grid map written with --igm (doubles, written as exact decimals) reads back as a
// valid integer-grid map that the stand-alone extraction turns into the same mesh.
TEST(MeshCli, WrittenIntegerGridMapRoundTripsThroughExtract) {
  HEXQUANT_REQUIRE_DATA();
  const std::string dir = test::temp_dir();
  const auto r = run_cli(
      {"mesh", test::data_path("mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex"),
       "-o", dir + "/f.mesh", "--igm", dir + "/f_igm.hexex", "--hexes", "500", "--walls-from-input",
       "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto x = run_cli({"extract", dir + "/f_igm.hexex", "-o", dir + "/g.mesh", "--json", "-q"});
  ASSERT_EQ(x.exit_code, 0) << x.err;
  EXPECT_EQ(x.json()["hexes"], r.json()["hexes"]);
  EXPECT_TRUE(x.json()["valid_mesh"].get<bool>());
  const auto c = run_cli({"igm", dir + "/f_igm.hexex", "--check", "--json", "-q"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
}

}  // namespace
}  // namespace hexquant
