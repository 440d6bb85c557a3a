// SPDX-License-Identifier: MIT
// Path constraints (eq. 13): validation against a mesh, exact residuals, and the text format
// documented in igm.h.
#include <charconv>
#include <limits>
#include <sstream>

#include "igm/igm.h"
#include "io/hexex.h"

namespace hexquant {
namespace {

constexpr const char* kMagic = "hexquant-path-constraints";

Error bad(int index, const std::string& what) {
  return make_error(ErrorCode::InvalidInput,
                    "path constraint " + std::to_string(index) + ": " + what, {index});
}

struct Token {
  std::string_view text;
  int line = 0;
};

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else {
      const std::size_t j = i;
      while (i < s.size() && s[i] != '\n' && s[i] != ' ' && s[i] != '\t' && s[i] != '\r' &&
             s[i] != '#')
        ++i;
      out.push_back({s.substr(j, i - j), line});
    }
  }
  return out;
}

class Reader {
 public:
  Reader(std::vector<Token> tokens, std::string name)
      : tokens_(std::move(tokens)), name_(std::move(name)) {}
  Error error(const std::string& what) const {
    const int line =
        pos_ < tokens_.size() ? tokens_[pos_].line : (tokens_.empty() ? 1 : tokens_.back().line);
    return make_error(ErrorCode::MalformedInput, name_ + ":" + std::to_string(line) + ": " + what);
  }
  bool at_end() const { return pos_ >= tokens_.size(); }
  std::size_t remaining() const { return at_end() ? 0 : tokens_.size() - pos_; }
  bool keyword(std::string_view k) {
    if (at_end() || tokens_[pos_].text != k) return false;
    ++pos_;
    return true;
  }
  bool integer(std::int64_t& out) {
    if (at_end()) return false;
    const std::string_view t = tokens_[pos_].text;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return false;
    ++pos_;
    return true;
  }
  bool index(int& out) {
    std::int64_t v = 0;
    if (!integer(v) || v < 0 || v > std::numeric_limits<int>::max()) return false;
    out = static_cast<int>(v);
    return true;
  }
  bool real(double& out) {
    if (at_end() || parse_double(tokens_[pos_].text, out) != ParseStatus::Ok) return false;
    ++pos_;
    return true;
  }
  // An integer offset or "*" (unconstrained).
  bool offset(std::int64_t& out, bool& constrained) {
    if (!at_end() && tokens_[pos_].text == "*") {
      ++pos_;
      out = 0;
      constrained = false;
      return true;
    }
    constrained = true;
    return integer(out);
  }

 private:
  std::vector<Token> tokens_;
  std::string name_;
  std::size_t pos_ = 0;
};

}  // namespace

Result<bool> validate_path_constraints(const ParamMesh& pm, const PathConstraintSet& pcs) {
  const TetMesh& m = pm.mesh;
  auto tet_ok = [&](int t) { return t >= 0 && t < m.n_tets(); };
  auto in_tet = [&](int v, int t) {
    return v >= 0 && v < m.n_vertices() && m.local_vertex(t, v) >= 0;
  };
  if (!tet_ok(pcs.root_tet) || !in_tet(pcs.root_vertex, pcs.root_tet)) {
    return make_error(ErrorCode::InvalidInput,
                      "path constraints: the root vertex " + std::to_string(pcs.root_vertex) +
                          " is not a vertex of root tet " + std::to_string(pcs.root_tet));
  }
  for (std::size_t i = 0; i < pcs.constraints.size(); ++i) {
    const PathConstraint& c = pcs.constraints[i];
    const int id = static_cast<int>(i);
    if (!tet_ok(c.tet_from) || !tet_ok(c.tet_to)) return bad(id, "tet index out of range");
    if (!in_tet(c.vertex_from, c.tet_from))
      return bad(id, "vertex " + std::to_string(c.vertex_from) + " is not in tet " +
                         std::to_string(c.tet_from));
    if (!in_tet(c.vertex_to, c.tet_to))
      return bad(id, "vertex " + std::to_string(c.vertex_to) + " is not in tet " +
                         std::to_string(c.tet_to));
    int t = c.tet_from;
    for (int h : c.halffaces) {
      if (h < 0 || h >= m.n_halffaces())
        return bad(id, "half-face " + std::to_string(h) + " out of range");
      if (m.halfface_tet(h) != t)
        return bad(id, "half-face " + std::to_string(h) + " is not a half-face of tet " +
                           std::to_string(t) + " (the tet the path has reached)");
      t = m.halfface_tet(h ^ 1);
      if (t < 0) return bad(id, "half-face " + std::to_string(h) + " is on the boundary");
    }
    if (t != c.tet_to)
      return bad(id, "the path ends in tet " + std::to_string(t) + ", not in tet_to " +
                         std::to_string(c.tet_to));
  }
  return true;
}

std::vector<Vec3Q> path_constraint_residuals(const ParamMesh& pm, const ParamAnalysis& pa,
                                             const PathConstraintSet& pcs) {
  std::vector<Vec3Q> out;
  out.reserve(pcs.constraints.size());
  for (const PathConstraint& c : pcs.constraints) {
    Transition tau = Transition::identity();
    for (int h : c.halffaces) tau = tau.then(pa.transition(h));
    Vec3Q r = pm.param_of(c.tet_to, c.vertex_to) -
              tau.apply(pm.param_of(c.tet_from, c.vertex_from)) - Vec3Q::from(c.offset);
    for (int k = 0; k < 3; ++k)
      if (!c.constrained[k]) r[k] = 0;
    out.push_back(std::move(r));
  }
  return out;
}

double realized_scale(const ParamMesh& pm, const ParamAnalysis& pa, const PathConstraintSet& pcs) {
  double offset_r = 0, r_r = 0;
  for (const PathConstraint& c : pcs.constraints) {
    Transition tau = Transition::identity();
    for (int h : c.halffaces) tau = tau.then(pa.transition(h));
    const Vec3Q r =
        pm.param_of(c.tet_to, c.vertex_to) - tau.apply(pm.param_of(c.tet_from, c.vertex_from));
    for (int k = 0; k < 3; ++k) {
      if (!c.constrained[k]) continue;
      const double rk = r[k].get_d();
      offset_r += static_cast<double>(c.offset[k]) * rk;
      r_r += rk * rk;
    }
  }
  return r_r > 0 && offset_r > 0 ? offset_r / r_r : 0;
}

Result<PathConstraintSet> parse_path_constraints(std::string_view text, const std::string& name) {
  Reader in(tokenize(text), name);
  PathConstraintSet pcs;
  std::int64_t version = 0;
  if (!in.keyword(kMagic))
    return in.error(std::string("expected '") + kMagic + "' (not a path-constraint file)");
  if (!in.integer(version) || version != 1)
    return in.error("unsupported format version (expected 1)");
  if (!in.keyword("hexes") || !in.integer(pcs.hexes)) return in.error("expected 'hexes <integer>'");
  // s = 0 is the coarsest quantization (the paper's headline setting).
  if (!in.keyword("scale") || !in.real(pcs.scale) || !(pcs.scale >= 0))
    return in.error("expected 'scale <non-negative number>'");
  if (!in.keyword("root") || !in.index(pcs.root_vertex) || !in.index(pcs.root_tet))
    return in.error("expected 'root <vertex> <tet>'");
  int k = 0;
  if (!in.keyword("constraints") || !in.index(k)) return in.error("expected 'constraints <count>'");
  // A constraint takes at least 8 tokens: never allocate more than the file can hold.
  if (static_cast<std::size_t>(k) > in.remaining() / 8)
    return in.error("declares " + std::to_string(k) + " constraints, more than the file holds");
  pcs.constraints.resize(k);
  for (PathConstraint& c : pcs.constraints) {
    if (!in.index(c.vertex_from) || !in.index(c.tet_from) || !in.index(c.vertex_to) ||
        !in.index(c.tet_to))
      return in.error("expected '<vertex_from> <tet_from> <vertex_to> <tet_to>'");
    for (int a = 0; a < 3; ++a) {
      std::int64_t o = 0;
      bool constrained = true;
      if (!in.offset(o, constrained)) return in.error("expected an integer offset or '*'");
      c.offset[a] = o;
      c.constrained[static_cast<std::size_t>(a)] = constrained;
    }
    int m = 0;
    if (!in.index(m)) return in.error("expected the number of crossed half-faces");
    if (static_cast<std::size_t>(m) > in.remaining())
      return in.error("declares " + std::to_string(m) + " half-faces, more than the file holds");
    c.halffaces.resize(m);
    for (int& h : c.halffaces)
      if (!in.index(h)) return in.error("expected a half-face index");
  }
  if (!in.at_end()) return in.error("unexpected trailing content");
  return pcs;
}

Result<PathConstraintSet> read_path_constraints(const std::string& path) {
  auto text = read_text_file(path);  // regular files only, OS reason on failure
  if (!text) return text.error();
  return parse_path_constraints(*text, path);
}

std::string format_path_constraints(const PathConstraintSet& pcs) {
  std::ostringstream o;
  o.precision(17);
  o << "# Path constraints of a quantization (hexquant, paper eq. 13):\n"
       "#   u(tet_to, vertex_to) - tau(u(tet_from, vertex_from)) = offset (chart of tet_to),\n"
       "#   tau = composed transitions of the crossed half-faces; '*' = component not imposed.\n"
    << kMagic << " 1\n"
    << "hexes " << pcs.hexes << "\n"
    << "scale " << pcs.scale << "\n"
    << "root " << pcs.root_vertex << " " << pcs.root_tet << "\n"
    << "constraints " << pcs.constraints.size() << "\n"
    << "# vertex_from tet_from vertex_to tet_to  ox oy oz  m  half-faces...\n";
  for (const PathConstraint& c : pcs.constraints) {
    o << c.vertex_from << " " << c.tet_from << " " << c.vertex_to << " " << c.tet_to << " ";
    for (int a = 0; a < 3; ++a) {
      o << " ";
      if (c.constrained[static_cast<std::size_t>(a)])
        o << c.offset[a];
      else
        o << "*";
    }
    o << "  " << c.halffaces.size();
    for (int h : c.halffaces) o << " " << h;
    o << "\n";
  }
  return o.str();
}

Result<bool> write_path_constraints(const std::string& path, const PathConstraintSet& pcs) {
  return write_file_atomic(path, format_path_constraints(pcs));
}

}  // namespace hexquant
