// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>

#include "io/hexex.h"
#include "param/param.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

TEST(Hexex, ReadsMinimal) {
  HEXQUANT_REQUIRE_DATA();
  const auto f = read_hexex(test::data_path("mc3d-tests/minimal.hexex"));
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->positions.size(), 8u);
  EXPECT_EQ(f->tets.size(), 5u);
  EXPECT_FALSE(f->rational_tokens);
  EXPECT_FALSE(f->has_walls);
  EXPECT_FALSE(f->has_features);
  EXPECT_EQ(f->params[4 * 1 + 1], Vec3Q(Rational(1), Rational(1), Rational(1)));
}

TEST(Hexex, ParsesSectionsByLineShape) {
  const std::string text =
      "4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1\n0 1 2 3 0 0 0 1/2 0 0 0 2/4 0 0 0 1\n"
      "1\n0 2 1 0.25\n1 1 1\n3\n0 1\n0 1 2\n";
  const auto f = parse_hexex(text, "inline");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_TRUE(f->rational_tokens);
  EXPECT_EQ(f->params[2][1], Rational(1, 2));
  ASSERT_TRUE(f->has_walls);
  EXPECT_EQ(f->walls[0].distance, 0.25);
  ASSERT_TRUE(f->has_features);
  EXPECT_EQ(f->features.vertices, std::vector<int>{3});
  // Features without walls: three counts right after the tets.
  const auto g = parse_hexex("4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1\n0 1 2 3 0 0 0 1 0 0 0 1 0 0 0 1\n"
                             "0 0 1\n0 1 2\n",
                             "inline");
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_FALSE(g->has_walls);
  EXPECT_EQ(g->features.faces.size(), 1u);
}

// Writing and re-reading reproduces every rational exactly (all exact sample files).
TEST(Hexex, ExactRoundTripOnEverySampleFile) {
  HEXQUANT_REQUIRE_DATA();
  const auto files = test::sample_files();
  ASSERT_GE(files.size(), 38u);
  const std::string dir = test::temp_dir();
  for (const auto& rel : files) {
    const auto f = read_hexex(test::data_path(rel));
    ASSERT_TRUE(f.ok()) << f.error().message;
    ASSERT_TRUE(f->rational_tokens) << rel;
    const std::string out = dir + "/roundtrip.hexex";
    ASSERT_TRUE(write_hexex(out, *f).ok());
    const auto g = read_hexex(out);
    ASSERT_TRUE(g.ok()) << g.error().message;
    ASSERT_EQ(g->params.size(), f->params.size());
    for (std::size_t i = 0; i < f->params.size(); ++i) ASSERT_EQ(g->params[i], f->params[i]) << rel;
    for (std::size_t i = 0; i < f->positions.size(); ++i)
      ASSERT_EQ(g->positions[i], f->positions[i]) << rel;
    EXPECT_EQ(g->tets, f->tets);
    EXPECT_EQ(g->walls.size(), f->walls.size());
    EXPECT_EQ(g->features.faces, f->features.faces);
    EXPECT_EQ(g->features.edges, f->features.edges);
  }
}

TEST(Hexex, AtomicWriteLeavesNothingOnFailure) {
  const std::string dir = test::temp_dir();
  const auto r = write_file_atomic(dir + "/no/such/dir/out.hexex", "x");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace hexquant
