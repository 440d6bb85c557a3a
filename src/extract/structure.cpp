// SPDX-License-Identifier: MIT
// Structural validity of a hex mesh and its comparison with the integer-grid map it came from.
#include <algorithm>
#include <cmath>
#include <span>

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "core/predicates.h"
#include "extract/distance.h"
#include "extract/extract.h"

namespace hexquant {
namespace {

using extract_detail::TriangleTree;

// Quad faces of a hex in HexMesh (VTK) order, oriented with outward normals.
constexpr int kHexQuad[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
constexpr int kHexEdge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                 {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

using Quad = std::array<int, 4>;

std::string quad_string(const Quad& q) {
  return std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
         std::to_string(q[3]);
}

// True if b is a cyclic rotation of the reverse of a.
bool opposite_cycles(const Quad& a, const Quad& b) {
  for (int r = 0; r < 4; ++r) {
    bool same = true;
    for (int i = 0; i < 4 && same; ++i) same = a[i] == b[(r - i + 8) % 4];
    if (same) return true;
  }
  return false;
}

std::string valence_string(const std::map<std::pair<bool, int>, std::int64_t>& m) {
  std::string s;
  for (const auto& [k, n] : m) {
    s += (s.empty() ? "" : ", ") + std::to_string(n) + " x " + (k.first ? "boundary" : "interior") +
         " valence " + std::to_string(k.second);
  }
  return s.empty() ? "none" : s;
}

}  // namespace

const StructureCheck* HexMeshReport::find(const std::string& name) const {
  for (const auto& c : checks)
    if (c.name == name) return &c;
  return nullptr;
}

MapReference map_reference(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& m = pm.mesh;
  MapReference ref;
  ref.parametric_volume = parametric_volume(pm);
  for (int t = 0; t < m.n_tets(); ++t) {
    const Tet& v = m.tet(t);
    ref.tet_volume += det3(m.position(v[1]) - m.position(v[0]), m.position(v[2]) - m.position(v[0]),
                           m.position(v[3]) - m.position(v[0])) /
                      6.0;
  }
  // Edges whose valence or direction is unknown (quarter turns undecided, unaligned).
  std::vector<char> unknown(m.n_edges(), 0);
  for (int e : pa.undecided_edges) unknown[e] = 1;
  for (int e : pa.singular_edges) {
    const EdgeInfo& info = pa.edges[e];
    if (info.quarter_turns <= 0 || info.axis < 0) {
      unknown[e] = 1;
      continue;
    }
    const int t = m.edge_tets(e)[0];
    Rational len = pm.param_of(t, m.edge_vertices(e)[1])[info.axis] -
                   pm.param_of(t, m.edge_vertices(e)[0])[info.axis];
    if (sgn(len) < 0) len = -len;
    ref.singular_length[{info.boundary, info.quarter_turns}] += len;
  }
  ref.undecided_edges = static_cast<int>(std::count(unknown.begin(), unknown.end(), 1));
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!m.is_boundary_face(f)) continue;
    const auto v = m.halfface_vertices(2 * f);
    ref.boundary_triangles.push_back({m.position(v[0]), m.position(v[1]), m.position(v[2])});
  }
  return ref;
}

namespace {

/// Hexes around every vertex (CSR): entries hex * 8 + corner.
struct VertexStar {
  std::vector<std::int64_t> offset;
  std::vector<std::int64_t> entry;
  VertexStar(const HexMesh& hm) : offset(hm.n_vertices() + 1, 0) {
    for (const auto& h : hm.hexes)
      for (int v : h) ++offset[v + 1];
    for (int v = 0; v < hm.n_vertices(); ++v) offset[v + 1] += offset[v];
    entry.resize(offset.back());
    std::vector<std::int64_t> at(offset.begin(), offset.end() - 1);
    for (int h = 0; h < hm.n_hexes(); ++h)
      for (int c = 0; c < 8; ++c)
        entry[at[hm.hexes[h][c]]++] = 8 * static_cast<std::int64_t>(h) + c;
  }
};

/// Per corner of a hex: the quads (kHexQuad rows) and the neighbours (kHexEdge) it is part of.
struct CornerTables {
  int quads[8][3], nbrs[8][3];
  CornerTables() {
    for (int c = 0; c < 8; ++c) {
      int nq = 0, ne = 0;
      for (int f = 0; f < 6; ++f)
        for (int i = 0; i < 4; ++i)
          if (kHexQuad[f][i] == c) quads[c][nq++] = f;
      for (const auto& e : kHexEdge) {
        if (e[0] == c) nbrs[c][ne++] = e[1];
        if (e[1] == c) nbrs[c][ne++] = e[0];
      }
    }
  }
};
const CornerTables kCorner;

/// Results of one range of vertices (merged in vertex order, so the report is deterministic).
struct VertexRange {
  std::int64_t duplicates = 0, over = 0, misoriented = 0, interior = 0;
  std::vector<Quad> boundary;  // outward cycles, by sorted key (as the sort of the old check)
  std::string detail;          // the first offending quad of the range
};

/// Quads and duplicate hexes whose smallest vertex is v.
struct QuadRec {
  Quad key, cycle;
  int hex;
};
struct QuadScratch {
  std::vector<QuadRec> recs;
  std::vector<std::array<int, 8>> owned;
};

void quads_at(const HexMesh& hm, const VertexStar& star, int v, VertexRange& out,
              QuadScratch& scratch) {
  using Rec = QuadRec;
  std::vector<Rec>& recs = scratch.recs;
  std::vector<std::array<int, 8>>& owned = scratch.owned;
  recs.clear();
  owned.clear();
  for (std::int64_t k = star.offset[v]; k < star.offset[v + 1]; ++k) {
    const int h = static_cast<int>(star.entry[k] / 8), c = static_cast<int>(star.entry[k] % 8);
    const auto& hex = hm.hexes[h];
    if (*std::min_element(hex.begin(), hex.end()) == v &&
        c == static_cast<int>(std::min_element(hex.begin(), hex.end()) - hex.begin())) {
      std::array<int, 8> s = hex;
      std::sort(s.begin(), s.end());
      owned.push_back(s);
    }
    for (int f : kCorner.quads[c]) {
      Rec r;
      for (int i = 0; i < 4; ++i) r.cycle[i] = hex[kHexQuad[f][i]];
      r.key = r.cycle;
      std::sort(r.key.begin(), r.key.end());
      if (r.key[0] != v) continue;
      r.hex = h;
      recs.push_back(r);
    }
  }
  std::sort(owned.begin(), owned.end());
  for (std::size_t i = 1; i < owned.size(); ++i) out.duplicates += owned[i] == owned[i - 1];
  std::sort(recs.begin(), recs.end(), [](const Rec& a, const Rec& b) {
    return a.key != b.key ? a.key < b.key : a.hex < b.hex;
  });
  for (std::size_t i = 0; i < recs.size();) {
    std::size_t j = i;
    while (j < recs.size() && recs[j].key == recs[i].key) ++j;
    const std::size_t n = j - i;
    if (n == 1) {
      out.boundary.push_back(recs[i].cycle);
    } else if (n == 2) {
      ++out.interior;
      if (!opposite_cycles(recs[i].cycle, recs[i + 1].cycle) && out.misoriented++ == 0 &&
          out.detail.empty())
        out.detail = "quad " + quad_string(recs[i].cycle) + " of hexes " +
                     std::to_string(recs[i].hex) + " and " + std::to_string(recs[i + 1].hex) +
                     " is not oppositely oriented";
    } else if (out.over++ == 0 && out.detail.empty()) {
      out.detail =
          "quad " + quad_string(recs[i].cycle) + " is shared by " + std::to_string(n) + " hexes";
    }
    i = j;
  }
}

/// Items grouped by a vertex (CSR), built sequentially in item order.
template <class T>
struct Buckets {
  std::vector<std::int64_t> offset;
  std::vector<T> item;
  template <class Emit>
  Buckets(int nv, std::size_t n, Emit&& emit) : offset(nv + 1, 0) {
    for (std::size_t i = 0; i < n; ++i) emit(i, [&](int v, const T&) { ++offset[v + 1]; });
    for (int v = 0; v < nv; ++v) offset[v + 1] += offset[v];
    item.resize(offset.back());
    std::vector<std::int64_t> at(offset.begin(), offset.end() - 1);
    for (std::size_t i = 0; i < n; ++i) emit(i, [&](int v, const T& t) { item[at[v]++] = t; });
  }
  std::span<const T> at(int v) const {
    return {item.data() + offset[v], item.data() + offset[v + 1]};
  }
};

template <class Body>
void for_vertex_ranges(int nv, std::vector<VertexRange>& ranges, Body&& body) {
  constexpr int kRange = 4096;
  ranges.assign((nv + kRange - 1) / kRange, VertexRange{});
  tbb::parallel_for(0, static_cast<int>(ranges.size()), [&](int r) {
    const int v1 = std::min(nv, (r + 1) * kRange);
    QuadScratch scratch;
    for (int v = r * kRange; v < v1; ++v) body(v, ranges[r], scratch);
  });
}

}  // namespace

HexMeshReport check_hex_mesh(const HexMesh& hm, const MapReference& ref,
                             const CheckOptions& options) {
  Stopwatch clock;
  HexMeshReport rep;
  rep.quality = hex_quality(hm);
  const int nh = hm.n_hexes(), nv = hm.n_vertices();

  // 1. Cells: valid, distinct corner indices.
  {
    StructureCheck c{"hex_cells", true, ""};
    int bad = 0;
    for (int h = 0; h < nh; ++h) {
      std::array<int, 8> s = hm.hexes[h];
      bool in_range = true;
      for (int v : s) in_range = in_range && v >= 0 && v < nv;
      std::sort(s.begin(), s.end());
      if (!in_range || std::adjacent_find(s.begin(), s.end()) != s.end()) {
        if (bad++ == 0) c.detail = "hex " + std::to_string(h) + " has repeated or invalid corners";
      }
    }
    if (bad > 0) {
      c.pass = false;
      rep.checks.push_back(c);
      // The remaining checks index corners; they are meaningless on invalid cells.
      for (const char* name : {"quad_faces", "closed_boundary", "hex_count", "singular_structure"})
        rep.checks.push_back({name, false, "not checked: invalid hex cells"});
      rep.valid_mesh = false;
      rep.seconds = clock.seconds();
      return rep;
    }
    rep.checks.push_back(c);
  }

  // Per vertex: the hexes around it; quads and duplicate hexes grouped by their smallest vertex
  // (linear, parallel over vertices, merged in vertex order).
  const VertexStar star(hm);
  std::vector<VertexRange> ranges;
  for_vertex_ranges(nv, ranges, [&](int v, VertexRange& out, QuadScratch& scratch) {
    quads_at(hm, star, v, out, scratch);
  });
  std::int64_t duplicates = 0, over = 0, misoriented = 0;
  std::vector<Quad> boundary;  // outward cycles
  std::string quad_detail;
  for (auto& r : ranges) {
    duplicates += r.duplicates;
    if (quad_detail.empty()) quad_detail = r.detail;
    over += r.over;
    misoriented += r.misoriented;
    rep.interior_quads += static_cast<int>(r.interior);
    boundary.insert(boundary.end(), r.boundary.begin(), r.boundary.end());
    r = VertexRange{};
  }
  rep.boundary_quads = static_cast<int>(boundary.size());
  {
    StructureCheck& c = rep.checks.front();
    int unused = 0;
    for (int v = 0; v < nv; ++v) unused += star.offset[v + 1] == star.offset[v];
    c.pass = duplicates == 0 && nh > 0;
    c.detail = nh == 0 ? "no hexes" : std::to_string(nh) + " hexes with 8 distinct corners";
    if (duplicates > 0) c.detail += "; " + std::to_string(duplicates) + " duplicate hexes";
    if (unused > 0) c.detail += "; " + std::to_string(unused) + " vertices used by no hex";
  }

  // 2. Quads: each shared by at most two hexes, with opposite orientations.
  {
    StructureCheck c{"quad_faces", over == 0 && misoriented == 0, ""};
    if (c.pass) {
      c.detail = std::to_string(rep.interior_quads) + " interior quads with 2 hexes, " +
                 std::to_string(rep.boundary_quads) + " boundary quads";
    } else {
      c.detail = quad_detail + " (" + std::to_string(over) + " quads with more than 2 hexes, " +
                 std::to_string(misoriented) + " misoriented)";
    }
    rep.checks.push_back(c);
  }

  // 3. Boundary: a closed, oriented 2-manifold (every boundary edge once in each direction, and
  // the quads around every boundary vertex form one fan). Boundary edges grouped by their
  // smaller vertex: (other vertex, +1 if directed away from the smaller one, else -1).
  const Buckets<std::pair<int, int>> bedges(nv, 4 * boundary.size(), [&](std::size_t i, auto put) {
    const Quad& q = boundary[i / 4];
    const int a = q[i % 4], b = q[(i % 4 + 1) % 4];
    put(std::min(a, b), std::make_pair(std::max(a, b), a < b ? 1 : -1));
  });
  {
    StructureCheck c{"closed_boundary", true, ""};
    std::int64_t bad_edges = 0, directed_keys = 0;
    for (int v = 0; v < nv; ++v) {
      auto e = bedges.at(v);
      std::vector<std::pair<int, int>> s(e.begin(), e.end());
      std::sort(s.begin(), s.end());
      for (std::size_t i = 0; i < s.size();) {
        std::size_t j = i;
        int ab = 0, ba = 0;
        for (; j < s.size() && s[j].first == s[i].first; ++j) (s[j].second > 0 ? ab : ba)++;
        directed_keys += (ab > 0) + (ba > 0);
        const bool ok = ab == 1 && ba == 1;
        const int bad = ok ? 0 : (ab > 0) + (ba > 0);
        if (bad > 0 && bad_edges == 0)
          c.detail = "boundary edge " + std::to_string(v) + "-" + std::to_string(s[i].first) +
                     " is not shared by exactly two consistently oriented boundary quads";
        bad_edges += bad;
        i = j;
      }
    }
    // Fans: at vertex v a quad (.., p, v, n, ..) links n -> p; one cycle per vertex.
    std::int64_t bad_vertices = 0, boundary_vertices = 0;
    if (bad_edges == 0) {
      const Buckets<std::pair<int, int>> fan(nv, 4 * boundary.size(), [&](std::size_t i, auto put) {
        const Quad& q = boundary[i / 4];
        const int k = static_cast<int>(i % 4);
        put(q[k], std::make_pair(q[(k + 1) % 4], q[(k + 3) % 4]));
      });
      std::vector<std::int64_t> first_bad(ranges.size(), -1);
      std::vector<std::int64_t> count_bad(ranges.size(), 0), count_bv(ranges.size(), 0);
      constexpr int kRange = 4096;
      tbb::parallel_for(0, static_cast<int>(ranges.size()), [&](int r) {
        std::vector<std::pair<int, int>> f;
        for (int v = r * kRange; v < std::min(nv, (r + 1) * kRange); ++v) {
          const auto in = fan.at(v);
          if (in.empty()) continue;
          ++count_bv[r];
          f.assign(in.begin(), in.end());
          std::sort(f.begin(), f.end());
          int steps = 0, cur = f[0].first;
          do {
            const auto it = std::lower_bound(f.begin(), f.end(), std::make_pair(cur, INT32_MIN));
            if (it == f.end() || it->first != cur) break;
            cur = it->second;
            ++steps;
          } while (cur != f[0].first && steps <= static_cast<int>(f.size()));
          if (cur != f[0].first || steps != static_cast<int>(f.size())) {
            if (count_bad[r]++ == 0) first_bad[r] = v;
          }
        }
      });
      for (std::size_t r = 0; r < ranges.size(); ++r) {
        boundary_vertices += count_bv[r];
        if (bad_vertices == 0 && count_bad[r] > 0) {
          const int v = static_cast<int>(first_bad[r]);
          c.detail = "boundary vertex " + std::to_string(v) + " is non-manifold (" +
                     std::to_string(fan.at(v).size()) + " quads, not one fan)";
        }
        bad_vertices += count_bad[r];
      }
    }
    c.pass = bad_edges == 0 && bad_vertices == 0 && !boundary.empty();
    const std::int64_t n_edges = directed_keys / 2;
    const std::int64_t euler =
        boundary_vertices - n_edges + static_cast<std::int64_t>(boundary.size());
    if (c.pass) {
      c.detail =
          std::to_string(boundary.size()) + " quads, Euler characteristic " + std::to_string(euler);
    } else if (boundary.empty()) {
      c.detail = "no boundary quads";
    } else {
      c.detail += " (" + std::to_string(bad_edges) + " bad edges, " + std::to_string(bad_vertices) +
                  " non-manifold vertices)";
    }
    rep.checks.push_back(c);
  }

  // 4. Hex count = parametric volume of the map (exact).
  {
    StructureCheck c{"hex_count", Rational(nh) == ref.parametric_volume, ""};
    c.detail = std::to_string(nh) + " hexes, parametric volume " + to_string(ref.parametric_volume);
    rep.checks.push_back(c);
  }

  // 5. Singular edges (interior != 4 hexes, boundary != 2) per valence vs the map's singular
  // edges' total length in grid units. Hex edges grouped by their smaller vertex.
  {
    struct EdgeRange {
      std::int64_t edges = 0;
      std::map<std::pair<bool, int>, std::int64_t> singular;
    };
    std::vector<EdgeRange> er(ranges.size());
    constexpr int kRange = 4096;
    tbb::parallel_for(0, static_cast<int>(ranges.size()), [&](int r) {
      std::vector<int> other;
      for (int v = r * kRange; v < std::min(nv, (r + 1) * kRange); ++v) {
        other.clear();
        for (std::int64_t k = star.offset[v]; k < star.offset[v + 1]; ++k) {
          const auto& hex = hm.hexes[star.entry[k] / 8];
          for (int w : kCorner.nbrs[star.entry[k] % 8])
            if (hex[w] > v) other.push_back(hex[w]);
        }
        std::sort(other.begin(), other.end());
        const auto be = bedges.at(v);
        for (std::size_t i = 0; i < other.size();) {
          std::size_t j = i;
          while (j < other.size() && other[j] == other[i]) ++j;
          const int n = static_cast<int>(j - i);
          bool b = false;
          for (const auto& x : be) b = b || x.first == other[i];
          ++er[r].edges;
          if (n != (b ? 2 : 4)) ++er[r].singular[{b, n}];
          i = j;
        }
      }
    });
    for (const auto& e : er) {
      rep.edges += static_cast<int>(e.edges);
      for (const auto& [k, n] : e.singular) rep.singular_edges[k] += n;
    }
    StructureCheck c{"singular_structure", true, ""};
    std::map<std::pair<bool, int>, std::int64_t> expected;
    bool integral = true;
    std::string ref_text;
    for (const auto& [k, len] : ref.singular_length) {
      if (len == 0) continue;
      ref_text += (ref_text.empty() ? "" : ", ") + to_string(len) + " x " +
                  (k.first ? "boundary" : "interior") + " valence " + std::to_string(k.second);
      if (len.get_den() != 1 || !len.get_num().fits_slong_p()) {
        integral = false;
      } else {
        expected[k] = len.get_num().get_si();
      }
    }
    // Edges the analysis could not classify (around degenerate or inverted tets) are left out of
    // the reference; if one of them were singular, the hex mesh would show more singular edges
    // than the reference, so equality still certifies the structure.
    c.pass = integral && expected == rep.singular_edges;
    c.detail = "hex mesh: " + valence_string(rep.singular_edges);
    if (!c.pass) {
      c.detail += "; map: " + (ref_text.empty() ? std::string("none") : ref_text);
      if (!integral) c.detail += " (a singular length is not an integer)";
    }
    if (ref.undecided_edges > 0)
      c.detail += " (" + std::to_string(ref.undecided_edges) + " map edges undecided)";
    rep.checks.push_back(c);
  }

  rep.valid_mesh = true;
  for (const auto& c : rep.checks) rep.valid_mesh = rep.valid_mesh && c.pass;

  // Measurements: volume (summed in a fixed order) and one-sided Hausdorff distance.
  rep.hex_volume = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<int>(0, nh, 8192), 0.0,
      [&](const tbb::blocked_range<int>& r, double acc) {
        for (int h = r.begin(); h < r.end(); ++h) acc += hex_volume(hex_corners(hm, h));
        return acc;
      },
      std::plus<double>());
  rep.tet_volume = ref.tet_volume;
  if (options.hausdorff && !ref.boundary_triangles.empty()) {
    Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& t : ref.boundary_triangles)
      for (const Vec3d& p : t)
        for (int j = 0; j < 3; ++j) {
          lo[j] = std::min(lo[j], p[j]);
          hi[j] = std::max(hi[j], p[j]);
        }
    const TriangleTree tree(ref.boundary_triangles);
    const int n = std::max(2, options.hausdorff_samples);
    rep.hausdorff = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, boundary.size(), 256), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double best) {
          for (std::size_t k = r.begin(); k < r.end(); ++k) {
            const Quad& q = boundary[k];
            for (int i = 0; i < n; ++i) {
              for (int j = 0; j < n; ++j) {
                const double s = static_cast<double>(i) / (n - 1),
                             t = static_cast<double>(j) / (n - 1);
                const Vec3d p = ((1 - s) * (1 - t)) * hm.vertices[q[0]] +
                                (s * (1 - t)) * hm.vertices[q[1]] + (s * t) * hm.vertices[q[2]] +
                                ((1 - s) * t) * hm.vertices[q[3]];
                best = std::max(best, tree.distance(p));
              }
            }
          }
          return best;
        },
        [](double a, double b) { return std::max(a, b); });
    const double diag = norm(hi - lo);
    rep.hausdorff_relative = diag > 0 ? rep.hausdorff / diag : 0;
  }
  rep.seconds = clock.seconds();
  return rep;
}

}  // namespace hexquant
