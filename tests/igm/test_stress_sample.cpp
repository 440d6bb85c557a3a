// SPDX-License-Identifier: MIT
// A small sample of the integer-grid-map stress corpus (bench_igm, bench/igm_corpus.cpp): jittered
// random polycubes, prism-k at coarse resolution and scrambled charts through `hexquant igm`
// (quantized in-process, traced walls). Each must give a valid map (exact Def. 3 check) whose
// volume is the quantized hex count, and report how it was made.
#include <gtest/gtest.h>

#include "support/test_support.h"

namespace hexquant {
namespace {

using test::run_cli;

void expect_valid_map(const std::vector<std::string>& generate_args, const std::string& hexes) {
  const std::string dir = test::temp_dir();
  const std::string in = dir + "/shape.hexex";
  std::vector<std::string> g = {"generate"};
  g.insert(g.end(), generate_args.begin(), generate_args.end());
  g.insert(g.end(), {"-o", in, "-q"});
  ASSERT_EQ(run_cli(g).exit_code, 0) << generate_args[0];
  const auto r = run_cli({"igm", in, "--hexes", hexes, "--json"});
  SCOPED_TRACE(generate_args[0] + " at N = " + hexes);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_TRUE(j["valid_igm"].get<bool>()) << j["check"].dump();
  EXPECT_EQ(j["hexes"].get<long>(), j["quantization"]["quantized_hexes"].get<long>());
  EXPECT_TRUE(j["method"] == "global" || j["method"] == "refined");
  EXPECT_EQ(j["method"] == "refined", j["tets_added"].get<int>() > 0);
  EXPECT_TRUE(j["untangle"].contains("ran"));
  if (j["untangle"]["ran"].get<bool>()) {
    EXPECT_FALSE(j["untangle"]["eps_schedule"].empty());
    EXPECT_GT(j["untangle"]["newton_iterations"].get<int>(), 0);
  }
  EXPECT_TRUE(j["step_seconds"].contains("solve"));
}

TEST(IgmStressSample, JitteredRandomPolycube) {
  expect_valid_map(
      {"polycube", "--random", "6", "--seed", "3", "--resolution", "2", "--jitter", "0.3"}, "100");
}

TEST(IgmStressSample, CoarsePrisms) {
  expect_valid_map({"prism-5"}, "8");
  expect_valid_map({"prism-3"}, "1");
}

TEST(IgmStressSample, ScrambledCharts) {
  expect_valid_map({"prism-6", "--scramble", "2", "--resolution", "2"}, "27");
  expect_valid_map({"ring", "--scramble", "5"}, "100");
}

}  // namespace
}  // namespace hexquant
