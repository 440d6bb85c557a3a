// SPDX-License-Identifier: MIT
// hexquant sanitize: exit codes, JSON keys, and files that read back exactly seamless.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/hexex.h"
#include "seamless/seamless.h"
#include "seamless/synthetic.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

// Writes `pm` as a floating-point file (each parameter the exact decimal of its double).
std::string write_float_file(const ParamMesh& pm, const std::string& name) {
  const std::string path = test::temp_dir() + "/" + name;
  HexexWriteOptions w;
  w.exact = false;
  EXPECT_TRUE(write_hexex(path, to_hexex(pm), w).ok());
  return path;
}

TEST(CliSanitize, PerturbedMapReadsBackTrulySeamless) {
  HEXQUANT_REQUIRE_DATA();
  auto exact = load_param_mesh(test::data_path("mc3d-samples/hex-me/s02c_prism_MC.hexex"));
  ASSERT_TRUE(exact.ok());
  const std::string in = write_float_file(test::perturb(*exact, 1e-8, 21), "noisy.hexex");
  const std::string out = test::temp_dir() + "/clean.hexex";
  const auto r = test::run_cli({"sanitize", in, "-o", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"ran", "already_seamless", "max_displacement", "max_displacement_relative",
                        "sheets", "branches", "nodes", "seconds", "valid"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["ran"], true);
  EXPECT_EQ(j["already_seamless"], false);
  EXPECT_EQ(j["valid"], true);
  EXPECT_LE(j["max_displacement_relative"].get<double>(), 1e-5);
  EXPECT_GT(j["sheets"].get<int>(), 0);
  // Doubles by default, written so that they read back as the same (seamless) rationals.
  auto back = load_param_mesh(out);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FALSE(back->rational_tokens);
  const ParamAnalysis pa = analyze(*back);
  EXPECT_TRUE(check_truly_seamless(*back, pa).ok()) << check_truly_seamless(*back, pa).message();
  EXPECT_EQ(test::singular_valences(pa), test::singular_valences(analyze(*exact)));
  EXPECT_EQ(back->n_feature_faces_in_file, exact->n_feature_faces_in_file);
  EXPECT_EQ(back->n_walls(), exact->n_walls());
  // Sanitizing the output again is a no-op.
  const auto again = test::run_cli({"sanitize", out, "-o", out + ".2", "--json"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.json()["ran"], false);
  EXPECT_EQ(again.json()["already_seamless"], true);
}

TEST(CliSanitize, ExactOutputWritesRationals) {
  const ParamMesh exact = test::wedge_prism(3, 2, 2);
  const std::string in = write_float_file(test::perturb(exact, 1e-9, 22), "prism.hexex");
  const std::string out = test::temp_dir() + "/prism_exact.hexex";
  const auto r = test::run_cli({"sanitize", in, "-o", out, "--exact", "--recharts", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto back = load_param_mesh(out);
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back->rational_tokens);
  EXPECT_TRUE(check_truly_seamless(*back, analyze(*back)).ok());
}

TEST(CliSanitize, NonDoubleResultNeedsExact) {
  // Exactly seamless with translations of 1/3: not representable as doubles.
  ParamMesh pm = test::box_grid(2, 1, 1);
  for (int i = 0; i < 4; ++i) {
    pm.chart[i][0] += Rational(1, 3);
    pm.chart[i][0].canonicalize();
  }
  ASSERT_TRUE(check_truly_seamless(pm, analyze(pm)).ok());
  const std::string in = test::temp_dir() + "/third.hexex";
  ASSERT_TRUE(write_hexex(in, to_hexex(pm)).ok());
  const std::string out = test::temp_dir() + "/third_out.hexex";
  const auto r = test::run_cli({"sanitize", in, "-o", out});
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.err.find("rerun with --exact"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(test::run_cli({"sanitize", in, "-o", out, "--exact"}).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(CliSanitize, FailuresHaveDistinctExitCodes) {
  // Not nearly seamless: exit 4, nothing written.
  const std::string in = write_float_file(test::perturb_local(test::box_grid(2, 2, 1), 0.1, 23),
                                          "far.hexex");
  const std::string out = test::temp_dir() + "/far_out.hexex";
  const auto r = test::run_cli({"sanitize", in, "-o", out, "--json"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("not nearly seamless"), std::string::npos) << r.err;
  EXPECT_EQ(r.json()["ok"], false);
  EXPECT_EQ(r.json()["error_code"], to_string(ErrorCode::SanitizeFailed));
  EXPECT_FALSE(std::filesystem::exists(out));
  // Malformed input: exit 2.
  const std::string bad = test::temp_dir() + "/bad.hexex";
  std::ofstream(bad) << "3\n0 0 0\n";
  EXPECT_EQ(test::run_cli({"sanitize", bad, "-o", out}).exit_code, 2);
  // Usage.
  EXPECT_EQ(test::run_cli({"sanitize", in}).exit_code, 64);
  EXPECT_EQ(test::run_cli({"sanitize", "--help"}).exit_code, 0);
}

}  // namespace
}  // namespace hexquant
