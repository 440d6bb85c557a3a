// SPDX-License-Identifier: MIT
// Topology of a hex mesh and the checks that make it a valid input: combinatorial (conforming,
// manifold) and geometric (every corner Jacobian positive, decided exactly).
#include <algorithm>
#include <numeric>

#include "core/predicates.h"
#include "hexmesh/hexmesh.h"

namespace hexquant {
namespace {

// The local faces containing each local edge, and the local faces and edges at each corner.
struct LocalTables {
  std::array<std::array<int, 2>, 12> edge_faces{};
  std::array<std::array<int, 3>, 8> corner_faces{}, corner_edges{};
  LocalTables() {
    for (int j = 0; j < 12; ++j) {
      int n = 0;
      for (int f = 0; f < 6; ++f) {
        const auto* q = kHexFace[f];
        const bool a = std::find(q, q + 4, kHexEdge[j][0]) != q + 4;
        const bool b = std::find(q, q + 4, kHexEdge[j][1]) != q + 4;
        if (a && b) edge_faces[j][n++] = f;
      }
    }
    for (int c = 0; c < 8; ++c) {
      int nf = 0, ne = 0;
      for (int f = 0; f < 6; ++f)
        if (std::find(kHexFace[f], kHexFace[f] + 4, c) != kHexFace[f] + 4)
          corner_faces[c][nf++] = f;
      for (int j = 0; j < 12; ++j)
        if (kHexEdge[j][0] == c || kHexEdge[j][1] == c) corner_edges[c][ne++] = j;
    }
  }
};
const LocalTables& tables() {
  static const LocalTables t;
  return t;
}

int corner_index(int i, int j, int k) {
  for (int c = 0; c < 8; ++c)
    if (kHexCorner[c][0] == i && kHexCorner[c][1] == j && kHexCorner[c][2] == k) return c;
  return -1;
}

// True if b is a rotation of the reverse of a (how two hexes on either side see a quad).
bool opposite_cycles(const std::array<int, 4>& a, const std::array<int, 4>& b) {
  for (int r = 0; r < 4; ++r) {
    bool same = true;
    for (int i = 0; i < 4 && same; ++i) same = a[i] == b[(r - i + 8) % 4];
    if (same) return true;
  }
  return false;
}
bool same_cycle(const std::array<int, 4>& a, const std::array<int, 4>& b) {
  for (int r = 0; r < 4; ++r) {
    bool same = true;
    for (int i = 0; i < 4 && same; ++i) same = a[i] == b[(r + i) % 4];
    if (same) return true;
  }
  return false;
}

std::string quad_string(const std::array<int, 4>& q) {
  return "(" + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
         " " + std::to_string(q[3]) + ")";
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
  int components() {
    int n = 0;
    for (int i = 0; i < static_cast<int>(parent.size()); ++i) n += find(i) == i;
    return n;
  }
};

Error invalid(const std::string& what) {
  return make_error(ErrorCode::InvalidInput, what);
}

Result<bool> check_cells(const HexMesh& m, const HexLocator& where) {
  for (int h = 0; h < m.n_hexes(); ++h) {
    std::array<int, 8> s = m.hexes[h];
    for (int v : s)
      if (v < 0 || v >= m.n_vertices())
        return invalid(where.at(h) + ": corner index " + std::to_string(v) + " out of range");
    std::sort(s.begin(), s.end());
    if (std::adjacent_find(s.begin(), s.end()) != s.end())
      return invalid(where.at(h) + ": repeats a corner");
  }
  return true;
}

// Quads: sort the 6 faces of every hex by vertex set and pair them up.
Result<bool> build_quads(const HexMesh& m, HexTopology& t, const HexLocator& where) {
  struct Face {
    std::array<int, 4> key;
    int hf;  // 6 * hex + local face
  };
  std::vector<Face> faces(6 * static_cast<std::size_t>(m.n_hexes()));
  for (int h = 0; h < m.n_hexes(); ++h)
    for (int f = 0; f < 6; ++f) {
      Face& x = faces[6 * h + f];
      for (int i = 0; i < 4; ++i) x.key[i] = m.hexes[h][kHexFace[f][i]];
      std::sort(x.key.begin(), x.key.end());
      x.hf = 6 * h + f;
    }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.key != b.key ? a.key < b.key : a.hf < b.hf;
  });
  t.hex_quad.assign(m.n_hexes(), {});
  auto cycle = [&](int hf) {
    std::array<int, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = m.hexes[hf / 6][kHexFace[hf % 6][i]];
    return c;
  };
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    const int q = t.n_quads();
    if (j - i > 2) {
      return invalid(where.at(faces[i].hf / 6) + ": its quad " + quad_string(cycle(faces[i].hf)) +
                     " is shared by " + std::to_string(j - i) + " hexes (non-manifold)");
    }
    const int a = faces[i].hf, b = j - i == 2 ? faces[i + 1].hf : -1;
    if (b >= 0 && !opposite_cycles(cycle(a), cycle(b))) {
      const bool same = same_cycle(cycle(a), cycle(b));
      return invalid(where.at(b / 6) + ": shares quad " + quad_string(cycle(a)) + " with hex " +
                     std::to_string(a / 6) +
                     (same ? " with the same orientation (one of the two is inverted)"
                           : " in a different cyclic order (non-conforming)"));
    }
    t.quad_vertices.push_back(cycle(a));
    t.quad_hex.push_back({a, b});
    t.hex_quad[a / 6][a % 6] = q;
    if (b >= 0) t.hex_quad[b / 6][b % 6] = q;
    i = j;
  }
  return true;
}

void build_edges(const HexMesh& m, HexTopology& t) {
  struct E {
    std::array<int, 2> key;
    int he;  // 12 * hex + local edge
  };
  std::vector<E> es(12 * static_cast<std::size_t>(m.n_hexes()));
  for (int h = 0; h < m.n_hexes(); ++h)
    for (int j = 0; j < 12; ++j) {
      const int a = m.hexes[h][kHexEdge[j][0]], b = m.hexes[h][kHexEdge[j][1]];
      es[12 * h + j] = {{std::min(a, b), std::max(a, b)}, 12 * h + j};
    }
  std::sort(es.begin(), es.end(),
            [](const E& a, const E& b) { return a.key != b.key ? a.key < b.key : a.he < b.he; });
  t.hex_edge.assign(m.n_hexes(), {});
  t.edge_hex_offset.assign(1, 0);
  t.edge_quad_offset.assign(1, 0);
  const LocalTables& lt = tables();
  for (std::size_t i = 0; i < es.size();) {
    std::size_t j = i;
    const int e = t.n_edges();
    t.edge_vertices.push_back(es[i].key);
    int boundary = 0;
    const std::size_t quads_begin = t.edge_quads.size();
    for (; j < es.size() && es[j].key == es[i].key; ++j) {
      const int h = es[j].he / 12, le = es[j].he % 12;
      t.hex_edge[h][le] = e;
      t.edge_hexes.push_back(h);
      for (int f : lt.edge_faces[le]) {
        const int q = t.hex_quad[h][f];
        if (std::find(t.edge_quads.begin() + quads_begin, t.edge_quads.end(), q) ==
            t.edge_quads.end()) {
          t.edge_quads.push_back(q);
          boundary += t.boundary_quad(q);
        }
      }
    }
    t.edge_boundary.push_back(boundary > 0);
    t.edge_hex_offset.push_back(static_cast<int>(t.edge_hexes.size()));
    t.edge_quad_offset.push_back(static_cast<int>(t.edge_quads.size()));
    i = j;
  }
}

// Around every edge the hexes form one fan (a cycle inside, a chain with two boundary quads on
// the boundary).
Result<bool> check_edges(const HexTopology& t, const HexLocator& where) {
  for (int e = 0; e < t.n_edges(); ++e) {
    const int h0 = t.edge_hex_offset[e], nh = t.valence(e);
    int boundary = 0;
    UnionFind uf(nh);
    auto local = [&](int h) {
      for (int i = 0; i < nh; ++i)
        if (t.edge_hexes[h0 + i] == h) return i;
      return -1;
    };
    for (int k = t.edge_quad_offset[e]; k < t.edge_quad_offset[e + 1]; ++k) {
      const int q = t.edge_quads[k];
      if (t.boundary_quad(q)) {
        ++boundary;
      } else {
        uf.unite(local(t.quad_hex[q][0] / 6), local(t.quad_hex[q][1] / 6));
      }
    }
    const auto& ev = t.edge_vertices[e];
    const std::string name = "edge " + std::to_string(ev[0]) + "-" + std::to_string(ev[1]);
    if (boundary != 0 && boundary != 2) {
      return invalid(where.at(t.edge_hexes[h0]) + ": " + name + " has " + std::to_string(boundary) +
                     " boundary quads (non-manifold edge)");
    }
    if (uf.components() != 1) {
      return invalid(where.at(t.edge_hexes[h0]) + ": the hexes around " + name + " form " +
                     std::to_string(uf.components()) + " separate fans (non-manifold edge)");
    }
  }
  return true;
}

// Around every vertex the hexes are face-connected and the boundary quads form one cycle.
Result<bool> check_vertices(const HexMesh& m, const HexTopology& t, const HexLocator& where) {
  std::vector<int> offset(m.n_vertices() + 1, 0), corners;
  for (const auto& h : m.hexes)
    for (int v : h) ++offset[v + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  corners.resize(offset.back());
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int h = 0; h < m.n_hexes(); ++h)
    for (int c = 0; c < 8; ++c) corners[fill[m.hexes[h][c]]++] = 8 * h + c;
  const LocalTables& lt = tables();
  std::vector<int> hexes, bquads;
  for (int v = 0; v < m.n_vertices(); ++v) {
    const int b = offset[v], n = offset[v + 1] - b;
    if (n == 0) continue;
    hexes.clear();
    bquads.clear();
    for (int i = 0; i < n; ++i) hexes.push_back(corners[b + i] / 8);
    auto local = [&](int h) {
      return static_cast<int>(std::find(hexes.begin(), hexes.end(), h) - hexes.begin());
    };
    UnionFind uf(n);
    for (int i = 0; i < n; ++i) {
      const int h = corners[b + i] / 8, c = corners[b + i] % 8;
      for (int f : lt.corner_faces[c]) {
        const int q = t.hex_quad[h][f];
        if (t.boundary_quad(q)) {
          bquads.push_back(q);
        } else {
          const int other = t.quad_hex[q][0] / 6 == h ? t.quad_hex[q][1] / 6 : t.quad_hex[q][0] / 6;
          uf.unite(i, local(other));
        }
      }
    }
    if (uf.components() != 1) {
      return invalid(where.at(hexes[0]) + ": the hexes at vertex " + std::to_string(v) + " form " +
                     std::to_string(uf.components()) +
                     " face-connected groups (non-manifold vertex)");
    }
    if (bquads.empty()) continue;
    // Boundary quads at v sharing a boundary edge at v.
    UnionFind ub(static_cast<int>(bquads.size()));
    auto blocal = [&](int q) {
      return static_cast<int>(std::find(bquads.begin(), bquads.end(), q) - bquads.begin());
    };
    for (int i = 0; i < n; ++i) {
      const int h = corners[b + i] / 8, c = corners[b + i] % 8;
      for (int le : lt.corner_edges[c]) {
        const int e = t.hex_edge[h][le];
        int first = -1;
        for (int k = t.edge_quad_offset[e]; k < t.edge_quad_offset[e + 1]; ++k) {
          const int q = t.edge_quads[k];
          if (!t.boundary_quad(q)) continue;
          if (first < 0) {
            first = blocal(q);
          } else {
            ub.unite(first, blocal(q));
          }
        }
      }
    }
    if (ub.components() != 1) {
      return invalid(where.at(hexes[0]) + ": the boundary around vertex " + std::to_string(v) +
                     " is " + std::to_string(ub.components()) +
                     " separate sheets (non-manifold vertex)");
    }
  }
  return true;
}

Result<bool> check_positions(const HexMesh& m, const HexTopology& t, const HexLocator& where) {
  std::vector<int> used;
  for (int v = 0; v < m.n_vertices(); ++v)
    if (t.vertex_used[v]) used.push_back(v);
  std::sort(used.begin(), used.end(), [&](int a, int b) {
    return m.vertices[a].c != m.vertices[b].c ? m.vertices[a].c < m.vertices[b].c : a < b;
  });
  for (std::size_t i = 1; i < used.size(); ++i) {
    if (m.vertices[used[i]] == m.vertices[used[i - 1]]) {
      const std::string src = where.source.empty() ? "hex mesh" : where.source;
      return invalid(src + ": vertices " + std::to_string(used[i - 1]) + " and " +
                     std::to_string(used[i]) +
                     " have the same position (duplicated vertex: the mesh is not conforming)");
    }
  }
  return true;
}

// Sign of the Jacobian determinant at corner c: det of the three edge vectors in positive local
// directions = (product of the direction signs) * orient3d(corner, its three neighbours).
Result<bool> check_orientation(const HexMesh& m, const HexLocator& where) {
  int first_bad = -1, bad_corner = -1, bad = 0;
  for (int h = 0; h < m.n_hexes(); ++h) {
    const auto& x = m.hexes[h];
    bool hex_bad = false;
    for (int c = 0; c < 8 && !hex_bad; ++c) {
      const int i = kHexCorner[c][0], j = kHexCorner[c][1], k = kHexCorner[c][2];
      const int nu = corner_index(1 - i, j, k), nv = corner_index(i, 1 - j, k),
                nw = corner_index(i, j, 1 - k);
      const int parity = ((i + j + k) % 2 == 0) ? 1 : -1;
      const int s = parity * to_int(orient3d(m.vertices[x[c]], m.vertices[x[nu]], m.vertices[x[nv]],
                                             m.vertices[x[nw]]));
      if (s <= 0) {
        hex_bad = true;
        if (first_bad < 0) first_bad = h, bad_corner = c;
      }
    }
    bad += hex_bad;
  }
  if (bad == 0) return true;
  std::string what = where.at(first_bad) + ": corner " + std::to_string(bad_corner) +
                     " has a non-positive Jacobian determinant (inverted or degenerate hex; " +
                     std::to_string(bad) + " of " + std::to_string(m.n_hexes()) + " hexes)";
  if (bad == m.n_hexes()) what += "; every hex is inverted: is the corner order mirrored?";
  return invalid(what);
}

}  // namespace

std::string HexLocator::at(int hex) const {
  std::string s = source.empty() ? "hex mesh" : source;
  if (hex >= 0 && hex < static_cast<int>(hex_lines.size()))
    s += ":" + std::to_string(hex_lines[hex]);
  return s + ": hex " + std::to_string(hex);
}

Result<HexTopology> build_hex_topology(const HexMesh& m, const HexLocator& where) {
  if (m.hexes.empty()) {
    return invalid((where.source.empty() ? std::string("hex mesh") : where.source) +
                   ": no hexahedra");
  }
  if (auto r = check_cells(m, where); !r) return r.error();
  HexTopology t;
  t.vertex_used.assign(m.n_vertices(), 0);
  for (const auto& h : m.hexes)
    for (int v : h) t.vertex_used[v] = 1;
  t.unused_vertices = static_cast<int>(std::count(t.vertex_used.begin(), t.vertex_used.end(), 0));
  if (auto r = build_quads(m, t, where); !r) return r.error();
  build_edges(m, t);
  if (auto r = check_edges(t, where); !r) return r.error();
  if (auto r = check_vertices(m, t, where); !r) return r.error();
  return t;
}

Result<bool> check_hex_geometry(const HexMesh& m, const HexTopology& t, const HexLocator& where) {
  if (auto r = check_positions(m, t, where); !r) return r.error();
  return check_orientation(m, where);
}

}  // namespace hexquant
