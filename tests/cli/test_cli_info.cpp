// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "support/test_support.h"

namespace hexquant {
namespace {

TEST(CliInfo, JsonHasTheDocumentedKeys) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = test::run_cli({"info", test::data_path("mc3d-tests/minimal.hexex"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"vertices", "tets", "boundary_faces", "inverted_tets", "degenerate_tets",
                        "non_seamless_faces", "unaligned_boundary_faces", "singular_edges",
                        "singular_edges_by_valence", "singular_nodes", "parametric_volume", "exact",
                        "walls", "seconds"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["tets"], 5);
  EXPECT_EQ(j["boundary_faces"], 12);
  EXPECT_EQ(j["singular_edges"], 12);
  EXPECT_EQ(j["singular_edges_by_valence"]["boundary"]["1"], 12);
  EXPECT_TRUE(j["singular_edges_by_valence"]["interior"].empty());
  EXPECT_EQ(j["singular_nodes"], 8);
  EXPECT_EQ(j["exact"], true);
  EXPECT_EQ(j["walls"], 0);
}

TEST(CliInfo, CheckFlagRejectsInvertedTets) {
  HEXQUANT_REQUIRE_DATA();
  const std::string f = test::data_path("mc3d-tests/minimal_invalid_charts.hexex");
  const auto r = test::run_cli({"info", f, "--json"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.json()["inverted_tets"], 1);
  EXPECT_EQ(r.json()["degenerate_tets"], 1);
  EXPECT_EQ(r.json()["exact"], false);
  EXPECT_EQ(test::run_cli({"info", f, "--check"}).exit_code, 3);
}

TEST(CliInfo, UsageErrors) {
  EXPECT_EQ(test::run_cli({}).exit_code, 64);
  EXPECT_EQ(test::run_cli({"info"}).exit_code, 64);
  EXPECT_EQ(test::run_cli({"info", "--help"}).exit_code, 0);
  EXPECT_EQ(test::run_cli({"frobnicate"}).exit_code, 64);
}

}  // namespace
}  // namespace hexquant
