// SPDX-License-Identifier: MIT
// Automatic sanitization in the commands that need exact input (mc, trace, quantize, igm) and the
// truly-seamless report of info: a floating-point copy of a generated exact map (1e-8 relative
// noise) is sanitized and gives the same result as the exact map; --no-sanitize makes the stage
// reject it; hopeless noise (1e-1) exits 4.
#include <gtest/gtest.h>

#include "generate/generate.h"
#include "io/hexex.h"
#include "seamless/seamless.h"
#include "seamless/synthetic.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

struct Case {
  GeneratedShape shape;
  std::string exact, noisy, hopeless;  // file paths
};

// The generated shape written exactly, with 1e-8 noise (relative to the parametric bounding box)
// and with 1e-1 noise (relative to each tet), both as doubles.
Case make_case(GenerateOptions o, const std::string& name) {
  o.walls = true;
  auto g = generate(o);
  EXPECT_TRUE(g.ok()) << g.error().message;
  Case c{std::move(g).value(), {}, {}, {}};
  const std::string dir = test::temp_dir() + "/";
  c.exact = dir + name + "_exact.hexex";
  c.noisy = dir + name + "_noisy.hexex";
  c.hopeless = dir + name + "_hopeless.hexex";
  EXPECT_TRUE(write_hexex(c.exact, to_hexex(c.shape.mesh)).ok());
  EXPECT_TRUE(write_hexex(c.noisy, to_hexex(test::perturb(c.shape.mesh, 1e-8, 31)),
                          {.exact = false})
                  .ok());
  EXPECT_TRUE(write_hexex(c.hopeless, to_hexex(test::perturb_local(c.shape.mesh, 1e-1, 32)),
                          {.exact = false})
                  .ok());
  return c;
}

Case l_polycube() {
  GenerateOptions o;
  o.shape = ShapeKind::Polycube;
  o.boxes = {{{0, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {1, 2, 1}}};
  o.resolution = 2;
  return make_case(o, "l_polycube");
}

Case prism5() {
  GenerateOptions o;
  o.shape = ShapeKind::Prism;
  o.prism_valence = 5;
  o.resolution = 2;
  o.scramble = true;  // non-identity transitions everywhere
  o.scramble_seed = 5;
  return make_case(o, "prism5");
}

// Runs `args` + FILE + --json; expects success and the sanitize report; returns the JSON.
nlohmann::json run_ok(std::vector<std::string> args, const std::string& file, bool ran) {
  args.push_back(file);
  args.push_back("--json");
  const auto r = test::run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << file << ": " << r.err;
  if (r.exit_code != 0) return nlohmann::json::object();
  const auto j = r.json();
  const auto& s = j["sanitize"];
  for (const char* k : {"ran", "max_displacement", "max_displacement_relative", "seconds"})
    EXPECT_TRUE(s.contains(k)) << args[0] << ": " << k;
  EXPECT_EQ(s["ran"], ran) << args[0] << " " << file;
  EXPECT_EQ(s["skipped"], false);
  if (ran) {
    EXPECT_GT(s["max_displacement_relative"].get<double>(), 0.0);
    EXPECT_LE(s["max_displacement_relative"].get<double>(), 1e-5);
    EXPECT_NE(r.err.find("sanitize: ran, max displacement"), std::string::npos) << r.err;
  } else {
    EXPECT_EQ(s["max_displacement"].get<double>(), 0.0);
    EXPECT_NE(r.err.find("sanitize: skipped (already truly seamless)"), std::string::npos)
        << r.err;
  }
  return j;
}

// --no-sanitize on the noisy file: the stage rejects the map (exit 3); hopeless noise: exit 4.
void expect_failures(std::vector<std::string> args, const Case& c) {
  std::vector<std::string> raw = args;
  raw.insert(raw.end(), {c.noisy, "--no-sanitize", "--json"});
  const auto r = test::run_cli(raw);
  EXPECT_EQ(r.exit_code, 3) << args[0] << ": " << r.err;
  EXPECT_NE(r.err.find("not exactly seamless"), std::string::npos) << r.err;
  EXPECT_EQ(r.json()["ok"], false);

  std::vector<std::string> bad = args;
  bad.insert(bad.end(), {c.hopeless, "--json"});
  const auto h = test::run_cli(bad);
  EXPECT_EQ(h.exit_code, 4) << args[0] << ": " << h.err;
  EXPECT_NE(h.err.find(c.hopeless + ": sanitize: "), std::string::npos) << h.err;
  EXPECT_EQ(h.json()["error_code"], to_string(ErrorCode::SanitizeFailed));
}

TEST(AutoSanitize, McFromInputWalls) {
  for (const Case& c : {l_polycube(), prism5()}) {
    const std::vector<std::string> mc = {"mc", "--walls-from-input", "--check"};
    const auto exact = run_ok(mc, c.exact, false);
    const auto noisy = run_ok(mc, c.noisy, true);
    ASSERT_FALSE(exact.empty());
    ASSERT_FALSE(noisy.empty());
    // The construction's complex, on both inputs.
    EXPECT_EQ(exact["blocks"], c.shape.expected.mc_blocks) << c.exact;
    EXPECT_EQ(exact["patches"], c.shape.expected.mc_patches) << c.exact;
    EXPECT_EQ(exact["arcs"], c.shape.expected.mc_arcs) << c.exact;
    EXPECT_EQ(exact["nodes"], c.shape.expected.mc_nodes) << c.exact;
    for (const char* k : {"blocks", "patches", "arcs", "nodes", "singular_arcs", "singular_links",
                          "boundary_regions", "node_kinds", "arc_kinds", "patch_kinds",
                          "euler_characteristic", "valid"}) {
      EXPECT_EQ(noisy[k], exact[k]) << c.noisy << ": " << k;
    }
    EXPECT_EQ(noisy["valid"], true);
    expect_failures({"mc", "--walls-from-input"}, c);
  }
}

TEST(AutoSanitize, Trace) {
  for (const Case& c : {l_polycube(), prism5()}) {
    const std::string walls = c.noisy + ".walls.hexex";
    const auto exact = run_ok({"trace"}, c.exact, false);
    const auto noisy = run_ok({"trace", "--write-walls", walls}, c.noisy, true);
    ASSERT_FALSE(exact.empty());
    ASSERT_FALSE(noisy.empty());
    for (const char* k : {"tets", "walls", "interior_walls", "blocks_before_reduction", "blocks",
                          "before_reduction", "after_reduction", "removed_patches"}) {
      EXPECT_EQ(noisy[k], exact[k]) << c.noisy << ": " << k;
    }
    EXPECT_GT(exact["blocks"].get<int>(), 0);
    // The traced output of the sanitized map is exact and truly seamless.
    auto back = load_param_mesh(walls);
    ASSERT_TRUE(back.ok()) << back.error().message;
    const SeamlessCheck check = check_truly_seamless(*back, analyze(*back));
    EXPECT_TRUE(check.ok()) << check.message();
    expect_failures({"trace"}, c);
  }
}

TEST(AutoSanitize, Quantize) {
  const Case c = l_polycube();
  const std::vector<std::string> q = {"quantize", "--walls-from-input"};
  const auto exact = run_ok(q, c.exact, false);
  const auto noisy = run_ok(q, c.noisy, true);
  ASSERT_FALSE(exact.empty());
  ASSERT_FALSE(noisy.empty());
  // Resolution 2, scale 1: the optimum is the parametric volume itself (3 unit cubes).
  EXPECT_EQ(exact["hexes"], 3);
  EXPECT_EQ(noisy["hexes"], exact["hexes"]);
  EXPECT_EQ(noisy["arcs"], exact["arcs"]);
  EXPECT_EQ(noisy["valid"], true);
  EXPECT_EQ(noisy["zero_arcs"], exact["zero_arcs"]);
  expect_failures(q, c);
}

TEST(AutoSanitize, IntegerGridMap) {
  const Case c = l_polycube();
  const std::vector<std::string> igm = {"igm", "--quantizer", "rounding", "--scale", "1"};
  const auto exact = run_ok(igm, c.exact, false);
  const auto noisy = run_ok(igm, c.noisy, true);
  ASSERT_FALSE(exact.empty());
  ASSERT_FALSE(noisy.empty());
  // Scale 1 on the L of three unit cubes: rounding keeps the grid, 3 hexes.
  EXPECT_EQ(exact["hexes"], 3);
  EXPECT_EQ(noisy["hexes"], 3);
  EXPECT_EQ(noisy["valid_igm"], true);
  EXPECT_EQ(noisy["inverted_tets"], 0);
  expect_failures({"igm", "--quantizer", "rounding", "--scale", "1"}, c);
  // --check judges the file as it is: never sanitized, no report.
  const auto chk = test::run_cli({"igm", "--check", c.noisy, "--json"});
  EXPECT_EQ(chk.exit_code, 1) << chk.err;
  EXPECT_FALSE(chk.json().contains("sanitize"));
}

TEST(AutoSanitize, InfoReportsWithoutSanitizing) {
  const Case c = prism5();
  const auto exact = test::run_cli({"info", c.exact, "--json"});
  ASSERT_EQ(exact.exit_code, 0) << exact.err;
  EXPECT_EQ(exact.json()["truly_seamless"], true);
  EXPECT_EQ(exact.json()["truly_seamless_check"], "truly seamless");
  const auto noisy = test::run_cli({"info", c.noisy, "--json"});
  ASSERT_EQ(noisy.exit_code, 0) << noisy.err;
  EXPECT_EQ(noisy.json()["truly_seamless"], false);
  EXPECT_EQ(noisy.json()["truly_seamless_check"].get<std::string>().rfind("(T) ", 0), 0u)
      << noisy.json()["truly_seamless_check"];
  EXPECT_FALSE(noisy.json().contains("sanitize"));
}

TEST(AutoSanitize, HelpNamesTheSwitch) {
  for (const char* cmd : {"mc", "trace", "quantize", "igm"}) {
    const auto r = test::run_cli({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("--no-sanitize"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace hexquant
