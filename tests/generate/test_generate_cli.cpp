// SPDX-License-Identifier: MIT
// hexquant generate / refine: the JSON report equals the library's expected structure, and
// `hexquant info` on the written file agrees with it.
#include <gtest/gtest.h>

#include <filesystem>

#include "generate/generate.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

using nlohmann::json;

json valence(const std::map<int, int>& m) {
  json j = json::object();
  for (auto [q, n] : m) j[std::to_string(q)] = n;
  return j;
}

struct CliCase {
  std::vector<std::string> args;
  GenerateOptions options;
};

std::vector<CliCase> cli_cases() {
  std::vector<CliCase> c;
  {
    GenerateOptions o;
    o.extents = {Rational(17, 5), Rational(11, 5), Rational(17, 10)};
    o.resolution = 2;
    o.walls = true;
    c.push_back({{"box", "--extents", "3.4", "2.2", "1.7", "--resolution", "2", "--walls"}, o});
  }
  {
    GenerateOptions o;
    o.shape = ShapeKind::Polycube;
    o.random_boxes = 5;
    o.seed = 4;
    o.walls = true;
    o.scramble = true;
    o.scramble_seed = 9;
    c.push_back({{"polycube", "--random", "5", "--seed", "4", "--walls", "--scramble", "9"}, o});
  }
  {
    GenerateOptions o;
    o.shape = ShapeKind::Polycube;
    o.boxes = {{{0, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {1, 2, 1}}};
    o.walls = true;
    c.push_back({{"polycube", "--boxes", "0,0,0,2,1,1;0,1,0,1,2,1", "--walls"}, o});
  }
  for (int k : {3, 5, 6}) {
    GenerateOptions o;
    o.shape = ShapeKind::Prism;
    o.prism_valence = k;
    o.resolution = 2;
    o.walls = true;
    o.jitter = 0.3;
    o.seed = 2;
    c.push_back({{"prism-" + std::to_string(k), "--resolution", "2", "--walls", "--jitter", "0.3",
                  "--seed", "2"},
                 o});
  }
  {
    GenerateOptions o;
    o.shape = ShapeKind::Ring;
    o.ring_segments = 5;
    o.scramble = true;
    o.scramble_seed = 1;
    c.push_back({{"ring", "--segments", "5", "--scramble", "1"}, o});
  }
  return c;
}

TEST(CliGenerate, JsonMatchesLibraryAndInfoAgrees) {
  const std::string dir = test::temp_dir();
  for (const CliCase& c : cli_cases()) {
    const std::string out = dir + "/" + c.args[0] + ".hexex";
    std::vector<std::string> args = {"generate"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"-o", out, "--json"});
    const auto r = test::run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << c.args[0] << ": " << r.err;
    const json j = r.json();
    for (const char* k : {"shape", "vertices", "tets", "walls", "output", "expected", "seconds"})
      EXPECT_TRUE(j.contains(k)) << k;
    auto lib = generate(c.options);
    ASSERT_TRUE(lib.ok()) << lib.error().message;
    const ExpectedStructure& e = lib->expected;
    const json& x = j["expected"];
    EXPECT_EQ(j["shape"], lib->name);
    EXPECT_EQ(j["output"], out);
    EXPECT_EQ(j["tets"], lib->mesh.mesh.n_tets());
    EXPECT_EQ(j["vertices"], lib->mesh.mesh.n_vertices());
    EXPECT_EQ(j["walls"], c.options.walls ? lib->mesh.n_walls() : 0);
    EXPECT_EQ(x["singular_edges_by_valence"]["interior"],
              valence(e.interior_singular_edges_by_quarter_turns));
    EXPECT_EQ(x["singular_edges_by_valence"]["boundary"],
              valence(e.boundary_singular_edges_by_quarter_turns));
    EXPECT_EQ(x["singular_nodes"], e.singular_nodes);
    EXPECT_EQ(x["singular_links"], e.singular_links);
    EXPECT_EQ(x["mc_blocks"], e.mc_blocks);
    EXPECT_EQ(x["mc_patches"], e.mc_patches);
    EXPECT_EQ(x["mc_arcs"], e.mc_arcs);
    EXPECT_EQ(x["mc_nodes"], e.mc_nodes);
    EXPECT_EQ(x["boundary_regions"], e.boundary_regions);
    EXPECT_EQ(x["parametric_volume"].get<double>(), e.parametric_volume);
    EXPECT_EQ(x["parametric_volume_exact"], to_string(e.parametric_volume_exact));
    EXPECT_EQ(j["check"]["analysis_agrees"], true);

    const auto info = test::run_cli({"info", out, "--json", "--check"});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const json i = info.json();
    EXPECT_EQ(i["tets"], j["tets"]);
    EXPECT_EQ(i["vertices"], j["vertices"]);
    EXPECT_EQ(i["walls"], j["walls"]);
    EXPECT_EQ(i["singular_edges"], x["singular_edges"]);
    EXPECT_EQ(i["singular_edges_by_valence"], x["singular_edges_by_valence"]);
    EXPECT_EQ(i["singular_nodes"], x["singular_nodes"]);
    EXPECT_EQ(i["singular_links"], x["singular_links"]);
    EXPECT_EQ(i["exact"], true);
    EXPECT_NEAR(i["parametric_volume"].get<double>(), e.parametric_volume,
                1e-12 * e.parametric_volume);  // info sums doubles; the exact value is above
    EXPECT_EQ(i["non_identity_transitions"].get<int>() > 0,
              c.options.scramble || c.options.shape == ShapeKind::Prism ||
                  c.options.shape == ShapeKind::Ring);
  }
}

TEST(CliGenerate, DoublesOption) {
  const std::string out = test::temp_dir() + "/d.hexex";
  const auto r = test::run_cli({"generate", "box", "--extents", "0.1", "1", "1", "-o", out,
                                "--doubles", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["exact"], false);
  const auto info = test::run_cli({"info", out, "--json"});
  ASSERT_EQ(info.exit_code, 0);
  EXPECT_EQ(info.json()["rational_tokens"], false);
  EXPECT_EQ(info.json()["singular_nodes"], 8);
}

TEST(CliGenerate, UsageErrors) {
  const std::string dir = test::temp_dir();
  const std::string out = dir + "/never.hexex";
  const std::vector<std::vector<std::string>> bad = {
      {"generate", "sphere", "-o", out},
      {"generate", "prism-4", "-o", out},
      {"generate", "box"},
      {"generate", "box", "-o", out, "--resolution", "0"},
      {"generate", "box", "-o", out, "--resolution", "many"},
      {"generate", "box", "-o", out, "--extents", "1", "x", "1"},
      {"generate", "box", "-o", out, "--extents", "1", "-2", "1"},
      {"generate", "ring", "-o", out, "--extents", "1", "1", "1"},
      {"generate", "box", "-o", out, "--segments", "4"},
      {"generate", "ring", "-o", out, "--segments", "2"},
      {"generate", "box", "-o", out, "--jitter", "0.9"},
      {"generate", "polycube", "-o", out},
      {"generate", "polycube", "-o", out, "--boxes", "0,0,0,1,1"},
      {"generate", "polycube", "-o", out, "--boxes", "0,0,0,1,1,1;2,0,0,3,1,1"},
      {"generate", "polycube", "-o", out, "--boxes", "0,0,0,1,1,1", "--random", "3"},
      {"generate", "box", "-o", out, "--resolution", "500"},
      {"refine", test::fixture_path("malformed/empty.hexex"), "-o", out, "--levels", "-1"},
      {"refine", test::fixture_path("malformed/empty.hexex"), "-o", out, "--levels", "9"},
  };
  for (const auto& args : bad) {
    const auto r = test::run_cli(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.exit_code, 64) << joined << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << joined;
    EXPECT_FALSE(std::filesystem::exists(out)) << joined;
  }
  // Errors in the input file keep their own exit code.
  const auto r = test::run_cli({"refine", test::fixture_path("malformed/empty.hexex"), "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliRefine, GeneratedAndRealInput) {
  const std::string dir = test::temp_dir();
  const std::string gen = dir + "/p.hexex", ref = dir + "/p2.hexex";
  ASSERT_EQ(test::run_cli({"generate", "prism-3", "--walls", "--scramble", "2", "-o", gen}).exit_code,
            0);
  const auto r = test::run_cli({"refine", gen, "--levels", "2", "-o", ref, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = r.json();
  for (const char* k : {"tets_in", "tets", "levels", "seconds"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["tets_in"], 18);
  EXPECT_EQ(j["tets"], 18 * 64);
  EXPECT_EQ(j["levels"], 2);
  const json a = test::run_cli({"info", gen, "--json"}).json();
  const json b = test::run_cli({"info", ref, "--json", "--check"}).json();
  EXPECT_EQ(b["walls"], 16 * a["walls"].get<int>());
  EXPECT_EQ(b["singular_nodes"], a["singular_nodes"]);
  EXPECT_EQ(b["singular_links"], a["singular_links"]);
  EXPECT_EQ(b["singular_edges"], 4 * a["singular_edges"].get<int>());
  EXPECT_EQ(b["exact"], true);

  HEXQUANT_REQUIRE_DATA();
  const std::string in = test::data_path(
      "mc3d-samples/metamesh-guided-hexalab/"
      "2017_-_Explicit_Cylindrical_Maps_for_General_Tubular_Shapes_cylinder_grid_MC.hexex");
  const std::string out = dir + "/cyl.hexex";
  const auto c = test::run_cli({"refine", in, "-o", out, "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.json()["tets"], 8 * 783);
  const json x = test::run_cli({"info", in, "--json"}).json();
  const json y = test::run_cli({"info", out, "--json", "--check"}).json();
  EXPECT_EQ(y["singular_nodes"], x["singular_nodes"]);
  EXPECT_EQ(y["singular_links"], x["singular_links"]);
  EXPECT_EQ(y["singular_edges"], 2 * x["singular_edges"].get<int>());
  EXPECT_EQ(y["walls"], 4 * x["walls"].get<int>());
}

}  // namespace
}  // namespace hexquant
