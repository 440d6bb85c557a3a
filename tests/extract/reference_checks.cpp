// SPDX-License-Identifier: MIT
// The sorting-based structural checks that check_hex_mesh() replaced (kept verbatim as an
// independent reference: every quad, edge and hex sorted globally, O(n log n)).
#include "extract/reference_checks.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/predicates.h"
#include "extract/distance.h"
#include "extract/extract.h"

namespace hexquant::test {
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

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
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

HexMeshReport reference_check_hex_mesh(const HexMesh& hm, const MapReference& ref,
                                       const CheckOptions& options) {
  Stopwatch clock;
  HexMeshReport rep;
  rep.quality = hex_quality(hm);
  const int nh = hm.n_hexes(), nv = hm.n_vertices();

  // 1. Cells: valid, distinct corner indices; no two hexes on the same 8 vertices.
  {
    StructureCheck c{"hex_cells", true, ""};
    int bad = 0, duplicates = 0;
    std::vector<std::array<int, 8>> sorted;
    sorted.reserve(nh);
    std::vector<char> used(nv, 0);
    for (int h = 0; h < nh; ++h) {
      std::array<int, 8> s = hm.hexes[h];
      bool in_range = true;
      for (int v : s) in_range = in_range && v >= 0 && v < nv;
      std::sort(s.begin(), s.end());
      if (!in_range || std::adjacent_find(s.begin(), s.end()) != s.end()) {
        if (bad++ == 0) c.detail = "hex " + std::to_string(h) + " has repeated or invalid corners";
        continue;
      }
      for (int v : s) used[v] = 1;
      sorted.push_back(s);
    }
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < sorted.size(); ++i) duplicates += sorted[i] == sorted[i - 1];
    const int unused = static_cast<int>(std::count(used.begin(), used.end(), 0));
    c.pass = bad == 0 && duplicates == 0 && nh > 0;
    if (c.detail.empty())
      c.detail = nh == 0 ? "no hexes" : std::to_string(nh) + " hexes with 8 distinct corners";
    if (duplicates > 0) c.detail += "; " + std::to_string(duplicates) + " duplicate hexes";
    if (unused > 0) c.detail += "; " + std::to_string(unused) + " vertices used by no hex";
    rep.checks.push_back(c);
    if (bad > 0) {
      // The remaining checks index corners; they are meaningless on invalid cells.
      for (const char* name : {"quad_faces", "closed_boundary", "hex_count", "singular_structure"})
        rep.checks.push_back({name, false, "not checked: invalid hex cells"});
      rep.valid_mesh = false;
      rep.seconds = clock.seconds();
      return rep;
    }
  }

  // 2. Quads: each shared by at most two hexes, with opposite orientations.
  struct QuadRec {
    Quad key, cycle;
    int hex;
  };
  std::vector<QuadRec> quads;
  quads.reserve(6 * static_cast<std::size_t>(nh));
  for (int h = 0; h < nh; ++h) {
    for (const auto& f : kHexQuad) {
      QuadRec r;
      for (int i = 0; i < 4; ++i) r.cycle[i] = hm.hexes[h][f[i]];
      r.key = r.cycle;
      std::sort(r.key.begin(), r.key.end());
      r.hex = h;
      quads.push_back(r);
    }
  }
  std::sort(quads.begin(), quads.end(), [](const QuadRec& a, const QuadRec& b) {
    return a.key != b.key ? a.key < b.key : a.hex < b.hex;
  });
  std::vector<Quad> boundary;  // outward cycles
  {
    StructureCheck c{"quad_faces", true, ""};
    int over = 0, misoriented = 0;
    for (std::size_t i = 0; i < quads.size();) {
      std::size_t j = i;
      while (j < quads.size() && quads[j].key == quads[i].key) ++j;
      const std::size_t n = j - i;
      if (n == 1) {
        ++rep.boundary_quads;
        boundary.push_back(quads[i].cycle);
      } else if (n == 2) {
        ++rep.interior_quads;
        if (!opposite_cycles(quads[i].cycle, quads[i + 1].cycle) && misoriented++ == 0 &&
            c.detail.empty())
          c.detail = "quad " + quad_string(quads[i].cycle) + " of hexes " +
                     std::to_string(quads[i].hex) + " and " + std::to_string(quads[i + 1].hex) +
                     " is not oppositely oriented";
      } else if (over++ == 0 && c.detail.empty()) {
        c.detail =
            "quad " + quad_string(quads[i].cycle) + " is shared by " + std::to_string(n) + " hexes";
      }
      i = j;
    }
    c.pass = over == 0 && misoriented == 0;
    if (c.pass) {
      c.detail = std::to_string(rep.interior_quads) + " interior quads with 2 hexes, " +
                 std::to_string(rep.boundary_quads) + " boundary quads";
    } else {
      c.detail += " (" + std::to_string(over) + " quads with more than 2 hexes, " +
                  std::to_string(misoriented) + " misoriented)";
    }
    rep.checks.push_back(c);
  }

  // 3. Boundary: a closed, oriented 2-manifold (every boundary edge once in each direction, and
  // the quads around every boundary vertex form one fan).
  {
    StructureCheck c{"closed_boundary", true, ""};
    std::unordered_map<std::uint64_t, int> directed;  // (a -> b) as a * 2^32 + b: count
    directed.reserve(4 * boundary.size());
    for (const Quad& q : boundary)
      for (int i = 0; i < 4; ++i)
        ++directed[(static_cast<std::uint64_t>(q[i]) << 32) |
                   static_cast<std::uint32_t>(q[(i + 1) % 4])];
    int bad_edges = 0;
    for (const auto& [key, n] : directed) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      const auto it =
          directed.find((static_cast<std::uint64_t>(b) << 32) | static_cast<std::uint32_t>(a));
      if (n != 1 || it == directed.end() || it->second != 1) {
        if (bad_edges++ == 0)
          c.detail = "boundary edge " + std::to_string(a) + "-" + std::to_string(b) +
                     " is not shared by exactly two consistently oriented boundary quads";
      }
    }
    // Fans: at vertex v a quad (.., p, v, n, ..) links n -> p; one cycle per vertex.
    std::vector<std::vector<std::pair<int, int>>> fan(nv);
    for (const Quad& q : boundary)
      for (int i = 0; i < 4; ++i) fan[q[i]].push_back({q[(i + 1) % 4], q[(i + 3) % 4]});
    int bad_vertices = 0, boundary_vertices = 0;
    for (int v = 0; v < nv && bad_edges == 0; ++v) {
      auto& f = fan[v];
      if (f.empty()) continue;
      ++boundary_vertices;
      std::sort(f.begin(), f.end());
      int steps = 0, cur = f[0].first;
      do {
        const auto it = std::lower_bound(f.begin(), f.end(), std::make_pair(cur, INT32_MIN));
        if (it == f.end() || it->first != cur) break;
        cur = it->second;
        ++steps;
      } while (cur != f[0].first && steps <= static_cast<int>(f.size()));
      if (cur != f[0].first || steps != static_cast<int>(f.size())) {
        if (bad_vertices++ == 0)
          c.detail = "boundary vertex " + std::to_string(v) + " is non-manifold (" +
                     std::to_string(f.size()) + " quads, not one fan)";
      }
    }
    c.pass = bad_edges == 0 && bad_vertices == 0 && !boundary.empty();
    const std::int64_t n_edges = static_cast<std::int64_t>(directed.size()) / 2;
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
  // edges' total length in grid units.
  {
    std::vector<std::uint64_t> edges;
    edges.reserve(12 * static_cast<std::size_t>(nh));
    for (const auto& hex : hm.hexes)
      for (const auto& e : kHexEdge) edges.push_back(edge_key(hex[e[0]], hex[e[1]]));
    std::sort(edges.begin(), edges.end());
    std::vector<std::uint64_t> bnd;
    bnd.reserve(4 * boundary.size());
    for (const Quad& q : boundary)
      for (int i = 0; i < 4; ++i) bnd.push_back(edge_key(q[i], q[(i + 1) % 4]));
    std::sort(bnd.begin(), bnd.end());
    bnd.erase(std::unique(bnd.begin(), bnd.end()), bnd.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      const int n = static_cast<int>(j - i);
      const bool b = std::binary_search(bnd.begin(), bnd.end(), edges[i]);
      ++rep.edges;
      if (n != (b ? 2 : 4)) ++rep.singular_edges[{b, n}];
      i = j;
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

  // Measurements: volume and one-sided Hausdorff distance.
  for (int h = 0; h < nh; ++h) rep.hex_volume += hex_volume(hex_corners(hm, h));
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
    for (const Quad& q : boundary) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const double s = static_cast<double>(i) / (n - 1), t = static_cast<double>(j) / (n - 1);
          const Vec3d p = ((1 - s) * (1 - t)) * hm.vertices[q[0]] +
                          (s * (1 - t)) * hm.vertices[q[1]] + (s * t) * hm.vertices[q[2]] +
                          ((1 - s) * t) * hm.vertices[q[3]];
          rep.hausdorff = std::max(rep.hausdorff, tree.distance(p));
        }
      }
    }
    const double diag = norm(hi - lo);
    rep.hausdorff_relative = diag > 0 ? rep.hausdorff / diag : 0;
  }
  rep.seconds = clock.seconds();
  return rep;
}

}  // namespace hexquant::test
