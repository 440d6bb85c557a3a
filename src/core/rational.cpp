// SPDX-License-Identifier: MIT
#include "core/rational.h"

#include <bit>
#include <charconv>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace hexquant {

const char* to_string(ParseStatus s) {
  switch (s) {
    case ParseStatus::Ok: return "ok";
    case ParseStatus::Empty: return "empty token";
    case ParseStatus::Garbage: return "not a number";
    case ParseStatus::NotFinite: return "not a finite number";
    case ParseStatus::ZeroDenominator: return "zero denominator";
    case ParseStatus::TooLarge:  // the numbers are kMaxDecimalExponent, ... of rational.h
      return "too large for an exact parameter (allowed: decimal exponents up to +-4000, at "
             "most 20000 digits, numerator and denominator of at most 16384 bits)";
  }
  return "?";
}

namespace {

bool is_digit(char ch) { return ch >= '0' && ch <= '9'; }

bool looks_not_finite(std::string_view t) {
  std::string lower;
  for (char ch : t) lower += static_cast<char>(ch | 0x20);
  return lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos;
}

// Reads an optionally signed run of digits; returns false if there is none.
bool digits(std::string_view t, std::size_t& pos, bool allow_sign) {
  if (allow_sign && pos < t.size() && (t[pos] == '-' || t[pos] == '+')) ++pos;
  std::size_t start = pos;
  while (pos < t.size() && is_digit(t[pos])) ++pos;
  return pos > start;
}

// Sets z from a digit string (no sign) in base 10.
void set_mpz(mpz_class& z, std::string_view s) {
  if (s.size() < 19) {
    std::uint64_t v = 0;
    for (char ch : s) v = v * 10 + static_cast<std::uint64_t>(ch - '0');
    mpz_set_ui(z.get_mpz_t(), static_cast<unsigned long>(v));
    return;
  }
  std::string buf(s);
  mpz_set_str(z.get_mpz_t(), buf.c_str(), 10);
}

// Appends sign, digits / 10^k in positional notation (no exponent, no trailing zeros). `digits`
// is the decimal text of a non-negative integer.
void append_scaled(std::string& out, bool negative, std::string_view digits, std::size_t k) {
  if (negative) out += '-';
  if (k == 0) {
    out.append(digits);
    return;
  }
  std::size_t int_len = digits.size() > k ? digits.size() - k : 0;
  std::size_t frac_len = k;  // digits after the point, incl. leading zeros; drop trailing zeros
  std::size_t end = digits.size();
  while (frac_len > 0 && end > int_len && digits[end - 1] == '0') {
    --end;
    --frac_len;
  }
  if (int_len == 0) {
    out += '0';
  } else {
    out.append(digits.substr(0, int_len));
  }
  if (frac_len == 0) return;
  out += '.';
  if (digits.size() < k) out.append(k - digits.size(), '0');
  out.append(digits.substr(int_len, end - int_len));
}

// |num| / 2^k as exact decimal: |num| * 5^k / 10^k.
void append_dyadic(std::string& out, const mpz_class& num, unsigned long k) {
  mpz_class scaled;
  mpz_ui_pow_ui(scaled.get_mpz_t(), 5, k);
  scaled *= num;
  const bool negative = sgn(scaled) < 0;
  mpz_abs(scaled.get_mpz_t(), scaled.get_mpz_t());
  std::string digits(mpz_sizeinbase(scaled.get_mpz_t(), 10) + 1, '\0');
  mpz_get_str(digits.data(), 10, scaled.get_mpz_t());
  digits.resize(std::strlen(digits.c_str()));
  append_scaled(out, negative, digits, k);
}

bool within_bounds(const Rational& q) {
  return mpz_sizeinbase(q.get_num_mpz_t(), 2) <= kMaxRationalBits &&
         mpz_sizeinbase(q.get_den_mpz_t(), 2) <= kMaxRationalBits;
}

}  // namespace

std::string exact_decimal(const Rational& q) {
  const mpz_class& den = q.get_den();
  if (mpz_popcount(den.get_mpz_t()) != 1)
    throw std::invalid_argument("exact_decimal: denominator is not a power of two");
  std::string out;
  append_dyadic(out, q.get_num(), mpz_scan1(den.get_mpz_t(), 0));
  return out;
}

void append_exact_decimal(std::string& out, double d) {
  if (!std::isfinite(d)) throw std::invalid_argument("append_exact_decimal: not a finite double");
  int e = 0;
  const double f = std::frexp(std::fabs(d), &e);  // |d| = f * 2^e, f in [0.5, 1)
  // |d| = m * 2^(e - 53) with an integer m < 2^53 (exact, also for subnormals).
  auto m = static_cast<std::uint64_t>(std::ldexp(f, 53));
  int shift = e - 53;
  if (m == 0) {
    out += '0';
    return;
  }
  const int tz = std::countr_zero(m);
  m >>= tz;
  shift += tz;
  const bool negative = d < 0;
  char buf[24];
  if (shift >= 0) {  // an integer
    if (shift + std::bit_width(m) <= 64) {
      const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, m << shift);
      (void)ec;
      append_scaled(out, negative, std::string_view(buf, ptr - buf), 0);
      return;
    }
    mpz_class z(static_cast<unsigned long>(m));
    mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<unsigned long>(shift));
    if (negative) z = -z;
    append_dyadic(out, z, 0);
    return;
  }
  // m odd, |d| = m * 5^k / 10^k with k = -shift; 5^k fits beside m in 64 bits for small k.
  const auto k = static_cast<unsigned long>(-shift);
  std::uint64_t scaled = m;
  bool fits = true;
  for (unsigned long i = 0; i < k && fits; ++i) {
    fits = scaled <= std::numeric_limits<std::uint64_t>::max() / 5;
    scaled *= 5;
  }
  if (fits) {
    const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, scaled);
    (void)ec;
    append_scaled(out, negative, std::string_view(buf, ptr - buf), k);
    return;
  }
  mpz_class z(static_cast<unsigned long>(m));
  if (negative) z = -z;
  append_dyadic(out, z, k);
}

ParseStatus parse_rational(std::string_view t, Rational& out) {
  if (t.empty()) return ParseStatus::Empty;
  bool negative = false;
  std::size_t pos = 0;
  if (t[0] == '-' || t[0] == '+') {
    negative = t[0] == '-';
    pos = 1;
  }
  const std::size_t slash = t.find('/');
  if (slash != std::string_view::npos) {
    std::size_t p = pos;
    if (!digits(t, p, false) || p != slash) return ParseStatus::Garbage;
    std::size_t q = slash + 1;
    if (!digits(t, q, false) || q != t.size()) return ParseStatus::Garbage;
    if (slash - pos > kMaxTokenDigits || t.size() - slash - 1 > kMaxTokenDigits)
      return ParseStatus::TooLarge;
    mpz_class num, den;
    set_mpz(num, t.substr(pos, slash - pos));
    set_mpz(den, t.substr(slash + 1));
    if (den == 0) return ParseStatus::ZeroDenominator;
    if (negative) num = -num;
    out = Rational(num, den);
    out.canonicalize();
    return within_bounds(out) ? ParseStatus::Ok : ParseStatus::TooLarge;
  }
  // Decimal: int part, optional fraction, optional exponent; at least one mantissa digit.
  std::size_t p = pos;
  const std::size_t int_begin = p;
  while (p < t.size() && is_digit(t[p])) ++p;
  std::string mantissa(t.substr(int_begin, p - int_begin));
  long frac_digits = 0;
  if (p < t.size() && t[p] == '.') {
    ++p;
    const std::size_t frac_begin = p;
    while (p < t.size() && is_digit(t[p])) ++p;
    mantissa.append(t.substr(frac_begin, p - frac_begin));
    frac_digits = static_cast<long>(p - frac_begin);
  }
  if (mantissa.empty()) return looks_not_finite(t) ? ParseStatus::NotFinite : ParseStatus::Garbage;
  if (mantissa.size() > kMaxTokenDigits) return ParseStatus::TooLarge;
  long exponent = 0;
  if (p < t.size() && (t[p] == 'e' || t[p] == 'E')) {
    ++p;
    const std::size_t exp_begin = p;
    if (!digits(t, p, true)) return ParseStatus::Garbage;
    const auto [ptr, ec] = std::from_chars(t.data() + exp_begin + (t[exp_begin] == '+' ? 1 : 0),
                                           t.data() + p, exponent);
    if (ec == std::errc::result_out_of_range) {
      exponent = kMaxDecimalExponent + 1;  // too large, decided after the syntax check
    } else if (ec != std::errc()) {
      return ParseStatus::Garbage;
    }
    (void)ptr;
  }
  if (p != t.size()) return looks_not_finite(t) ? ParseStatus::NotFinite : ParseStatus::Garbage;
  // After the syntax, so "1e99999x" is garbage, not too large.
  if (exponent > kMaxDecimalExponent || exponent < -kMaxDecimalExponent)
    return ParseStatus::TooLarge;
  mpz_class num;
  set_mpz(num, mantissa);
  if (negative) num = -num;
  const long scale = exponent - frac_digits;
  mpz_class pow10;
  mpz_ui_pow_ui(pow10.get_mpz_t(), 10, static_cast<unsigned long>(scale < 0 ? -scale : scale));
  if (scale >= 0) {
    out = Rational(num * pow10);
  } else {
    out = Rational(num, pow10);
    out.canonicalize();
  }
  return within_bounds(out) ? ParseStatus::Ok : ParseStatus::TooLarge;
}

ParseStatus parse_double(std::string_view t, double& out) {
  if (t.empty()) return ParseStatus::Empty;
  const char* begin = t.data();
  if (*begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, t.data() + t.size(), out);
  if (ec == std::errc::result_out_of_range) return ParseStatus::NotFinite;
  if (ec != std::errc() || ptr != t.data() + t.size()) {
    return looks_not_finite(t) ? ParseStatus::NotFinite : ParseStatus::Garbage;
  }
  if (!std::isfinite(out)) return ParseStatus::NotFinite;
  return ParseStatus::Ok;
}

std::string to_string(const Rational& q) {
  if (q.get_den() == 1) return q.get_num().get_str();
  return q.get_str();
}

}  // namespace hexquant
