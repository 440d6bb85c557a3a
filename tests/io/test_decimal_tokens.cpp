// SPDX-License-Identifier: MIT
// The .hexex reader's fast paths for short and long decimals give exactly parse_rational's values.
#include <gtest/gtest.h>

#include <cmath>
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
  const std::vector<std::string> fixed = {"0",
                                          "-0",
                                          "0.0",
                                          "1",
                                          "-1.5",
                                          "0.1",
                                          "1e3",
                                          "12.5E-2",
                                          "0.5000000000000000000000000000000000000000001",
                                          "7.787984021430020220577716827392578125",
                                          "100e-2",
                                          "-0.098129388269587725",
                                          ".5",
                                          "5.",
                                          "1.25e+1",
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

// Long tokens (the reader's 19-digit-chunk path): exact decimal expansions of random doubles of
// every magnitude (as `--doubles` writes them), long non-dyadic decimals, exponents, leading and
// trailing zeros; each the same canonical rational as parse_rational's.
TEST(HexexDecimals, LongDecimalsAreExactAndCanonical) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::string> tokens = {"-0.00000000000000000000000000000000000000000000000000",
                                     "0.1000000000000000055511151231257827021181583404541015625",
                                     "123456789012345678901234567890123456789012345678901234567890",
                                     "1.00000000000000000000000000000000000000000000000000000e-7",
                                     "+0.33333333333333333333333333333333333333333333333e+20"};
  for (int i = 0; i < 600; ++i) {
    std::string t;
    if (i % 3 == 0) {
      append_exact_decimal(t, std::ldexp(u(rng), static_cast<int>(rng() % 120) - 80));
    } else if (i % 3 == 1) {
      append_exact_decimal(t, u(rng) * 1000);
    } else {
      for (int d = 0; d < 41 + static_cast<int>(rng() % 30); ++d) {
        if (d == 3) t += '.';
        t += static_cast<char>('0' + rng() % 10);
      }
      if (rng() % 2) t += "e" + std::to_string(static_cast<int>(rng() % 61) - 30);
    }
    tokens.push_back(t);
  }
  while (tokens.size() % 12) tokens.push_back("1");
  int long_tokens = 0;
  for (std::size_t first = 0; first < tokens.size(); first += 12) {
    std::string text = "4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1\n0 1 2 3";
    for (std::size_t k = first; k < first + 12; ++k) text += " " + tokens[k];
    text += "\n";
    const auto f = parse_hexex(text, "inline");
    ASSERT_TRUE(f.ok()) << f.error().message << "\n" << text;
    for (std::size_t k = 0; k < 12; ++k) {
      const std::string& tk = tokens[first + k];
      long_tokens += tk.size() > 40;
      Rational expected;
      ASSERT_EQ(parse_rational(tk, expected), ParseStatus::Ok) << tk;
      const Rational& got = f->params[k / 3][k % 3];
      EXPECT_EQ(mpz_cmp(got.get_den_mpz_t(), expected.get_den_mpz_t()), 0) << tk;
      EXPECT_EQ(mpz_cmp(got.get_num_mpz_t(), expected.get_num_mpz_t()), 0) << tk;
    }
  }
  EXPECT_GT(long_tokens, 400);
}

}  // namespace
}  // namespace hexquant
