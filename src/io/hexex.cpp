// SPDX-License-Identifier: MIT
#include "io/hexex.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace hexquant {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// Iterates non-blank lines and keeps the 1-based line number for messages.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      const std::size_t end = text_.find('\n', pos_);
      const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
      line = text_.substr(pos_, stop - pos_);
      pos_ = stop + 1;
      ++line_;
      for (char c : line) {
        if (!is_space(c)) return true;
      }
    }
    line = {};
    ++line_;  // the (virtual) line after the last one, for "found end of file"
    at_end_ = true;
    return false;
  }
  int line() const { return line_; }
  /// Bytes not read yet: a bound on how many entries the rest of the file can hold.
  std::size_t remaining() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 0;
  bool at_end_ = false;
};

int split(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    tokens.push_back(line.substr(i, j - i));
    i = j;
  }
  return static_cast<int>(tokens.size());
}

__extension__ typedef unsigned __int128 UInt128;

void set_mpz_u128(mpz_ptr z, UInt128 v) {
  const std::uint64_t limbs[2] = {static_cast<std::uint64_t>(v),
                                  static_cast<std::uint64_t>(v >> 64)};
  mpz_import(z, 2, -1, sizeof(std::uint64_t), 0, 0, limbs);
}

/// The shape both decimal readers share after the sign: digits [. digits] [e [+-] digits] up to the
/// end of the token, the exponent at most 1000 in magnitude; take(fraction) consumes one run of
/// digits (false: too many) and sets `any`. False: not that shape.
template <class Take>
bool read_decimal_shape(std::string_view t, std::size_t& p, Take&& take, const bool& any,
                        long& exponent) {
  if (!take(false)) return false;
  if (p < t.size() && t[p] == '.') {
    ++p;
    if (!take(true)) return false;
  }
  if (!any) return false;
  exponent = 0;
  if (p < t.size() && (t[p] == 'e' || t[p] == 'E')) {
    ++p;
    bool eneg = false;
    if (p < t.size() && (t[p] == '-' || t[p] == '+')) eneg = t[p++] == '-';
    const std::size_t e0 = p;
    for (; p < t.size() && t[p] >= '0' && t[p] <= '9'; ++p) {
      exponent = exponent * 10 + (t[p] - '0');
      if (exponent > 1000) return false;
    }
    if (p == e0) return false;
    if (eneg) exponent = -exponent;
  }
  return p == t.size();
}

/// Exact value of a short decimal "[-]d[.d][e[-]d]" (at most 38 significant digits, the scaled
/// numerator and 10^k below 10^38) without building strings or powers in GMP: numerator and
/// denominator in 128 bits, reduced by their common factors 2 and 5 (the only primes of 10^k),
/// so the result is canonical, as parse_rational's. False: not such a token (the caller then
/// uses parse_rational, which also produces the error statuses).
bool parse_short_decimal(std::string_view t, Rational& out) {
  std::size_t p = 0;
  const bool negative = !t.empty() && t[0] == '-';
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) p = 1;
  UInt128 num = 0;
  int digits = 0, frac = 0;
  bool any = false;
  auto take = [&](bool fraction) {
    for (; p < t.size() && t[p] >= '0' && t[p] <= '9'; ++p) {
      any = true;
      if (num == 0 && t[p] == '0') {
        if (fraction) ++frac;
        continue;
      }
      if (++digits > 38) return false;
      num = num * 10 + static_cast<unsigned>(t[p] - '0');
      if (fraction) ++frac;
    }
    return true;
  };
  long exponent = 0;
  if (!read_decimal_shape(t, p, take, any, exponent)) return false;
  int scale = static_cast<int>(exponent) - frac;  // value = num * 10^scale
  UInt128 den = 1;
  if (num == 0) scale = 0;
  for (; scale > 0; --scale) {
    if (num > (~UInt128(0)) / 20) return false;
    num *= 10;
  }
  for (; scale < 0; ++scale) {
    if (den > (~UInt128(0)) / 20) return false;
    den *= 10;
  }
  while (den > 1 && (num & 1) == 0 && (den & 1) == 0) {
    num >>= 1;
    den >>= 1;
  }
  while (den > 1 && num % 5 == 0 && den % 5 == 0) {
    num /= 5;
    den /= 5;
  }
  set_mpz_u128(out.get_num_mpz_t(), num);
  if (negative) mpz_neg(out.get_num_mpz_t(), out.get_num_mpz_t());
  set_mpz_u128(out.get_den_mpz_t(), den);
  return true;
}

// 10^n for n <= 19 (one uint64 chunk of decimal digits).
std::uint64_t pow10_u64(int n) {
  std::uint64_t v = 1;
  for (int i = 0; i < n; ++i) v *= 10;
  return v;
}

/// Exact value of a long decimal "[-+]d[.d][e[-+]d]" (more digits than parse_short_decimal takes,
/// as the exact decimal expansions of doubles that `--doubles` writes: 40-60 digits), canonical
/// as parse_rational's: the digits are read in 19-digit chunks into an integer N, value =
/// N 10^-f; the factors 2 of 10^f are cancelled by a shift and the factors 5 by one exact
/// division when 5^f divides N (always for the expansion of a double: its value is dyadic),
/// otherwise by the gcd. Limits far below parse_rational's (1000 digits, exponent +-1000) keep
/// the result within its bounds; false: not such a token (the caller uses parse_rational).
bool parse_long_decimal(std::string_view t, Rational& out) {
  std::size_t p = 0;
  const bool negative = !t.empty() && t[0] == '-';
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) p = 1;
  mpz_ptr num = out.get_num_mpz_t();
  mpz_set_ui(num, 0);
  std::uint64_t chunk = 0;
  int chunk_digits = 0, digits = 0;
  long frac = 0;
  bool any = false;
  auto flush = [&] {
    mpz_mul_ui(num, num, pow10_u64(chunk_digits));
    mpz_add_ui(num, num, chunk);
    chunk = 0;
    chunk_digits = 0;
  };
  auto take = [&](bool fraction) {
    for (; p < t.size() && t[p] >= '0' && t[p] <= '9'; ++p) {
      any = true;
      if (fraction) ++frac;
      if (digits == 0 && t[p] == '0') continue;  // leading zeros
      if (++digits > 1000) return false;
      chunk = chunk * 10 + static_cast<unsigned>(t[p] - '0');
      if (++chunk_digits == 19) flush();
    }
    return true;
  };
  long exponent = 0;
  if (!read_decimal_shape(t, p, take, any, exponent)) return false;
  if (chunk_digits > 0) flush();
  mpz_ptr den = out.get_den_mpz_t();
  mpz_set_ui(den, 1);
  if (mpz_sgn(num) == 0) return true;
  const long scale = exponent - frac;  // value = N 10^scale
  if (scale >= 0) {
    mpz_class p10;
    mpz_ui_pow_ui(p10.get_mpz_t(), 10, static_cast<unsigned long>(scale));
    mpz_mul(num, num, p10.get_mpz_t());
  } else {
    const unsigned long f = static_cast<unsigned long>(-scale);
    const unsigned long twos = std::min<unsigned long>(mpz_scan1(num, 0), f);
    mpz_tdiv_q_2exp(num, num, twos);
    // 5^f from a per-thread table (f <= 2000 here: the file's tokens share a few lengths).
    thread_local std::vector<mpz_class> powers_of_5;
    if (powers_of_5.size() <= f) {
      for (unsigned long k = powers_of_5.size(); k <= f; ++k)
        powers_of_5.push_back(k == 0 ? mpz_class(1) : mpz_class(powers_of_5[k - 1] * 5));
    }
    const mpz_class& p5 = powers_of_5[f];
    if (mpz_divisible_p(num, p5.get_mpz_t())) {
      mpz_divexact(num, num, p5.get_mpz_t());
      mpz_mul_2exp(den, den, f - twos);  // num is odd unless f - twos == 0
    } else {
      mpz_mul_2exp(den, p5.get_mpz_t(), f - twos);
      out.canonicalize();
    }
  }
  if (negative) mpz_neg(num, num);
  return true;
}

// The token as it appears in a message: at most 40 bytes, control bytes and bytes >= 0x80 as
// \xHH, so a message is printable ASCII whatever the file contains.
std::string quote(std::string_view t) {
  std::string s = "'";
  for (std::size_t i = 0; i < t.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    }
  }
  if (t.size() > 40) s += "...";
  return s + "'";
}

// Never trust a declared count for an allocation: an entry takes at least `min_bytes` bytes of
// the file (its shortest possible line, e.g. "0 0 0" and a newline for a vertex), so at most
// remaining / min_bytes + 1 entries can follow. Containers are reserved to that bound and grow
// as lines are read; a count larger than the file can hold fails at the end of the file.
std::size_t reservation(std::size_t declared, std::size_t remaining, std::size_t min_bytes) {
  return std::min(declared, remaining / min_bytes + 1);
}

// Shortest lines: "0 0 0", 16 one-digit tokens, "0 1 2 0", "0", "0 1", "0 1 2" (plus newline).
constexpr std::size_t kMinVertexLine = 6, kMinTetLine = 32, kMinWallLine = 8, kMinFeatureVertex = 2,
                      kMinFeatureEdge = 4, kMinFeatureFace = 6;

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : lines_(text), name_(name) {}

  Result<HexexFile> run() {
    HexexFile f;
    f.source = name_;
    int nv = 0, nt = 0;
    if (!count("the number of vertices", nv)) return err_;
    f.positions.reserve(reservation(nv, lines_.remaining(), kMinVertexLine));
    for (int v = 0; v < nv; ++v) {
      if (!expect_line({"vertex", v + 1, nv}, 3, 3)) return err_;
      f.positions.emplace_back();
      for (int k = 0; k < 3; ++k) {
        const ParseStatus s = parse_double(tok_[k], f.positions[v][k]);
        if (s != ParseStatus::Ok) {
          return fail("vertex " + std::to_string(v) + ": coordinate " + quote(tok_[k]) + " is " +
                      (s == ParseStatus::NotFinite ? "not a finite number" : "not a number"));
        }
      }
    }
    if (!count("the number of tets", nt)) return err_;
    const std::size_t tets_bound = reservation(nt, lines_.remaining(), kMinTetLine);
    f.tets.reserve(tets_bound);
    f.params.reserve(4 * tets_bound);
    f.tet_lines.reserve(tets_bound);
    for (int t = 0; t < nt; ++t) {
      if (!expect_line({"tet", t + 1, nt}, 16, 16, "4 vertex indices and 12 parameters"))
        return err_;
      f.tets.emplace_back();
      f.params.resize(f.params.size() + 4);
      f.tet_lines.push_back(lines_.line());
      for (int i = 0; i < 4; ++i) {
        if (!index(tok_[i], nv, "vertex index", f.tets[t][i])) return err_;
        for (int j = 0; j < i; ++j) {
          if (f.tets[t][j] == f.tets[t][i]) {
            return fail("tet " + std::to_string(t) + " repeats vertex " +
                        std::to_string(f.tets[t][i]));
          }
        }
      }
      for (int k = 0; k < 12; ++k) {
        const std::string_view tk = tok_[4 + k];
        Rational& q = f.params[4 * t + k / 3][k % 3];
        const ParseStatus s = tk.size() <= 40 && parse_short_decimal(tk, q) ? ParseStatus::Ok
                              : tk.size() > 40 && parse_long_decimal(tk, q) ? ParseStatus::Ok
                                                                            : parse_rational(tk, q);
        if (s != ParseStatus::Ok) {
          return fail("tet " + std::to_string(t) + ": parameter " + quote(tk) + ": " +
                      to_string(s));
        }
        if (tk.find('/') != std::string_view::npos) f.rational_tokens = true;
      }
    }
    // Optional sections: a single count starts the walls, three counts the features.
    std::string_view line;
    if (!lines_.next(line)) return f;
    int n = split(line, tok_);
    if (n == 1) {
      int nw = 0;
      if (!parse_count(tok_[0], "the number of wall facets", nw)) return err_;
      f.has_walls = true;
      const std::size_t walls_bound = reservation(nw, lines_.remaining(), kMinWallLine);
      f.walls.reserve(walls_bound);
      f.wall_lines.reserve(walls_bound);
      for (int w = 0; w < nw; ++w) {
        if (!expect_line({"wall facet", w + 1, nw}, 4, 4, "3 vertex indices and a distance"))
          return err_;
        f.walls.emplace_back();
        f.wall_lines.push_back(lines_.line());
        if (!triple(nv, "wall facet", f.walls[w].vertices)) return err_;
        if (parse_double(tok_[3], f.walls[w].distance) != ParseStatus::Ok)
          return fail("wall facet distance " + quote(tok_[3]) + " is not a finite number");
      }
      if (!lines_.next(line)) return f;
      n = split(line, tok_);
    }
    if (n != 3) {
      return fail(std::string("expected ") + (f.has_walls ? "" : "the number of wall facets or ") +
                  "the feature counts 'FV FE FF', found " + std::to_string(n) + " tokens");
    }
    int nfv = 0, nfe = 0, nff = 0;
    if (!parse_count(tok_[0], "the number of feature vertices", nfv) ||
        !parse_count(tok_[1], "the number of feature edges", nfe) ||
        !parse_count(tok_[2], "the number of feature faces", nff))
      return err_;
    f.has_features = true;
    auto& fm = f.features;
    const std::size_t rest = lines_.remaining();
    fm.vertices.reserve(reservation(nfv, rest, kMinFeatureVertex));
    fm.edges.reserve(reservation(nfe, rest, kMinFeatureEdge));
    fm.faces.reserve(reservation(nff, rest, kMinFeatureFace));
    f.feature_vertex_lines.reserve(fm.vertices.capacity());
    f.feature_edge_lines.reserve(fm.edges.capacity());
    f.feature_face_lines.reserve(fm.faces.capacity());
    for (int i = 0; i < nfv; ++i) {
      if (!expect_line({"feature vertex", i + 1, nfv}, 1, 1, "a vertex index")) return err_;
      f.feature_vertex_lines.push_back(lines_.line());
      fm.vertices.emplace_back();
      if (!index(tok_[0], nv, "feature vertex", fm.vertices[i])) return err_;
    }
    for (int i = 0; i < nfe; ++i) {
      if (!expect_line({"feature edge", i + 1, nfe}, 2, 2, "2 vertex indices")) return err_;
      f.feature_edge_lines.push_back(lines_.line());
      fm.edges.emplace_back();
      if (!index(tok_[0], nv, "feature edge vertex", fm.edges[i][0]) ||
          !index(tok_[1], nv, "feature edge vertex", fm.edges[i][1]))
        return err_;
      if (fm.edges[i][0] == fm.edges[i][1]) return fail("feature edge repeats its vertex");
    }
    for (int i = 0; i < nff; ++i) {
      if (!expect_line({"feature face", i + 1, nff}, 3, 3, "3 vertex indices")) return err_;
      f.feature_face_lines.push_back(lines_.line());
      fm.faces.emplace_back();
      if (!triple(nv, "feature face", fm.faces[i])) return err_;
    }
    if (lines_.next(line)) return fail("unexpected content after the feature section");
    return f;
  }

 private:
  Error fail(const std::string& what) {
    err_ = make_error(ErrorCode::MalformedInput,
                      name_ + ":" + std::to_string(lines_.line()) + ": " + what);
    return err_;
  }

  bool parse_count(std::string_view t, const std::string& what, int& out) {
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    const bool integer =
        ptr == t.data() + t.size() && (ec == std::errc() || ec == std::errc::result_out_of_range);
    if (!integer || v < 0 || (ec != std::errc() && t[0] == '-')) {
      fail("expected " + what + " (a non-negative integer), found " + quote(t));
      return false;
    }
    if (ec != std::errc() || v > kMaxHexexCount) {
      fail(what + " " + quote(t) + " exceeds the limit of " + std::to_string(kMaxHexexCount));
      return false;
    }
    out = static_cast<int>(v);
    return true;
  }

  bool count(const std::string& what, int& out) {
    std::string_view line;
    if (!lines_.next(line)) {
      fail("expected " + what + ", found end of file");
      return false;
    }
    const int n = split(line, tok_);
    if (n != 1) {
      fail("expected " + what + " alone on its line, found " + std::to_string(n) + " tokens");
      return false;
    }
    return parse_count(tok_[0], what, out);
  }

  // "<kind> <index> of <count>", built only for a message (not once per line).
  struct Entry {
    const char* kind;
    int index, count;
    std::string text() const {
      return std::string(kind) + " " + std::to_string(index) + " of " + std::to_string(count);
    }
  };

  bool expect_line(const Entry& entry, int min_tokens, int max_tokens,
                   const char* content = "3 coordinates") {
    const auto what = [&] { return entry.text(); };
    std::string_view line;
    if (!lines_.next(line)) {
      fail("expected " + what() + ", found end of file (the count announced more entries)");
      return false;
    }
    const int n = split(line, tok_);
    if (n < min_tokens || n > max_tokens) {
      fail(what() + ": expected " + content + ", found " + std::to_string(n) + " tokens");
      return false;
    }
    return true;
  }

  bool index(std::string_view t, int n, const std::string& what, int& out) {
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size()) {
      fail(what + " " + quote(t) + " is not an integer");
      return false;
    }
    if (v < 0 || v >= n) {
      fail(what + " " + std::to_string(v) + " is out of range [0, " + std::to_string(n) + ")");
      return false;
    }
    out = static_cast<int>(v);
    return true;
  }

  bool triple(int nv, const std::string& what, std::array<int, 3>& out) {
    for (int k = 0; k < 3; ++k) {
      if (!index(tok_[k], nv, what + " vertex", out[k])) return false;
    }
    if (out[0] == out[1] || out[1] == out[2] || out[0] == out[2]) {
      fail(what + " repeats a vertex");
      return false;
    }
    return true;
  }

  LineReader lines_;
  std::string name_;
  std::vector<std::string_view> tok_;
  Error err_;
};

void append_double(std::string& out, double d) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), d);  // shortest round-trip form
  (void)ec;
  out.append(buf, ptr);
}

// Same text as to_string(z), without a temporary string per number.
void append_integer(std::string& out, const mpz_class& z) {
  if (z.fits_slong_p()) {
    char buf[24];
    const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), z.get_si());
    (void)ec;
    out.append(buf, ptr);
    return;
  }
  const std::size_t old = out.size();
  out.resize(old + mpz_sizeinbase(z.get_mpz_t(), 10) +
             2);  // digits (maybe one too many), sign, NUL
  mpz_get_str(out.data() + old, 10, z.get_mpz_t());
  out.resize(old + std::strlen(out.data() + old));
}

// Same text as to_string(q): "p/q", or "p" for integers.
void append_rational(std::string& out, const Rational& q) {
  append_integer(out, q.get_num());
  if (q.get_den() != 1) {
    out += '/';
    append_integer(out, q.get_den());
  }
}

}  // namespace

Result<HexexFile> parse_hexex(std::string_view text, const std::string& name) {
  return Parser(text, name).run();
}

Result<HexexFile> read_hexex(const std::string& path) {
  auto text = read_text_file(path);  // one read of the known size; regular files only
  if (!text) return text.error();
  return parse_hexex(*text, path);
}

std::string format_hexex(const HexexFile& f, const HexexWriteOptions& options) {
  std::string out;
  out.reserve(f.tets.size() * (options.exact ? 400 : 600) + f.positions.size() * 64);
  out += std::to_string(f.positions.size()) + "\n";
  for (const Vec3d& p : f.positions) {
    for (int k = 0; k < 3; ++k) {
      if (k) out += ' ';
      append_double(out, p[k]);
    }
    out += '\n';
  }
  out += std::to_string(f.tets.size()) + "\n";
  for (std::size_t t = 0; t < f.tets.size(); ++t) {
    for (int i = 0; i < 4; ++i) {
      out += std::to_string(f.tets[t][i]);
      out += ' ';
    }
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 3; ++k) {
        const Rational& q = f.params[4 * t + i][k];
        if (options.exact) {
          append_rational(out, q);
        } else {
          // The reader takes decimal parameters at their exact value, so shortest round-trip
          // text (0.1) would read back as a different rational than the double written.
          append_exact_decimal(out, q.get_d());
        }
        out += (i == 3 && k == 2) ? '\n' : ' ';
      }
    }
  }
  const bool walls = options.walls && f.has_walls;
  const bool features = options.features && f.has_features;
  if (walls) {
    out += std::to_string(f.walls.size()) + "\n";
    for (const WallFacet& w : f.walls) {
      out += std::to_string(w.vertices[0]) + " " + std::to_string(w.vertices[1]) + " " +
             std::to_string(w.vertices[2]) + " ";
      append_double(out, w.distance);
      out += '\n';
    }
  }
  if (features) {
    const auto& fm = f.features;
    out += std::to_string(fm.vertices.size()) + " " + std::to_string(fm.edges.size()) + " " +
           std::to_string(fm.faces.size()) + "\n";
    for (int v : fm.vertices) out += std::to_string(v) + "\n";
    for (const auto& e : fm.edges) out += std::to_string(e[0]) + " " + std::to_string(e[1]) + "\n";
    for (const auto& t : fm.faces)
      out += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  }
  return out;
}

Result<bool> write_hexex(const std::string& path, const HexexFile& f,
                         const HexexWriteOptions& options) {
  return write_file_atomic(path, format_hexex(f, options));
}

}  // namespace hexquant
