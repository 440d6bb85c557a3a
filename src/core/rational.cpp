// SPDX-License-Identifier: MIT
#include "core/rational.h"

#include <charconv>
#include <cstring>
#include <limits>

namespace hexquant {

const char* to_string(ParseStatus s) {
  switch (s) {
    case ParseStatus::Ok: return "ok";
    case ParseStatus::Empty: return "empty token";
    case ParseStatus::Garbage: return "not a number";
    case ParseStatus::NotFinite: return "not a finite number";
    case ParseStatus::ZeroDenominator: return "zero denominator";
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

}  // namespace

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
    mpz_class num, den;
    set_mpz(num, t.substr(pos, slash - pos));
    set_mpz(den, t.substr(slash + 1));
    if (den == 0) return ParseStatus::ZeroDenominator;
    if (negative) num = -num;
    out = Rational(num, den);
    out.canonicalize();
    return ParseStatus::Ok;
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
  long exponent = 0;
  if (p < t.size() && (t[p] == 'e' || t[p] == 'E')) {
    ++p;
    const std::size_t exp_begin = p;
    if (!digits(t, p, true)) return ParseStatus::Garbage;
    const auto [ptr, ec] = std::from_chars(t.data() + exp_begin + (t[exp_begin] == '+' ? 1 : 0),
                                           t.data() + p, exponent);
    if (ec != std::errc() || exponent > 100000 || exponent < -100000) return ParseStatus::Garbage;
    (void)ptr;
  }
  if (p != t.size()) return looks_not_finite(t) ? ParseStatus::NotFinite : ParseStatus::Garbage;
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
  return ParseStatus::Ok;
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
