// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace hexquant
