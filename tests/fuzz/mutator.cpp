// SPDX-License-Identifier: MIT
#include "fuzz/mutator.h"

#include <algorithm>
#include <charconv>

namespace hexquant::fuzz {

const char* to_string(Mutation m) {
  switch (m) {
    case Mutation::Truncate:
      return "truncate";
    case Mutation::DeleteLine:
      return "delete-line";
    case Mutation::DuplicateLine:
      return "duplicate-line";
    case Mutation::SwapLines:
      return "swap-lines";
    case Mutation::HugeNumber:
      return "huge-number";
    case Mutation::NegativeNumber:
      return "negative-number";
    case Mutation::NanInf:
      return "nan-inf";
    case Mutation::ZeroDenominator:
      return "zero-denominator";
    case Mutation::HugeCount:
      return "huge-count";
    case Mutation::CountOffByOne:
      return "count-off-by-one";
    case Mutation::BinaryGarbage:
      return "binary-garbage";
    case Mutation::Crlf:
      return "crlf";
    case Mutation::NonUtf8:
      return "non-utf8";
    case Mutation::DuplicateTet:
      return "duplicate-tet";
    case Mutation::DegenerateTet3d:
      return "degenerate-tet-3d";
    case Mutation::DegenerateTetParam:
      return "degenerate-tet-param";
    case Mutation::InvertTet:
      return "invert-tet";
    case Mutation::SwapTetIndices:
      return "swap-tet-indices";
    case Mutation::BrokenSeam:
      return "broken-seam";
    case Mutation::IndexOutOfRange:
      return "index-out-of-range";
    case Mutation::RepeatedVertex:
      return "repeated-vertex";
    case Mutation::HugeCoordinate:
      return "huge-coordinate";
    case Mutation::Whitespace:
      return "whitespace";
    case Mutation::LongToken:
      return "long-token";
    case Mutation::BigRational:
      return "big-rational";
    case Mutation::WallSection:
      return "wall-section";
    case Mutation::FeatureSection:
      return "feature-section";
    case Mutation::kCount:
      break;
  }
  return "?";
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      out.push_back(text.substr(pos));
      break;
    }
    out.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::vector<std::string> split_tokens(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string join_tokens(const std::vector<std::string>& tokens) {
  std::string out;
  for (std::size_t i = 0; i < tokens.size(); ++i) out += (i ? " " : "") + tokens[i];
  return out;
}

namespace {

bool parse_int(const std::string& s, long long& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

Layout parse_layout(const std::string& text) {
  Layout l;
  l.lines = split_lines(text);
  long long nv = 0, nt = 0;
  if (l.lines.empty() || !parse_int(l.lines[0], nv) || nv < 0) return l;
  if (static_cast<long long>(l.lines.size()) < nv + 2) return l;
  l.tet_count_line = static_cast<int>(nv) + 1;
  if (!parse_int(l.lines[l.tet_count_line], nt) || nt < 0) return l;
  if (static_cast<long long>(l.lines.size()) < nv + 2 + nt) return l;
  l.n_vertices = static_cast<int>(nv);
  l.n_tets = static_cast<int>(nt);
  l.tet_begin = l.tet_count_line + 1;
  l.rest_begin = l.tet_begin + l.n_tets;
  return l;
}

int Mutator::uniform(int lo, int hi) {
  if (hi < lo) return lo;
  return std::uniform_int_distribution<int>(lo, hi)(rng_);
}

bool Mutator::coin(double p) {
  return std::bernoulli_distribution(p)(rng_);
}

int Mutator::random_tet_line(const Layout& l) {
  if (!l.valid() || l.n_tets == 0) return -1;
  return l.tet_begin + uniform(0, l.n_tets - 1);
}

int Mutator::random_vertex_line(const Layout& l) {
  if (!l.valid() || l.n_vertices == 0) return -1;
  return l.vertex_begin + uniform(0, l.n_vertices - 1);
}

// Replaces one token of a random vertex line (tets = false) or tet line (tets = true; a
// parameter if `params`, else a vertex index) by `with`.
std::string Mutator::replace_token(Layout& l, bool tets, bool params, const std::string& with) {
  const int line = tets ? random_tet_line(l) : random_vertex_line(l);
  if (line < 0) {
    if (l.lines.empty()) return with + "\n";
    auto& any = l.lines[static_cast<std::size_t>(uniform(0, static_cast<int>(l.lines.size()) - 1))];
    any = with;
    return join_lines(l.lines);
  }
  auto tok = split_tokens(l.lines[line]);
  if (tok.empty()) tok.push_back(with);
  int k = 0;
  if (tets && tok.size() >= 16) {
    k = params ? uniform(4, 15) : uniform(0, 3);
  } else {
    k = uniform(0, static_cast<int>(tok.size()) - 1);
  }
  tok[k] = with;
  l.lines[line] = join_tokens(tok);
  return join_lines(l.lines);
}

std::string Mutator::apply(const std::string& text, Mutation m) {
  Layout l = parse_layout(text);
  auto& lines = l.lines;
  const int n_lines = static_cast<int>(lines.size());
  auto any_line = [&] { return uniform(0, std::max(0, n_lines - 1)); };
  static const std::vector<std::string> kHuge = {"1e99999",
                                                 "1e4000",
                                                 "1e-4000",
                                                 "1e4001",
                                                 "-1e300",
                                                 "1e300",
                                                 "1e308",
                                                 "1e-320",
                                                 "99999999999999999999999999999999999999",
                                                 "18446744073709551616",
                                                 "9223372036854775807",
                                                 "2147483648",
                                                 "1e9",
                                                 "123456789012345678901234567890/7",
                                                 "1/18446744073709551616"};
  static const std::vector<std::string> kNanInf = {"nan",  "-nan",     "NaN",   "inf",   "-inf",
                                                   "+inf", "infinity", "1e999", "-1e999"};
  static const std::vector<std::string> kCounts = {
      "500000000", "499999999", "2147483647",           "2147483648", "-1",
      "0",         "1e3",       "99999999999999999999", "4294967296"};
  switch (m) {
    case Mutation::Truncate: {
      if (text.empty()) return text;
      return text.substr(0,
                         static_cast<std::size_t>(uniform(0, static_cast<int>(text.size()) - 1)));
    }
    case Mutation::DeleteLine:
      if (n_lines > 0) lines.erase(lines.begin() + any_line());
      return join_lines(lines);
    case Mutation::DuplicateLine:
      if (n_lines > 0) {
        const int i = any_line();
        lines.insert(lines.begin() + i, lines[i]);
      }
      return join_lines(lines);
    case Mutation::SwapLines:
      if (n_lines > 1) std::swap(lines[any_line()], lines[any_line()]);
      return join_lines(lines);
    case Mutation::HugeNumber:
      return replace_token(l, coin(0.7), true, pick(kHuge));
    case Mutation::NegativeNumber: {
      const bool tets = coin(0.6);
      return replace_token(l, tets, tets && coin(0.5), coin() ? "-1" : "-0");
    }
    case Mutation::NanInf:
      return replace_token(l, coin(0.5), true, pick(kNanInf));
    case Mutation::ZeroDenominator:
      return replace_token(l, true, true, std::to_string(uniform(-3, 3)) + "/0");
    case Mutation::HugeCount: {
      std::vector<int> count_lines = {0};
      if (l.tet_count_line >= 0) count_lines.push_back(l.tet_count_line);
      if (l.rest_begin >= 0 && l.rest_begin < n_lines) count_lines.push_back(l.rest_begin);
      if (lines.empty()) return pick(kCounts) + "\n";
      const int i = pick(count_lines);
      auto tok = split_tokens(lines[i]);
      if (tok.empty()) tok.push_back("0");
      tok[static_cast<std::size_t>(uniform(0, static_cast<int>(tok.size()) - 1))] = pick(kCounts);
      lines[i] = join_tokens(tok);
      if (coin(0.3)) lines.resize(static_cast<std::size_t>(i) + 1);  // the tiny-file case
      return join_lines(lines);
    }
    case Mutation::CountOffByOne: {
      const int i = (l.tet_count_line >= 0 && coin()) ? l.tet_count_line : 0;
      long long v = 0;
      if (i < n_lines && parse_int(lines[i], v)) lines[i] = std::to_string(v + (coin() ? 1 : -1));
      return join_lines(lines);
    }
    case Mutation::BinaryGarbage: {
      std::string out = text;
      const int n = uniform(1, 64);
      std::string garbage;
      for (int i = 0; i < n; ++i) garbage += static_cast<char>(uniform(0, 255));
      const auto at = static_cast<std::size_t>(uniform(0, static_cast<int>(out.size())));
      if (coin(0.3)) return out.substr(0, at) + garbage;
      out.insert(at, garbage);
      return out;
    }
    case Mutation::Crlf: {
      std::string out;
      for (char c : text) {
        if (c == '\n') out += '\r';
        out += c;
      }
      return out;
    }
    case Mutation::NonUtf8: {
      static const std::vector<std::string> bytes = {
          "\xff", "\xc3", "\xe2\x82", "\xed\xa0\x80", "\xf8\x88\x80\x80\x80", "\xc0\xaf"};
      if (lines.empty()) return pick(bytes) + "\n";
      auto& line = lines[static_cast<std::size_t>(any_line())];
      line.insert(static_cast<std::size_t>(uniform(0, static_cast<int>(line.size()))), pick(bytes));
      return join_lines(lines);
    }
    case Mutation::DuplicateTet: {
      const int a = random_tet_line(l), b = random_tet_line(l);
      if (a < 0) return join_lines(lines);
      if (coin()) {
        lines[b] = lines[a];  // same count, one tet twice
      } else {
        lines.insert(lines.begin() + a, lines[a]);
        lines[l.tet_count_line] = std::to_string(l.n_tets + 1);
      }
      return join_lines(lines);
    }
    case Mutation::DegenerateTet3d: {
      // Moves one vertex of a tet onto another one (or onto the plane of the other three).
      const int t = random_tet_line(l);
      if (t < 0) return join_lines(lines);
      const auto tok = split_tokens(lines[t]);
      long long a = 0, b = 0;
      if (tok.size() < 4 || !parse_int(tok[0], a) || !parse_int(tok[1], b))
        return join_lines(lines);
      if (a < 0 || b < 0 || a >= l.n_vertices || b >= l.n_vertices) return join_lines(lines);
      lines[static_cast<std::size_t>(l.vertex_begin + b)] =
          lines[static_cast<std::size_t>(l.vertex_begin + a)];
      return join_lines(lines);
    }
    case Mutation::DegenerateTetParam: {
      const int t = random_tet_line(l);
      if (t < 0) return join_lines(lines);
      auto tok = split_tokens(lines[t]);
      if (tok.size() != 16) return join_lines(lines);
      const int a = uniform(0, 3), b = uniform(0, 3);
      for (int k = 0; k < 3; ++k) tok[4 + 3 * b + k] = tok[4 + 3 * a + k];
      lines[t] = join_tokens(tok);
      return join_lines(lines);
    }
    case Mutation::InvertTet:
    case Mutation::SwapTetIndices: {
      // InvertTet swaps two corners (indices and parameters): inverted in 3D and parameter
      // space alike. SwapTetIndices swaps only the indices: the map no longer fits the mesh.
      const int t = random_tet_line(l);
      if (t < 0) return join_lines(lines);
      auto tok = split_tokens(lines[t]);
      if (tok.size() != 16) return join_lines(lines);
      const int a = uniform(0, 3), b = (a + uniform(1, 3)) % 4;
      std::swap(tok[a], tok[b]);
      if (m == Mutation::InvertTet)
        for (int k = 0; k < 3; ++k) std::swap(tok[4 + 3 * a + k], tok[4 + 3 * b + k]);
      lines[t] = join_tokens(tok);
      return join_lines(lines);
    }
    case Mutation::BrokenSeam: {
      // A small change of one parameter: the map is no longer seamless at that corner.
      const int t = random_tet_line(l);
      if (t < 0) return join_lines(lines);
      auto tok = split_tokens(lines[t]);
      if (tok.size() != 16) return join_lines(lines);
      std::string& p = tok[static_cast<std::size_t>(uniform(4, 15))];
      static const std::vector<std::string> deltas = {"1", "3", "0001", "7"};
      if (p.find('/') != std::string::npos || p.find('.') != std::string::npos) {
        p += pick(deltas);
      } else {
        p += coin() ? ".001" : ".5";
      }
      lines[t] = join_tokens(tok);
      return join_lines(lines);
    }
    case Mutation::IndexOutOfRange:
      return replace_token(l, true, false, std::to_string(l.n_vertices + uniform(0, 2)));
    case Mutation::RepeatedVertex: {
      const int t = random_tet_line(l);
      if (t < 0) return join_lines(lines);
      auto tok = split_tokens(lines[t]);
      if (tok.size() < 4) return join_lines(lines);
      tok[1] = tok[0];
      lines[t] = join_tokens(tok);
      return join_lines(lines);
    }
    case Mutation::HugeCoordinate:
      return replace_token(
          l, false, false,
          pick(std::vector<std::string>{"1e300", "-1e300", "1e-300", "1e30", "4.9e-324", "1e308",
                                        "1.7976931348623157e308"}));
    case Mutation::Whitespace: {
      if (lines.empty()) return "\n\n";
      const int i = any_line();
      if (coin()) {
        lines.insert(lines.begin() + i, coin() ? "" : " \t ");
      } else {
        lines[i] = "\t " + lines[i] + "  \v";
      }
      return join_lines(lines);
    }
    case Mutation::LongToken: {
      std::string t(static_cast<std::size_t>(uniform(100, 30000)), '7');
      if (coin()) t = "0." + t;
      return replace_token(l, coin(0.7), true, t);
    }
    case Mutation::BigRational: {
      // 3000..5500 digits: around the bound of 16384 bits on either side.
      const auto digits = static_cast<std::size_t>(uniform(3000, 5500));
      std::string num(digits, '3'), den(digits, '7');
      num[0] = '1';
      return replace_token(l, true, true, coin() ? num + "/" + den : "1/" + den);
    }
    case Mutation::WallSection:
    case Mutation::FeatureSection: {
      if (!l.valid()) return join_lines(lines);
      lines.resize(static_cast<std::size_t>(l.rest_begin));
      const int nv = std::max(1, l.n_vertices);
      auto vertex = [&] { return std::to_string(uniform(-1, nv)); };
      // Walls from real tet faces (mostly) or random triples.
      auto face = [&] {
        const int t = random_tet_line(l);
        auto tok = t >= 0 ? split_tokens(lines[t]) : std::vector<std::string>{};
        if (tok.size() >= 4 && coin(0.8)) {
          const int skip = uniform(0, 3);
          std::string f;
          for (int k = 0; k < 4; ++k)
            if (k != skip) f += (f.empty() ? "" : " ") + tok[k];
          return f;
        }
        return vertex() + " " + vertex() + " " + vertex();
      };
      if (m == Mutation::WallSection) {
        const int n = uniform(0, 12);
        lines.push_back(std::to_string(n + (coin(0.1) ? 1 : 0)));
        for (int i = 0; i < n; ++i)
          lines.push_back(face() + " " + (coin(0.9) ? std::string("0.5") : pick(kNanInf)));
      }
      if (m == Mutation::FeatureSection || coin(0.3)) {
        const int fv = uniform(0, 3), fe = uniform(0, 3), ff = uniform(0, 3);
        lines.push_back(std::to_string(fv) + " " + std::to_string(fe) + " " + std::to_string(ff));
        for (int i = 0; i < fv; ++i) lines.push_back(vertex());
        for (int i = 0; i < fe; ++i) lines.push_back(vertex() + " " + vertex());
        for (int i = 0; i < ff; ++i) lines.push_back(face());
      }
      return join_lines(lines);
    }
    case Mutation::kCount:
      break;
  }
  return text;
}

std::string Mutator::mutate(const std::string& text, int max_mutations,
                            std::vector<Mutation>& applied) {
  // Half the mutations keep the file well-formed (semantic: geometry, seams, orientation,
  // sections, line ends), so the later stages see them too; the others break the syntax.
  static const std::vector<Mutation> semantic = {Mutation::Crlf,
                                                 Mutation::Whitespace,
                                                 Mutation::DuplicateTet,
                                                 Mutation::DegenerateTet3d,
                                                 Mutation::DegenerateTetParam,
                                                 Mutation::InvertTet,
                                                 Mutation::SwapTetIndices,
                                                 Mutation::BrokenSeam,
                                                 Mutation::HugeCoordinate,
                                                 Mutation::WallSection,
                                                 Mutation::FeatureSection,
                                                 Mutation::BigRational,
                                                 Mutation::HugeNumber,
                                                 Mutation::NegativeNumber};
  std::string out = text;
  const int n = coin(0.6) ? 1 : uniform(2, std::max(2, max_mutations));
  for (int i = 0; i < n; ++i) {
    const auto m = coin(0.5)
                       ? pick(semantic)
                       : static_cast<Mutation>(uniform(0, static_cast<int>(Mutation::kCount) - 1));
    applied.push_back(m);
    out = apply(out, m);
  }
  return out;
}

}  // namespace hexquant::fuzz
