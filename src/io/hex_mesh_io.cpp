// SPDX-License-Identifier: MIT
// Hex mesh readers (formats.md §2). All three formats are read as a stream of whitespace-separated
// tokens that remember their line, so a record may span lines (MEDIT allows it) and every message
// names file:line. Counts are checked against the bytes left before anything is allocated.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <map>

#include "io/hex_mesh_io.h"
#include "io/files.h"

namespace hexquant {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string quote(std::string_view t) {
  std::string s(t.substr(0, 40));
  if (t.size() > 40) s += "...";
  return "'" + s + "'";
}

struct Token {
  std::string_view text;
  int line = 0;
};

// Whitespace-separated tokens; `#` starts a comment to the end of the line when comments are on.
class Tokens {
 public:
  Tokens(std::string_view text, const std::string& name, bool comments)
      : text_(text), name_(name), comments_(comments) {}

  bool next(Token& t) {
    skip();
    if (pos_ >= text_.size()) {
      t = {{}, line_};
      return false;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    t = {text_.substr(start, pos_ - start), line_};
    last_line_ = line_;
    return true;
  }
  bool peek(Token& t) {
    const std::size_t p = pos_;
    const int l = line_, ll = last_line_;
    const bool ok = next(t);
    pos_ = p, line_ = l, last_line_ = ll;
    return ok;
  }
  // The rest of the current line (after the last token read), for free-text header lines.
  std::string_view rest_of_line() {
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    std::string_view r = text_.substr(pos_, end - pos_);
    pos_ = end;
    return r;
  }
  // Moves to the start of the next line and returns that whole line (VTK's free title line).
  std::string_view next_line() {
    rest_of_line();
    if (pos_ >= text_.size()) return {};
    ++pos_, ++line_;
    return rest_of_line();
  }
  // Skips whole lines up to and including the next blank one (VTK METADATA blocks).
  void skip_to_blank_line() {
    rest_of_line();
    while (pos_ < text_.size()) {
      ++pos_, ++line_;  // the '\n'
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      const std::string_view l = text_.substr(pos_, end - pos_);
      pos_ = end;
      if (std::all_of(l.begin(), l.end(), is_space)) return;
    }
  }
  std::size_t remaining() const { return text_.size() - std::min(pos_, text_.size()); }
  int line() const { return line_; }
  int last_line() const { return last_line_; }
  const std::string& name() const { return name_; }

 private:
  void skip() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (is_space(c)) {
        ++pos_;
      } else if (comments_ && c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  std::string name_;
  bool comments_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int last_line_ = 1;
};

// Shared parsing helpers: every failure records "file:line: what" and returns false.
class Reader {
 public:
  Reader(std::string_view text, const std::string& name, bool comments)
      : tok_(text, name, comments) {}

  bool fail(int line, const std::string& what, ErrorCode code = ErrorCode::MalformedInput) {
    err_ = make_error(code, tok_.name() + ":" + std::to_string(line) + ": " + what);
    return false;
  }
  bool fail(const std::string& what) { return fail(tok_.last_line(), what); }

  bool token(Token& t, const std::string& what) {
    if (tok_.next(t)) return true;
    return fail(tok_.line(), "expected " + what + ", found end of file");
  }
  bool keyword(const char* word) {
    Token t;
    if (!token(t, std::string("'") + word + "'")) return false;
    if (!iequals(t.text, word))
      return fail(t.line, std::string("expected '") + word + "', found " + quote(t.text));
    return true;
  }
  bool integer(long long& out, const std::string& what, Token* where = nullptr) {
    Token t;
    if (!token(t, what)) return false;
    if (where) *where = t;
    const auto [ptr, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), out);
    if (ec != std::errc() || ptr != t.text.data() + t.text.size())
      return fail(t.line, "expected " + what + " (an integer), found " + quote(t.text));
    return true;
  }
  bool index(int& out, long long base, long long n, const std::string& what, Token* where) {
    long long v = 0;
    if (!integer(v, what, where)) return false;
    if (v - base < 0 || v - base >= n) {
      return fail(where->line, what + " " + std::to_string(v) + " is out of range [" +
                                   std::to_string(base) + ", " + std::to_string(n + base) + ")");
    }
    out = static_cast<int>(v - base);
    return true;
  }
  bool real(double& out, const std::string& what) {
    Token t;
    if (!token(t, what)) return false;
    const ParseStatus s = parse_double(t.text, out);
    if (s != ParseStatus::Ok) {
      return fail(t.line,
                  what + " " + quote(t.text) + " is " +
                      (s == ParseStatus::NotFinite ? "not a finite number" : "not a number"));
    }
    return true;
  }
  // A record count: non-negative and small enough that `tokens_per_record` tokens each (at least
  // one character and one separator per token) fit in what is left of the file.
  bool count(long long& out, const std::string& what, long long tokens_per_record) {
    Token t;
    if (!integer(out, "the number of " + what, &t)) return false;
    if (out < 0) return fail(t.line, "negative number of " + what + " " + std::to_string(out));
    const long long room = static_cast<long long>(tok_.remaining()) + 1;
    if (out > 2000000000LL || (out > 0 && out > room / (2 * tokens_per_record))) {
      return fail(t.line, std::to_string(out) + " " + what + " announced, but the " +
                              std::to_string(tok_.remaining()) + " bytes left hold at most " +
                              std::to_string(room / (2 * tokens_per_record)));
    }
    return true;
  }

  Tokens tok_;
  Error err_;
};

// Hexes whose corners repeat a vertex are degenerate records, not hexahedra.
bool distinct_corners(const std::array<int, 8>& h) {
  std::array<int, 8> s = h;
  std::sort(s.begin(), s.end());
  return std::adjacent_find(s.begin(), s.end()) == s.end();
}

// ---------------------------------------------------------------------------------------------
// MEDIT

struct MeditSection {
  const char* name;
  int tokens;   // per record (for Vertices: 3 coordinates + ref)
  bool volume;  // a non-hex volume element: the mesh is not a pure hex mesh
};
constexpr MeditSection kSkipped[] = {
    {"Edges", 3, false},
    {"Triangles", 4, false},
    {"Quadrilaterals", 5, false},
    {"Corners", 1, false},
    {"Ridges", 1, false},
    {"RequiredVertices", 1, false},
    {"RequiredEdges", 1, false},
    {"RequiredTriangles", 1, false},
    {"RequiredQuadrilaterals", 1, false},
    {"Normals", 3, false},
    {"NormalAtVertices", 2, false},
    {"Tangents", 3, false},
    {"TangentAtVertices", 2, false},
    {"Tetrahedra", 5, true},
    {"Prisms", 7, true},
    {"Pyramids", 6, true},
};

class MeditReader : public Reader {
 public:
  using Reader::Reader;

  bool run(HexMeshFile& f) {
    bool have_vertices = false;
    Token kw;
    while (tok_.next(kw)) {
      if (iequals(kw.text, "End")) break;
      if (iequals(kw.text, "MeshVersionFormatted")) {
        long long v = 0;
        if (!integer(v, "the mesh version")) return false;
        if (v < 1 || v > 4) return fail("unsupported MeshVersionFormatted " + std::to_string(v));
      } else if (iequals(kw.text, "Dimension")) {
        long long d = 0;
        if (!integer(d, "the dimension")) return false;
        if (d != 3) return fail("Dimension " + std::to_string(d) + ": a hex mesh needs 3");
      } else if (iequals(kw.text, "Vertices")) {
        if (have_vertices) return fail(kw.line, "a second Vertices section");
        have_vertices = true;
        if (!vertices(f)) return false;
      } else if (iequals(kw.text, "Hexahedra")) {
        if (!hexahedra(f)) return false;
      } else if (!skipped(kw, f)) {
        return false;
      }
    }
    if (!have_vertices) return fail(tok_.line(), "no Vertices section");
    // Hexahedra may precede Vertices: indices are checked once both are known.
    const long long nv = f.mesh.n_vertices();
    for (int h = 0; h < f.mesh.n_hexes(); ++h) {
      for (int v : f.mesh.hexes[h]) {
        if (v >= nv) {
          return fail(f.hex_lines[h], "hex " + std::to_string(h + 1) + ": vertex " +
                                          std::to_string(v + 1) + " is out of range [1, " +
                                          std::to_string(nv + 1) + ")");
        }
      }
    }
    return true;
  }

 private:
  bool vertices(HexMeshFile& f) {
    long long n = 0;
    if (!count(n, "vertices", 4)) return false;
    f.mesh.vertices.resize(static_cast<std::size_t>(n));
    for (auto& p : f.mesh.vertices) {
      for (int k = 0; k < 3; ++k)
        if (!real(p[k], "vertex coordinate")) return false;
      long long ref = 0;
      if (!integer(ref, "the vertex reference number")) return false;
    }
    return true;
  }

  bool hexahedra(HexMeshFile& f) {
    long long n = 0;
    if (!count(n, "hexahedra", 9)) return false;
    const std::size_t old = f.mesh.hexes.size();
    f.mesh.hexes.resize(old + static_cast<std::size_t>(n));
    f.hex_lines.resize(f.mesh.hexes.size());
    f.hex_refs.resize(f.mesh.hexes.size());
    for (std::size_t h = old; h < f.mesh.hexes.size(); ++h) {
      Token t;
      for (int i = 0; i < 8; ++i) {
        // Upper bound checked at the end (the Vertices section may come later).
        if (!index(f.mesh.hexes[h][i], 1, 2000000000LL, "hex vertex", &t)) return false;
        if (i == 0) f.hex_lines[h] = t.line;
      }
      long long ref = 0;
      if (!integer(ref, "the hex reference number")) return false;
      f.hex_refs[h] = static_cast<int>(std::clamp<long long>(ref, INT32_MIN, INT32_MAX));
      if (!distinct_corners(f.mesh.hexes[h]))
        return fail(f.hex_lines[h], "hex " + std::to_string(h + 1) + " repeats a vertex");
    }
    return true;
  }

  bool skipped(const Token& kw, HexMeshFile& f) {
    for (const MeditSection& s : kSkipped) {
      if (!iequals(kw.text, s.name)) continue;
      long long n = 0;
      if (!count(n, s.name, s.tokens)) return false;
      if (s.volume && n > 0) {
        return fail(kw.line, std::to_string(n) + " " + s.name + ": not a pure hexahedral mesh",
                    ErrorCode::InvalidInput);
      }
      Token t;
      for (long long i = 0; i < n * s.tokens; ++i)
        if (!token(t, std::string("an entry of ") + s.name)) return false;
      f.ignored_elements += n;
      return true;
    }
    return fail(kw.line, "unknown MEDIT keyword " + quote(kw.text) +
                             " (this reader knows Vertices, Hexahedra and the usual "
                             "lower-dimensional sections)");
  }
};

// ---------------------------------------------------------------------------------------------
// VTK legacy

// VTK_VOXEL corners are in lexicographic order; this maps them to hexahedron order.
constexpr int kVoxelToHex[8] = {0, 1, 3, 2, 4, 5, 7, 6};

const char* vtk_cell_name(long long type) {
  switch (type) {
    case 10:
      return "tetra";
    case 13:
      return "wedge";
    case 14:
      return "pyramid";
    case 15:
      return "pentagonal prism";
    case 16:
      return "hexagonal prism";
    case 42:
      return "polyhedron";
    default:
      return type >= 21 ? "higher-order or polyhedral cell" : "cell";
  }
}

class VtkReader : public Reader {
 public:
  VtkReader(std::string_view text, const std::string& name) : Reader(text, name, false) {}

  bool run(HexMeshFile& f) {
    if (!header()) return false;
    bool points = false, cells = false, types = false;
    Token kw;
    while (tok_.next(kw)) {
      if (iequals(kw.text, "POINTS")) {
        if (points) return fail(kw.line, "a second POINTS section");
        points = true;
        if (!read_points(f)) return false;
      } else if (iequals(kw.text, "CELLS")) {
        if (cells) return fail(kw.line, "a second CELLS section");
        cells = true;
        if (!read_cells()) return false;
      } else if (iequals(kw.text, "CELL_TYPES")) {
        if (types) return fail(kw.line, "a second CELL_TYPES section");
        types = true;
        if (!read_types(kw)) return false;
      } else if (iequals(kw.text, "METADATA")) {
        tok_.skip_to_blank_line();
      } else if (iequals(kw.text, "CELL_DATA") || iequals(kw.text, "POINT_DATA")) {
        break;  // attributes: not part of the mesh
      } else {
        return fail(kw.line, "unexpected VTK keyword " + quote(kw.text));
      }
    }
    if (!points) return fail(tok_.line(), "no POINTS section");
    if (!cells) return fail(tok_.line(), "no CELLS section");
    if (!types) return fail(tok_.line(), "no CELL_TYPES section");
    return build(f);
  }

 private:
  bool header() {
    Token t;
    if (!token(t, "'# vtk DataFile Version'")) return false;
    const std::string_view first = t.text;
    std::string line(first);
    line += tok_.rest_of_line();
    if (line.rfind("# vtk DataFile Version", 0) != 0 && line.rfind("#vtk DataFile Version", 0) != 0)
      return fail(t.line, "not a VTK legacy file (expected '# vtk DataFile Version x.y')");
    title_ = tok_.next_line();  // free text, possibly blank
    if (!token(t, "'ASCII'")) return false;
    if (iequals(t.text, "BINARY"))
      return fail(t.line, "binary VTK is not supported (write the file as ASCII)");
    if (!iequals(t.text, "ASCII")) return fail(t.line, "expected 'ASCII', found " + quote(t.text));
    if (!keyword("DATASET")) return false;
    if (!token(t, "the dataset type")) return false;
    if (!iequals(t.text, "UNSTRUCTURED_GRID")) {
      return fail(t.line,
                  "DATASET " + std::string(t.text) + ": only UNSTRUCTURED_GRID holds a hex mesh");
    }
    return true;
  }
  bool read_points(HexMeshFile& f) {
    long long n = 0;
    if (!count(n, "points", 3)) return false;
    Token dtype;
    if (!token(dtype, "the point data type")) return false;
    f.mesh.vertices.resize(static_cast<std::size_t>(n));
    for (auto& p : f.mesh.vertices)
      for (int k = 0; k < 3; ++k)
        if (!real(p[k], "point coordinate")) return false;
    return true;
  }

  // Classic layout "CELLS n size" + n records "k i1..ik", or the 5.1 layout "CELLS n_offsets
  // n_connectivity" + OFFSETS + CONNECTIVITY.
  bool read_cells() {
    long long a = 0, b = 0;
    Token at;
    if (!integer(a, "the number of cells", &at) || !integer(b, "the cell list size")) return false;
    if (a < 0 || b < 0) return fail(at.line, "negative cell counts");
    const long long room = static_cast<long long>(tok_.remaining()) + 1;
    if (b > room / 2 || a > room / 2)
      return fail(at.line, "CELLS " + std::to_string(a) + " " + std::to_string(b) +
                               " cannot fit in the " + std::to_string(tok_.remaining()) +
                               " bytes left");
    Token t;
    if (tok_.peek(t) && iequals(t.text, "OFFSETS")) return read_cells_51(a, b);
    cell_offsets_.reserve(static_cast<std::size_t>(a) + 1);
    cell_offsets_.push_back(0);
    cell_lines_.reserve(static_cast<std::size_t>(a));
    for (long long c = 0; c < a; ++c) {
      long long k = 0;
      Token kt;
      if (!integer(k, "the number of points of cell " + std::to_string(c), &kt)) return false;
      if (k < 0 || static_cast<long long>(connectivity_.size()) + k + c + 1 > b)
        return fail(kt.line, "cell " + std::to_string(c) + " with " + std::to_string(k) +
                                 " points overruns the announced CELLS size " + std::to_string(b));
      cell_lines_.push_back(kt.line);
      for (long long i = 0; i < k; ++i) {
        long long v = 0;
        if (!integer(v, "a point index of cell " + std::to_string(c))) return false;
        connectivity_.push_back(v);
      }
      cell_offsets_.push_back(static_cast<long long>(connectivity_.size()));
    }
    if (static_cast<long long>(connectivity_.size()) + a != b)
      return fail(at.line, "CELLS size " + std::to_string(b) + " does not match its " +
                               std::to_string(connectivity_.size() + a) + " entries");
    return true;
  }

  bool read_cells_51(long long n_offsets, long long n_conn) {
    Token t;
    if (!keyword("OFFSETS") || !token(t, "the offset data type")) return false;
    cell_offsets_.resize(static_cast<std::size_t>(n_offsets));
    for (long long i = 0; i < n_offsets; ++i) {
      if (!integer(cell_offsets_[i], "an offset", &t)) return false;
      if (cell_offsets_[i] < 0 || cell_offsets_[i] > n_conn ||
          (i > 0 && cell_offsets_[i] < cell_offsets_[i - 1]))
        return fail(t.line, "offsets must increase from 0 to " + std::to_string(n_conn));
      cell_lines_.push_back(t.line);
    }
    if (n_offsets == 0 || cell_offsets_[0] != 0 || cell_offsets_.back() != n_conn)
      return fail(t.line, "offsets must run from 0 to " + std::to_string(n_conn));
    cell_lines_.pop_back();
    if (!keyword("CONNECTIVITY") || !token(t, "the connectivity data type")) return false;
    connectivity_.resize(static_cast<std::size_t>(n_conn));
    std::vector<int> conn_lines(static_cast<std::size_t>(n_conn));
    for (long long i = 0; i < n_conn; ++i) {
      if (!integer(connectivity_[i], "a point index", &t)) return false;
      conn_lines[i] = t.line;
    }
    // A cell's line is where its connectivity starts (more useful than the offset's line).
    for (std::size_t c = 0; c + 1 < cell_offsets_.size(); ++c)
      if (cell_offsets_[c] < n_conn) cell_lines_[c] = conn_lines[cell_offsets_[c]];
    return true;
  }

  bool read_types(const Token& kw) {
    types_line_ = kw.line;
    long long n = 0;
    if (!count(n, "cell types", 1)) return false;
    types_.resize(static_cast<std::size_t>(n));
    type_lines_.resize(static_cast<std::size_t>(n));
    Token t;
    for (long long i = 0; i < n; ++i) {
      if (!integer(types_[i], "a cell type", &t)) return false;
      type_lines_[i] = t.line;
    }
    return true;
  }

  bool build(HexMeshFile& f) {
    const long long n_cells = static_cast<long long>(cell_offsets_.size()) - 1;
    if (static_cast<long long>(types_.size()) != n_cells) {
      return fail(types_line_, "CELL_TYPES lists " + std::to_string(types_.size()) + " types for " +
                                   std::to_string(n_cells) + " cells");
    }
    const long long nv = f.mesh.n_vertices();
    for (long long c = 0; c < n_cells; ++c) {
      const long long type = types_[c];
      const long long begin = cell_offsets_[c], k = cell_offsets_[c + 1] - begin;
      const int line = cell_lines_[c];
      if (type >= 1 && type <= 9) {  // vertex, line, triangle, polygon, pixel, quad: skipped
        ++f.ignored_elements;
        continue;
      }
      if (type != 12 && type != 11) {
        return fail(type_lines_[c],
                    "cell " + std::to_string(c) + " has VTK type " + std::to_string(type) + " (" +
                        vtk_cell_name(type) + "): only hexahedra (12) are accepted",
                    ErrorCode::InvalidInput);
      }
      if (k != 8)
        return fail(line, "hexahedron " + std::to_string(c) + " has " + std::to_string(k) +
                              " points, not 8");
      std::array<int, 8> h{};
      for (int i = 0; i < 8; ++i) {
        const long long v = connectivity_[begin + i];
        if (v < 0 || v >= nv)
          return fail(line, "cell " + std::to_string(c) + ": point " + std::to_string(v) +
                                " is out of range [0, " + std::to_string(nv) + ")");
        h[type == 11 ? kVoxelToHex[i] : i] = static_cast<int>(v);
      }
      if (!distinct_corners(h)) return fail(line, "cell " + std::to_string(c) + " repeats a point");
      f.mesh.hexes.push_back(h);
      f.hex_lines.push_back(line);
    }
    f.hex_refs.assign(f.mesh.hexes.size(), 0);
    return true;
  }

  std::string_view title_;
  std::vector<long long> cell_offsets_, connectivity_, types_;
  std::vector<int> cell_lines_, type_lines_;
  int types_line_ = 0;
};

// ---------------------------------------------------------------------------------------------
// OpenVolumeMesh ASCII

class OvmReader : public Reader {
 public:
  using Reader::Reader;

  bool run(HexMeshFile& f) {
    if (!keyword("OVM")) return false;
    Token t;
    if (!token(t, "'ASCII'")) return false;
    if (!iequals(t.text, "ASCII"))
      return fail(t.line, "expected 'OVM ASCII', found 'OVM " + std::string(t.text) +
                              "' (only the ASCII format is read)");
    long long n = 0;
    if (!keyword("Vertices") || !count(n, "vertices", 3)) return false;
    f.mesh.vertices.resize(static_cast<std::size_t>(n));
    for (auto& p : f.mesh.vertices)
      for (int k = 0; k < 3; ++k)
        if (!real(p[k], "vertex coordinate")) return false;
    if (!keyword("Edges") || !count(n, "edges", 2)) return false;
    edges_.resize(static_cast<std::size_t>(n));
    for (auto& e : edges_) {
      for (int k = 0; k < 2; ++k)
        if (!index(e[k], 0, f.mesh.n_vertices(), "edge vertex", &t)) return false;
      if (e[0] == e[1]) return fail(t.line, "edge repeats vertex " + std::to_string(e[0]));
    }
    if (!keyword("Faces") || !faces()) return false;
    if (!keyword("Polyhedra") || !count(n, "polyhedra", 7)) return false;
    f.mesh.hexes.reserve(static_cast<std::size_t>(n));
    for (long long c = 0; c < n; ++c) {
      std::array<int, 8> h{};
      int line = 0;
      if (!cell(c, h, line)) return false;
      f.mesh.hexes.push_back(h);
      f.hex_lines.push_back(line);
    }
    f.hex_refs.assign(f.mesh.hexes.size(), 0);
    return true;  // property blocks may follow; they are not part of the mesh
  }

 private:
  int source(int he) const { return edges_[he >> 1][he & 1]; }
  int target(int he) const { return edges_[he >> 1][(he & 1) ^ 1]; }

  bool faces() {
    long long n = 0;
    if (!count(n, "faces", 2)) return false;
    face_cycles_.resize(static_cast<std::size_t>(n));
    const long long n_he = 2 * static_cast<long long>(edges_.size());
    Token t;
    for (long long fi = 0; fi < n; ++fi) {
      long long k = 0;
      if (!integer(k, "the number of half-edges of face " + std::to_string(fi), &t)) return false;
      if (k < 3 || k > static_cast<long long>(tok_.remaining()))
        return fail(t.line,
                    "face " + std::to_string(fi) + " with " + std::to_string(k) + " half-edges");
      std::vector<int> he(static_cast<std::size_t>(k));
      for (auto& x : he)
        if (!index(x, 0, n_he, "half-edge", &t)) return false;
      for (long long i = 0; i < k; ++i) {
        if (target(he[i]) != source(he[(i + 1) % k]))
          return fail(t.line, "face " + std::to_string(fi) +
                                  ": its half-edges do not form a "
                                  "closed loop");
        face_cycles_[fi].push_back(source(he[i]));
      }
    }
    return true;
  }

  // Vertex cycle of half-face hf (2f as stored, 2f+1 reversed).
  std::vector<int> cycle(int hf) const {
    std::vector<int> c = face_cycles_[hf >> 1];
    if (hf & 1) std::reverse(c.begin(), c.end());
    return c;
  }

  bool cell(long long ci, std::array<int, 8>& h, int& line) {
    long long k = 0;
    Token t;
    if (!integer(k, "the number of half-faces of polyhedron " + std::to_string(ci), &t))
      return false;
    line = t.line;
    const std::string what = "polyhedron " + std::to_string(ci);
    if (k != 6)
      return fail(t.line, what + " has " + std::to_string(k) + " faces: not a hexahedron");
    std::array<std::vector<int>, 6> cyc;
    const long long n_hf = 2 * static_cast<long long>(face_cycles_.size());
    for (int i = 0; i < 6; ++i) {
      int hf = 0;
      if (!index(hf, 0, n_hf, "half-face", &t)) return false;
      cyc[i] = cycle(hf);
      if (cyc[i].size() != 4)
        return fail(line, what + ": face " + std::to_string(hf >> 1) + " is not a quadrilateral");
    }
    // A combinatorial hexahedron: 12 edges, each used once in each direction, 8 vertices.
    std::map<std::pair<int, int>, int> directed;
    for (const auto& c : cyc)
      for (int i = 0; i < 4; ++i) ++directed[{c[i], c[(i + 1) % 4]}];
    std::map<int, std::vector<int>> adj;
    for (const auto& [e, m] : directed) {
      const auto it = directed.find({e.second, e.first});
      if (m != 1 || it == directed.end() || it->second != 1)
        return fail(line, what + " is not a closed, consistently oriented hexahedron (edge " +
                              std::to_string(e.first) + "-" + std::to_string(e.second) + ")");
      adj[e.first].push_back(e.second);
    }
    if (directed.size() != 24 || adj.size() != 8)
      return fail(line, what + " is not a hexahedron (" + std::to_string(adj.size()) +
                            " vertices, " + std::to_string(directed.size() / 2) + " edges)");
    for (int i = 0; i < 4; ++i) h[i] = cyc[0][i];
    for (int i = 0; i < 4; ++i) {
      int up = -1, n_up = 0;
      for (int w : adj[h[i]])
        if (std::find(h.begin(), h.begin() + 4, w) == h.begin() + 4) up = w, ++n_up;
      if (n_up != 1) return fail(line, what + " is not a hexahedron (vertex valence)");
      h[4 + i] = up;
    }
    // The reconstruction must reproduce all six faces as oriented cycles.
    constexpr int kInward[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 3, 7, 4},
                                   {1, 5, 6, 2}, {0, 4, 5, 1}, {3, 2, 6, 7}};
    for (const auto& q : kInward)
      for (int i = 0; i < 4; ++i)
        if (!directed.count({h[q[i]], h[q[(i + 1) % 4]]}))
          return fail(line, what + " is not a hexahedron (faces do not close up as a cube)");
    if (!distinct_corners(h)) return fail(line, what + " repeats a vertex");
    return true;
  }

  std::vector<std::array<int, 2>> edges_;
  std::vector<std::vector<int>> face_cycles_;
};

}  // namespace

Result<HexMeshFile> parse_hex_mesh(std::string_view text, const std::string& name,
                                   HexFormat format) {
  HexMeshFile f;
  f.source = name;
  f.format = format;
  switch (format) {
    case HexFormat::Medit: {
      MeditReader r(text, name, true);
      if (!r.run(f)) return r.err_;
      break;
    }
    case HexFormat::Vtk: {
      VtkReader r(text, name);
      if (!r.run(f)) return r.err_;
      break;
    }
    case HexFormat::Ovm: {
      OvmReader r(text, name, true);
      if (!r.run(f)) return r.err_;
      break;
    }
  }
  return f;
}

Result<HexMeshFile> read_hex_mesh(const std::string& path) {
  auto fmt = hex_format_for(path);
  if (!fmt) return fmt.error();
  auto text = read_text_file(path);  // regular files only, the OS reason on failure
  if (!text) return text.error();
  return parse_hex_mesh(*text, path, *fmt);
}

}  // namespace hexquant
