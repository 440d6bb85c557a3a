// SPDX-License-Identifier: MIT
// Exact numbers: GMP rationals, exact 3-vectors, and the small double/int vectors used beside them.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace hexquant {

/// Exact rational number. Always canonical (reduced, positive denominator) after any operation of
/// gmpxx; values built from strings are canonicalized by parse_rational().
using Rational = mpq_class;

/// Small fixed-size vector with component-wise arithmetic.
template <class T>
struct Vec3 {
  std::array<T, 3> c{};

  Vec3() = default;
  Vec3(T x, T y, T z) : c{std::move(x), std::move(y), std::move(z)} {}
  T& operator[](int i) { return c[static_cast<std::size_t>(i)]; }
  const T& operator[](int i) const { return c[static_cast<std::size_t>(i)]; }

  friend Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
  friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
  friend Vec3 operator-(const Vec3& a) { return {-a[0], -a[1], -a[2]}; }
  friend Vec3 operator*(const T& s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
  Vec3& operator+=(const Vec3& b) {
    for (int i = 0; i < 3; ++i) c[i] += b[i];
    return *this;
  }
  Vec3& operator-=(const Vec3& b) {
    for (int i = 0; i < 3; ++i) c[i] -= b[i];
    return *this;
  }
  friend bool operator==(const Vec3& a, const Vec3& b) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }
};

using Vec3d = Vec3<double>;
using Vec3i = Vec3<std::int64_t>;

/// Exact 3-vector. gmpxx expression templates do not mix with the generic operators, so the
/// arithmetic is spelled out.
struct Vec3Q {
  std::array<Rational, 3> c;

  Vec3Q() = default;
  Vec3Q(Rational x, Rational y, Rational z) : c{std::move(x), std::move(y), std::move(z)} {}
  Rational& operator[](int i) { return c[static_cast<std::size_t>(i)]; }
  const Rational& operator[](int i) const { return c[static_cast<std::size_t>(i)]; }

  friend Vec3Q operator+(const Vec3Q& a, const Vec3Q& b) {
    return {Rational(a[0] + b[0]), Rational(a[1] + b[1]), Rational(a[2] + b[2])};
  }
  friend Vec3Q operator-(const Vec3Q& a, const Vec3Q& b) {
    return {Rational(a[0] - b[0]), Rational(a[1] - b[1]), Rational(a[2] - b[2])};
  }
  friend Vec3Q operator-(const Vec3Q& a) { return {Rational(-a[0]), Rational(-a[1]), Rational(-a[2])}; }
  friend Vec3Q operator*(const Rational& s, const Vec3Q& a) {
    return {Rational(s * a[0]), Rational(s * a[1]), Rational(s * a[2])};
  }
  Vec3Q& operator+=(const Vec3Q& b) {
    for (int i = 0; i < 3; ++i) c[i] += b[i];
    return *this;
  }
  Vec3Q& operator-=(const Vec3Q& b) {
    for (int i = 0; i < 3; ++i) c[i] -= b[i];
    return *this;
  }
  friend bool operator==(const Vec3Q& a, const Vec3Q& b) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }
  static Vec3Q from(const Vec3i& v) { return {Rational(v[0]), Rational(v[1]), Rational(v[2])}; }
};

inline double to_double(const Rational& q) { return q.get_d(); }
inline Vec3d to_double(const Vec3Q& v) { return {v[0].get_d(), v[1].get_d(), v[2].get_d()}; }
/// Exact conversion of a finite double to a rational (every double is a dyadic rational).
inline Rational from_double(double d) { return Rational(d); }

/// Result of parsing one numeric token.
enum class ParseStatus { Ok, Empty, Garbage, NotFinite, ZeroDenominator, TooLarge };

/// Bounds of an exact parameter token (parse_rational), far beyond anything a seamless map
/// needs (every double is a rational of at most 1075 bits): an explicit decimal exponent of at
/// most kMaxDecimalExponent in magnitude, at most kMaxTokenDigits digits, and a canonical value
/// whose numerator and denominator have at most kMaxRationalBits bits each (10^4000 has 13288).
/// Without them one 7-byte token ("1e99999") costs every later exact computation a
/// 330,000-bit number.
inline constexpr long kMaxDecimalExponent = 4000;
inline constexpr std::size_t kMaxTokenDigits = 20000;
inline constexpr std::size_t kMaxRationalBits = 16384;
const char* to_string(ParseStatus s);

/// Parses a parameter token exactly: "p/q" (GMP syntax, any length), an integer, or a decimal
/// "[-]d[.d][e[-]d]" read as the exact decimal value (0.1 becomes 1/10, not the nearest double).
/// The result is canonical. "nan", "inf", a zero denominator and anything else are rejected;
/// values beyond the bounds above give ParseStatus::TooLarge.
ParseStatus parse_rational(std::string_view token, Rational& out);

/// Parses a double token (positions); rejects NaN, infinities and trailing garbage.
ParseStatus parse_double(std::string_view token, double& out);

/// "p/q", or "p" for integers.
std::string to_string(const Rational& q);

/// Exact decimal expansion of a dyadic rational (every finite double is one), e.g.
/// "-0.0002765953540802001953125": parse_rational reads it back as the same rational and strtod
/// as the same double. Throws std::invalid_argument unless the denominator is a power of two.
std::string exact_decimal(const Rational& dyadic);
/// Appends the exact decimal expansion of the finite double `d` (same text as
/// exact_decimal(from_double(d)), without building a rational). A double in [1, 2) takes at
/// most 54 characters (plus a sign), the longest (subnormals) 1077.
void append_exact_decimal(std::string& out, double d);

inline double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }
inline double det3(const Vec3d& a, const Vec3d& b, const Vec3d& c) { return dot(a, cross(b, c)); }

}  // namespace hexquant
