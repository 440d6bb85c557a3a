// SPDX-License-Identifier: MIT
// The .hexex reader's fast path for short decimals gives exactly parse_rational's values.
#include <gtest/gtest.h>

#include <random>

#include "io/hexex.h"

namespace hexquant {
namespace {

std::string random_decimal(std::mt19937& rng) {
  std::string s;
  const unsigned sign = rng() % 6;
  if (sign < 2) s += '-';
  if (sign == 2) s += '+';
  const int int_digits = static_cast<int>(rng() % 6), frac_digits = static_cast<int>(rng() % 42);
  for (int i = 0; i < int_digits; ++i) s += static_cast<char>('0' + rng() % 10);
  if (frac_digits > 0 || int_digits == 0) {
    s += '.';
    for (int i = 0; i < std::max(1, frac_digits); ++i)
      s += static_cast<char>('0' + (rng() % 4 == 0 ? 0 : rng() % 10));
  }
  if (rng() % 4 == 0) s += "e" + std::to_string(static_cast<int>(rng() % 41) - 20);
  return s;
}

TEST(HexexDecimals, ShortDecimalsAreExactAndCanonical) {
  std::mt19937 rng(11);
  const std::vector<std::string> fixed = {"0", "-0", "0.0", "1", "-1.5", "0.1", "1e3", "12.5E-2",
                                          "0.5000000000000000000000000000000000000000001",
                                          "7.787984021430020220577716827392578125", "100e-2",
                                          "-0.098129388269587725", ".5", "5.", "1.25e+1",
                                          "99999999999999999999999999999999999999"};
  for (int round = 0; round < 200; ++round) {
    std::string text = "4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1\n0 1 2 3";
    std::vector<std::string> tokens;
    for (int k = 0; k < 12; ++k) {
      const std::size_t i = static_cast<std::size_t>(12 * round + k);
      tokens.push_back(i < fixed.size() ? fixed[i] : random_decimal(rng));
      text += " " + tokens.back();
    }
    text += "\n";
    const auto f = parse_hexex(text, "inline");
    ASSERT_TRUE(f.ok()) << f.error().message << "\n" << text;
    for (int k = 0; k < 12; ++k) {
      Rational expected;
      ASSERT_EQ(parse_rational(tokens[k], expected), ParseStatus::Ok) << tokens[k];
      const Rational& got = f->params[k / 3][k % 3];
      EXPECT_EQ(got, expected) << tokens[k];
      EXPECT_EQ(mpz_cmp(got.get_den_mpz_t(), expected.get_den_mpz_t()), 0) << tokens[k];
      EXPECT_EQ(mpz_cmp(got.get_num_mpz_t(), expected.get_num_mpz_t()), 0) << tokens[k];
    }
  }
}

}  // namespace
}  // namespace hexquant
