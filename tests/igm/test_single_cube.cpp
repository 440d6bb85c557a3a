// SPDX-License-Identifier: MIT
// Issue 12 item 1: on a single unit cube every unknown of the integer-grid map is fixed, so the
// reduced system is empty. `hexquant mesh` and `hexquant igm` must give the single-hex mesh,
// exit 0, and print exactly one JSON object (CHOLMOD prints nothing on stdout).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace hexquant {
namespace {

using test::run_cli;

// Parses stdout as exactly one JSON object (nothing before or after it).
nlohmann::json one_json_object(const std::string& out) {
  nlohmann::json j = nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(j.is_discarded()) << "stdout is not one JSON value:\n" << out;
  EXPECT_TRUE(j.is_object()) << out;
  return j;
}

void expect_single_hex(const std::string& input, const std::string& dir) {
  SCOPED_TRACE(input);
  const auto m = run_cli({"mesh", input, "-o", dir + "/cube.mesh", "--json"});
  EXPECT_EQ(m.exit_code, 0) << m.err;
  const auto mj = one_json_object(m.out);
  ASSERT_TRUE(mj.is_object());
  EXPECT_EQ(mj.value("hexes", -1), 1) << m.out;
  EXPECT_TRUE(mj["igm"]["valid_igm"].get<bool>()) << m.out;

  const auto g = run_cli({"igm", input, "-o", dir + "/cube_igm.hexex", "--json"});
  EXPECT_EQ(g.exit_code, 0) << g.err;
  const auto gj = one_json_object(g.out);
  ASSERT_TRUE(gj.is_object());
  EXPECT_EQ(gj.value("hexes", -1), 1) << g.out;
  EXPECT_TRUE(gj.value("valid_igm", false)) << g.out;
  EXPECT_EQ(gj.value("free_variables", -1), 0) << "the single cube should leave nothing free";
}

TEST(SingleCube, GeneratedBox) {
  const std::string dir = test::temp_dir();
  ASSERT_EQ(run_cli({"generate", "box", "-o", dir + "/box.hexex"}).exit_code, 0);
  expect_single_hex(dir + "/box.hexex", dir);
}

TEST(SingleCube, GeneratedUnitPolycube) {
  const std::string dir = test::temp_dir();
  ASSERT_EQ(run_cli({"generate", "polycube", "--boxes", "0,0,0,1,1,1", "-o", dir + "/pc.hexex"})
                .exit_code,
            0);
  expect_single_hex(dir + "/pc.hexex", dir);
}

TEST(SingleCube, Mc3dMinimal) {
  HEXQUANT_REQUIRE_DATA();
  expect_single_hex(test::data_path("mc3d-tests/minimal.hexex"), test::temp_dir());
}

}  // namespace
}  // namespace hexquant
