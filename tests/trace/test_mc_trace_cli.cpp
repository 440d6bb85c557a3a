// SPDX-License-Identifier: MIT
// `hexquant mc` and `hexquant quantize` trace unless --walls-from-input: exit codes, JSON keys,
// and --write-walls round trips through --walls-from-input.
#include <gtest/gtest.h>

#include <filesystem>

#include "generate/generate.h"
#include "io/hexex.h"
#include "support/test_support.h"
#include "trace/trace.h"

namespace hexquant {
namespace {

// An L-shaped polycube without walls, written to a temporary file.
std::string write_l_polycube() {
  GenerateOptions o;
  o.shape = ShapeKind::Polycube;
  o.boxes = {{{0, 0, 0}, {1, 1, 1}}, {{1, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {1, 2, 1}}};
  o.resolution = 2;
  o.scramble = true;
  o.scramble_seed = 4;
  auto g = generate(o);
  EXPECT_TRUE(g.ok()) << g.error().message;
  const std::string path = test::temp_dir() + "/l_polycube.hexex";
  EXPECT_TRUE(write_hexex(path, to_hexex(g->mesh)).ok());
  return path;
}

const char* const kMcKeys[] = {"nodes", "arcs", "patches", "blocks", "singular_arcs", "singular_links",
                               "boundary_regions", "euler_characteristic"};

TEST(McTraceCli, FileWithoutWallsIsTraced) {
  const std::string in = write_l_polycube();
  const auto r = test::run_cli({"mc", in, "--json", "--check", "--no-reduce"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"traced", "tets_in", "tets", "walls", "blocks_before_reduction", "blocks", "splits",
                        "trace", "valid", "seconds", "stage_seconds", "peak_memory_mb"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["traced"], true);
  EXPECT_EQ(j["valid"], true);
  // The concave edge's two half-planes (mc.md §9.3).
  EXPECT_EQ(j["blocks"], 3);
  EXPECT_EQ(j["patches"], 16);
  EXPECT_EQ(j["arcs"], 28);
  EXPECT_EQ(j["nodes"], 16);
  EXPECT_EQ(j["blocks_before_reduction"], 3);
  EXPECT_EQ(j["trace"]["after_reduction"]["patches"], 16);
  EXPECT_TRUE(j["stage_seconds"].contains("trace"));
  EXPECT_TRUE(j["stage_seconds"].contains("build_blocks"));

  const auto w = test::run_cli({"mc", in, "--walls-from-input"});
  EXPECT_EQ(w.exit_code, 3) << w.err;
  EXPECT_NE(w.err.find("no wall section"), std::string::npos) << w.err;
  const auto q = test::run_cli({"quantize", in, "--walls-from-input", "--json"});
  EXPECT_EQ(q.exit_code, 3) << q.err;
  EXPECT_NE(q.err.find("no wall section"), std::string::npos) << q.err;
}

TEST(McTraceCli, WrittenWallsGiveTheSameComplex) {
  HEXQUANT_REQUIRE_DATA();
  // s07c_notch needs edge splits, so the written mesh differs from the input.
  const std::string in = test::data_path("mc3d-samples/hex-me/s07c_notch_MC.hexex");
  const std::string out = test::temp_dir() + "/notch_walls.hexex";
  const auto r = test::run_cli({"mc", in, "--json", "--check", "--write-walls", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["traced"], true);
  EXPECT_GT(j["tets"].get<int>(), j["tets_in"].get<int>());

  auto back = load_param_mesh(out);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->has_walls);
  EXPECT_EQ(back->mesh.n_tets(), j["tets"].get<int>());
  EXPECT_EQ(back->n_walls(), j["walls"].get<int>());
  EXPECT_TRUE(analyze(*back).seamless());  // exact rationals survive the round trip

  const auto s = test::run_cli({"mc", out, "--json", "--check", "--walls-from-input"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto k = s.json();
  EXPECT_EQ(k["traced"], false);
  for (const char* key : kMcKeys) EXPECT_EQ(k[key], j[key]) << key;
  EXPECT_EQ(k["tets"], j["tets"]);
  EXPECT_EQ(k["walls"], j["walls"]);

  // The stored walls of the original file are a different complex; --walls-from-input uses them.
  const auto o = test::run_cli({"mc", in, "--json", "--walls-from-input"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.json()["traced"], false);
  EXPECT_EQ(o.json()["tets"], j["tets_in"]);
}

TEST(McTraceCli, TracingOptions) {
  const std::string in = write_l_polycube();
  // Full reduction merges one wall of the L (the result stays valid); keeping singular walls
  // (the default) keeps all three blocks.
  const auto a = test::run_cli({"mc", in, "--json", "--check", "--no-keep-singular-walls"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.json()["blocks"], 2);
  EXPECT_EQ(a.json()["blocks_before_reduction"], 3);
  const auto b = test::run_cli({"mc", in, "--json", "--check", "--keep-singular-walls", "--split-self-adjacent"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(b.json()["blocks"], 3);
  const auto c = test::run_cli({"mc", in, "--json", "--no-split-self-adjacent"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.json()["valid"], true);
  EXPECT_EQ(test::run_cli({"mc", in, "--no-such-option"}).exit_code, 64);
}

TEST(McTraceCli, QuantizeTracesByDefault) {
  const std::string in = write_l_polycube();
  const auto r = test::run_cli({"quantize", in, "--json", "--scale", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["traced"], true);
  EXPECT_EQ(j["blocks"], 3);
  EXPECT_TRUE(j.contains("tets"));
  EXPECT_EQ(j["valid"], true);
  // Three unit cubes at scale 1: one hex each.
  EXPECT_EQ(j["hexes"], 3);
}

TEST(McTraceCli, QuantizeWithStoredWalls) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = test::run_cli(
      {"quantize", test::data_path("mc3d-samples/hex-me/s02c_prism_MC.hexex"), "--json", "--walls-from-input"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["traced"], false);
  EXPECT_EQ(j["tets"], 1279);  // the input mesh itself (inventory.csv)
  EXPECT_EQ(j["valid"], true);
}

TEST(McTraceCli, ErrorPaths) {
  HEXQUANT_REQUIRE_DATA();
  const std::string bad = test::data_path("mc3d-tests/minimal_invalid_charts.hexex");
  for (const char* cmd : {"mc", "quantize", "trace"}) {
    // Tracing refuses an inverted map (exit 3, naming the tets), and so does every command.
    const auto r = test::run_cli({cmd, bad, "--json"});
    EXPECT_EQ(r.exit_code, 3) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("inverted"), std::string::npos) << cmd << ": " << r.err;
    EXPECT_EQ(r.json()["ok"], false) << cmd;  // one JSON object with the error
    // A truncated file is malformed input (exit 2) with the offending line.
    const auto m = test::run_cli({cmd, test::data_path("mc3d-tests/minimal_missing_tets.hexex")});
    EXPECT_EQ(m.exit_code, 2) << cmd << ": " << m.err;
    EXPECT_NE(m.err.find("minimal_missing_tets.hexex:15:"), std::string::npos) << cmd << ": " << m.err;
  }
  // --write-walls into a missing directory is an I/O error (exit 6) and writes nothing.
  const std::string in = write_l_polycube();
  const std::string out = test::temp_dir() + "/no_such_dir/walls.hexex";
  const auto w = test::run_cli({"mc", in, "--write-walls", out});
  EXPECT_EQ(w.exit_code, 6) << w.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // --write-walls needs a file name; a missing FILE is a usage error too.
  EXPECT_EQ(test::run_cli({"quantize", in, "--write-walls"}).exit_code, 64);
  EXPECT_EQ(test::run_cli({"mc"}).exit_code, 64);
}

}  // namespace
}  // namespace hexquant
