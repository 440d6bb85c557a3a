// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

#include "core/rational.h"

namespace hexquant {
namespace {

Rational parse(const char* s) {
  Rational q;
  EXPECT_EQ(parse_rational(s, q), ParseStatus::Ok) << s;
  return q;
}

TEST(Rational, ParsesFractionsCanonically) {
  EXPECT_EQ(parse("2/4"), Rational(1, 2));
  EXPECT_EQ(parse("2/4").get_den(), 2);  // reduced, not only equal
  EXPECT_EQ(parse("-6/3"), Rational(-2));
  EXPECT_EQ(parse("+3/9"), Rational(1, 3));
  const char* big =
      "-199833018277688116854999600804781444248140441314051178018270129402389690495244038161881759"
      "/144835559573601113940289514826390117457815466606283106512746713684832396147914204441916531";
  Rational q = parse(big);
  EXPECT_LT(q, 0);
  mpz_class g;
  mpz_gcd(g.get_mpz_t(), q.get_num_mpz_t(), q.get_den_mpz_t());
  EXPECT_EQ(g, 1);
  EXPECT_GT(q.get_den(), 0);
  EXPECT_EQ(parse(to_string(q).c_str()), q);
}

TEST(Rational, ParsesDecimalsExactly) {
  EXPECT_EQ(parse("0.1"), Rational(1, 10));
  EXPECT_EQ(parse("-2.50"), Rational(-5, 2));
  EXPECT_EQ(parse("1e3"), Rational(1000));
  EXPECT_EQ(parse("125E-3"), Rational(1, 8));
  EXPECT_EQ(parse("3"), Rational(3));
  EXPECT_EQ(parse(".5"), Rational(1, 2));
  EXPECT_EQ(parse("5."), Rational(5));
  EXPECT_EQ(parse("0.0002765953540802001953125"), Rational(0.0002765953540802001953125));
}

TEST(Rational, RejectsBadTokens) {
  Rational q;
  EXPECT_EQ(parse_rational("1/0", q), ParseStatus::ZeroDenominator);
  EXPECT_EQ(parse_rational("abc", q), ParseStatus::Garbage);
  EXPECT_EQ(parse_rational("nan", q), ParseStatus::NotFinite);
  EXPECT_EQ(parse_rational("-inf", q), ParseStatus::NotFinite);
  EXPECT_EQ(parse_rational("1/2/3", q), ParseStatus::Garbage);
  EXPECT_EQ(parse_rational("1.5/2", q), ParseStatus::Garbage);
  EXPECT_EQ(parse_rational("", q), ParseStatus::Empty);
  EXPECT_EQ(parse_rational("1e", q), ParseStatus::Garbage);
  EXPECT_EQ(parse_rational("0x10", q), ParseStatus::Garbage);
  EXPECT_EQ(parse_rational("-", q), ParseStatus::Garbage);
}

TEST(Rational, BoundsExponentsAndSizes) {
  Rational q;
  // The bounds are far beyond every double (at most 1075 bits) ...
  EXPECT_EQ(parse_rational("1e4000", q), ParseStatus::Ok);
  EXPECT_EQ(parse_rational("-1e-4000", q), ParseStatus::Ok);
  EXPECT_EQ(parse_rational(exact_decimal(Rational(std::numeric_limits<double>::denorm_min())), q),
            ParseStatus::Ok);
  EXPECT_EQ(parse_rational(exact_decimal(Rational(std::numeric_limits<double>::max())), q),
            ParseStatus::Ok);
  // ... but one short token cannot ask for a 330,000-bit number any more.
  EXPECT_EQ(parse_rational("1e99999", q), ParseStatus::TooLarge);
  EXPECT_EQ(parse_rational("1e4001", q), ParseStatus::TooLarge);
  EXPECT_EQ(parse_rational("1e-4001", q), ParseStatus::TooLarge);
  EXPECT_EQ(parse_rational("1e99999999999999999999999", q), ParseStatus::TooLarge);
  EXPECT_EQ(parse_rational("1e99999x", q), ParseStatus::Garbage);
  // Canonical numerator and denominator: at most kMaxRationalBits bits each.
  std::string digits(4900, '7');  // 7...7 has 4900 * log2(10) = 16277 bits
  EXPECT_EQ(parse_rational(digits + "/3", q), ParseStatus::Ok);
  EXPECT_EQ(parse_rational(digits + "77/3", q), ParseStatus::Ok);
  const std::string more = digits + std::string(40, '7');  // 4940 digits: 16410 bits
  EXPECT_EQ(parse_rational(more + "/3", q), ParseStatus::TooLarge);
  EXPECT_EQ(parse_rational("1/" + more, q), ParseStatus::TooLarge);
  // A long but reducible token is fine: only the canonical value counts.
  EXPECT_EQ(parse_rational("1." + std::string(6000, '0'), q), ParseStatus::Ok);
  EXPECT_EQ(q, 1);
  EXPECT_EQ(parse_rational(std::string(kMaxTokenDigits + 1, '1'), q), ParseStatus::TooLarge);
  EXPECT_NE(std::string(to_string(ParseStatus::TooLarge)).find("4000"), std::string::npos);
}

TEST(Rational, ParsesDoublesStrictly) {
  double d = 0;
  EXPECT_EQ(parse_double("1.5", d), ParseStatus::Ok);
  EXPECT_EQ(d, 1.5);
  EXPECT_EQ(parse_double("+2", d), ParseStatus::Ok);
  EXPECT_EQ(d, 2.0);
  EXPECT_EQ(parse_double("nan", d), ParseStatus::NotFinite);
  EXPECT_EQ(parse_double("inf", d), ParseStatus::NotFinite);
  EXPECT_EQ(parse_double("1e999", d), ParseStatus::NotFinite);
  EXPECT_EQ(parse_double("1.0x", d), ParseStatus::Garbage);
}

TEST(Rational, RoundTripsThroughText) {
  for (const char* s : {"0", "-7", "1/3", "-22/7", "123456789012345678901234567890/11"}) {
    const Rational q = parse(s);
    Rational back;
    ASSERT_EQ(parse_rational(to_string(q), back), ParseStatus::Ok);
    EXPECT_EQ(back, q);
    EXPECT_EQ(to_string(q), s);
  }
}

TEST(Rational, ExactDecimalOfDyadics) {
  EXPECT_EQ(exact_decimal(from_double(0.5)), "0.5");
  EXPECT_EQ(exact_decimal(from_double(-0.0002765953540802001953125)),
            "-0.0002765953540802001953125");
  EXPECT_EQ(exact_decimal(Rational(-3)), "-3");
  EXPECT_EQ(exact_decimal(Rational(0)), "0");
  EXPECT_EQ(exact_decimal(Rational(1, 1024)), "0.0009765625");
  EXPECT_EQ(exact_decimal(Rational(-5, 2)), "-2.5");
  EXPECT_EQ(exact_decimal(from_double(0.1)),
            "0.1000000000000000055511151231257827021181583404541015625");
  EXPECT_THROW(exact_decimal(Rational(1, 3)), std::invalid_argument);
  EXPECT_THROW(exact_decimal(Rational(1, 10)), std::invalid_argument);
}

// append_exact_decimal(d) is the text of exact_decimal(from_double(d)); it reads back as the
// same rational (parse_rational) and as the same double (parse_double, i.e. any strtod).
void expect_exact_decimal(double d) {
  std::string s;
  append_exact_decimal(s, d);
  EXPECT_EQ(s, exact_decimal(from_double(d))) << d;
  EXPECT_LE(s.size(), 1077u);
  Rational q;
  ASSERT_EQ(parse_rational(s, q), ParseStatus::Ok) << s;
  EXPECT_EQ(q, from_double(d)) << s;
  double back = 0;
  ASSERT_EQ(parse_double(s, back), ParseStatus::Ok) << s;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(d == 0 ? 0.0 : d))
      << s;
}

TEST(Rational, ExactDecimalOfDoublesRoundTrips) {
  using L = std::numeric_limits<double>;
  for (double d : {0.0, -0.0, 1.0, -2.5, 0.1, 1e-300, -123456.789, 0x1.fffffffffffffp-3, 4e15,
                   9007199254740993.0, 18446744073709551616.0, 3.0e19, L::max(), -L::max(),
                   L::min(), L::denorm_min(), -L::denorm_min(), L::epsilon(), 1.0 / 3.0}) {
    expect_exact_decimal(d);
  }
  // Random bit patterns (every exponent) and random values of typical parameter magnitudes.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  for (int i = 0; i < 3000; ++i) {
    const double bits = std::bit_cast<double>(rng());
    if (std::isfinite(bits)) expect_exact_decimal(bits);
    expect_exact_decimal(u(rng));
  }
}

}  // namespace
}  // namespace hexquant
