// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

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

// Every parameter of `f` rounded to a double (what a floating-point pipeline holds).
HexexFile to_doubles(HexexFile f) {
  for (Vec3Q& x : f.params) {
    for (int k = 0; k < 3; ++k) x[k] = from_double(x[k].get_d());
  }
  return f;
}

// exact = false writes each parameter as the exact decimal expansion of its double: a map whose
// values are all doubles reads back bit-identically (the shortest round-trip text "0.1" would
// read back as 1/10, a different rational than the double written).
TEST(Hexex, DoubleOutputReadsBackAsTheSameDoubles) {
  HEXQUANT_REQUIRE_DATA();
  const std::string dir = test::temp_dir();
  std::uintmax_t exact_bytes = 0, double_bytes = 0;
  std::size_t tets = 0;
  for (const auto& rel : test::sample_files()) {
    const auto f = read_hexex(test::data_path(rel));
    ASSERT_TRUE(f.ok()) << f.error().message;
    const HexexFile d = to_doubles(*f);
    const std::string out = dir + "/doubles.hexex";
    ASSERT_TRUE(write_hexex(out, d, {.exact = false}).ok());
    double_bytes += std::filesystem::file_size(out);
    const auto g = read_hexex(out);
    ASSERT_TRUE(g.ok()) << g.error().message;
    EXPECT_FALSE(g->rational_tokens) << rel;
    ASSERT_EQ(g->params.size(), d.params.size());
    for (std::size_t i = 0; i < d.params.size(); ++i) ASSERT_EQ(g->params[i], d.params[i]) << rel;
    for (std::size_t i = 0; i < d.positions.size(); ++i)
      ASSERT_EQ(g->positions[i], d.positions[i]) << rel;
    EXPECT_EQ(g->tets, d.tets);
    EXPECT_EQ(g->walls.size(), d.walls.size());
    ASSERT_TRUE(write_hexex(out, *f).ok());
    exact_bytes += std::filesystem::file_size(out);
    tets += f->tets.size();
  }
  // The samples' parameters are small dyadics or short fractions: the exact decimals of their
  // doubles stay within a small factor of the p/q text.
  RecordProperty("bytes_per_tet_exact", static_cast<int>(exact_bytes / tets));
  RecordProperty("bytes_per_tet_doubles", static_cast<int>(double_bytes / tets));
  EXPECT_LE(double_bytes, 3 * exact_bytes);
}

TEST(Hexex, DoubleOutputOfArbitraryValues) {
  using L = std::numeric_limits<double>;
  const std::vector<Rational> values = {
      Rational(1, 3),          from_double(0.1),         Rational(1, 10),
      from_double(-1e-300),    from_double(L::max()),    from_double(L::denorm_min()),
      from_double(123456.789), Rational(-7, 2),          from_double(0x1.fffffffffffffp+60)};
  HexexFile f;
  f.positions = {{0, 0, 0}, {0.1, 0, 0}, {0, 1.0 / 3.0, 0}, {0, 0, -1e-300}};
  f.tets = {{0, 1, 2, 3}};
  f.params.resize(4);
  for (int i = 0; i < 12; ++i) f.params[i / 3][i % 3] = values[i % values.size()];
  const std::string out = test::temp_dir() + "/arbitrary.hexex";
  ASSERT_TRUE(write_hexex(out, f, {.exact = false}).ok());
  const auto g = read_hexex(out);
  ASSERT_TRUE(g.ok()) << g.error().message;
  for (int i = 0; i < 12; ++i) {
    const Rational& q = f.params[i / 3][i % 3];
    // Non-dyadic values become their double (mpq_get_d), written exactly.
    EXPECT_EQ(g->params[i / 3][i % 3], from_double(q.get_d())) << to_string(q);
  }
  for (int v = 0; v < 4; ++v) EXPECT_EQ(g->positions[v], f.positions[v]);  // shortest round-trip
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
