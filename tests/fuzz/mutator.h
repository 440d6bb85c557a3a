// SPDX-License-Identifier: MIT
// A structured mutator of .hexex text for the CLI fuzzing harness (hexquant_fuzz). It knows the
// file's layout (vertex count, vertex lines, tet count, tet lines, optional wall / feature
// sections) and applies mutations a hostile or careless user produces: truncation, line
// deletion / duplication / swaps, huge, negative, NaN and infinite numbers, zero denominators,
// huge counts, binary garbage, CRLF line ends, bytes that are not UTF-8, duplicate, degenerate
// and inverted tets, broken seams, bad wall and feature sections.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace hexquant::fuzz {

enum class Mutation {
  Truncate,
  DeleteLine,
  DuplicateLine,
  SwapLines,
  HugeNumber,
  NegativeNumber,
  NanInf,
  ZeroDenominator,
  HugeCount,
  CountOffByOne,
  BinaryGarbage,
  Crlf,
  NonUtf8,
  DuplicateTet,
  DegenerateTet3d,
  DegenerateTetParam,
  InvertTet,
  SwapTetIndices,
  BrokenSeam,
  IndexOutOfRange,
  RepeatedVertex,
  HugeCoordinate,
  Whitespace,
  LongToken,
  BigRational,
  WallSection,
  FeatureSection,
  kCount
};
const char* to_string(Mutation m);

/// The layout of a .hexex text, as far as it can be recognised (a mutated text may not have
/// one; the mutations then fall back to line- and byte-level changes).
struct Layout {
  std::vector<std::string> lines;  // without '\n'
  int n_vertices = -1, n_tets = -1;
  int vertex_begin = 1, tet_count_line = -1, tet_begin = -1, rest_begin = -1;
  bool valid() const { return n_vertices >= 0 && n_tets >= 0; }
};
Layout parse_layout(const std::string& text);

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}
  /// Applies 1..max_mutations random mutations; `applied` receives their names.
  std::string mutate(const std::string& text, int max_mutations, std::vector<Mutation>& applied);
  /// Applies one specific mutation.
  std::string apply(const std::string& text, Mutation m);

 private:
  int uniform(int lo, int hi);  // inclusive
  bool coin(double p = 0.5);
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<std::size_t>(uniform(0, static_cast<int>(v.size()) - 1))];
  }
  std::string replace_token(Layout& l, bool tets, bool params, const std::string& with);
  int random_tet_line(const Layout& l);
  int random_vertex_line(const Layout& l);
  std::mt19937_64 rng_;
};

/// Splits on '\n' (keeps '\r'); join adds '\n' after every line.
std::vector<std::string> split_lines(const std::string& text);
std::string join_lines(const std::vector<std::string>& lines);
std::vector<std::string> split_tokens(const std::string& line);
std::string join_tokens(const std::vector<std::string>& tokens);

}  // namespace hexquant::fuzz
