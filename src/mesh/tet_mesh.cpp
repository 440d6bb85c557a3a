// SPDX-License-Identifier: MIT
#include "mesh/tet_mesh.h"

#include <algorithm>
#include <numeric>
#include <string>

namespace hexquant {
namespace {

// Collects defects of one kind: a count, the first example, and the offending element ids.
struct DefectLog {
  explicit DefectLog(const char* w) : what(w) {}
  const char* what;
  int count = 0;
  std::string example;
  std::vector<int> ids;
  void add(int id, const std::string& detail) {
    if (count == 0) example = detail;
    ++count;
    if (ids.size() < 100) ids.push_back(id);
  }
};

std::array<int, 3> sorted3(int a, int b, int c) {
  std::array<int, 3> k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

// True if (p0,p1,p2) is a cyclic rotation of (q0,q1,q2).
bool same_cyclic(const std::array<int, 3>& p, const std::array<int, 3>& q) {
  for (int r = 0; r < 3; ++r) {
    if (p[0] == q[r] && p[1] == q[(r + 1) % 3] && p[2] == q[(r + 2) % 3]) return true;
  }
  return false;
}

std::string fmt_tet(const Tet& t) {
  return std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " " +
         std::to_string(t[3]);
}

}  // namespace

std::array<int, 3> TetMesh::halfface_vertices(int h) const {
  const int t = halfface_tet_[h];
  if (t < 0) {
    const auto o = halfface_vertices(h ^ 1);
    return {o[0], o[2], o[1]};
  }
  const int i = halfface_local_[h];
  const Tet& tv = tets_[t];
  return {tv[kTetFace[i][0]], tv[kTetFace[i][1]], tv[kTetFace[i][2]]};
}

int TetMesh::local_vertex(int t, int v) const {
  for (int i = 0; i < 4; ++i) {
    if (tets_[t][i] == v) return i;
  }
  return -1;
}

int TetMesh::find_face(int a, int b, int c) const {
  const auto key = sorted3(a, b, c);
  const auto it = std::lower_bound(face_keys_.begin(), face_keys_.end(), key);
  if (it == face_keys_.end() || *it != key) return -1;
  return static_cast<int>(it - face_keys_.begin());
}

int TetMesh::find_edge(int a, int b) const {
  const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
  const auto it = std::lower_bound(edge_vertices_.begin(), edge_vertices_.end(), key);
  if (it == edge_vertices_.end() || *it != key) return -1;
  return static_cast<int>(it - edge_vertices_.begin());
}

Result<TetMesh> TetMesh::build(std::vector<Vec3d> positions, std::vector<Tet> tets) {
  TetMesh m;
  m.positions_ = std::move(positions);
  m.tets_ = std::move(tets);
  const int nv = m.n_vertices();
  const int nt = m.n_tets();

  DefectLog bad_index("tets with an out-of-range or repeated vertex index");
  DefectLog duplicate("duplicate tets (same four vertices)");
  DefectLog nonmanifold_face("faces shared by more than two tets");
  DefectLog inconsistent("faces whose two tets induce the same orientation");
  DefectLog nonmanifold_edge("non-manifold edges");
  DefectLog nonmanifold_vertex("non-manifold vertices");

  for (int t = 0; t < nt; ++t) {
    const Tet& tv = m.tets_[t];
    bool ok = true;
    for (int i = 0; i < 4; ++i) {
      ok = ok && tv[i] >= 0 && tv[i] < nv;
      for (int j = 0; j < i; ++j) ok = ok && tv[i] != tv[j];
    }
    if (!ok) bad_index.add(t, "tet " + std::to_string(t) + " (" + fmt_tet(tv) + ")");
  }
  if (bad_index.count > 0) {
    return make_error(ErrorCode::InvalidInput,
                      std::to_string(bad_index.count) + " " + bad_index.what + " (first: " +
                          bad_index.example + ")",
                      bad_index.ids);
  }
  {  // duplicates
    std::vector<std::pair<Tet, int>> keys(nt);
    for (int t = 0; t < nt; ++t) {
      Tet k = m.tets_[t];
      std::sort(k.begin(), k.end());
      keys[t] = {k, t};
    }
    std::sort(keys.begin(), keys.end());
    for (int i = 1; i < nt; ++i) {
      if (keys[i].first == keys[i - 1].first) {
        duplicate.add(keys[i].second, "tets " + std::to_string(keys[i - 1].second) + " and " +
                                          std::to_string(keys[i].second) + " on vertices " +
                                          fmt_tet(keys[i].first));
      }
    }
  }

  // Faces: sort (sorted triple, 4t+i) incidences.
  {
    std::vector<std::pair<std::array<int, 3>, int>> inc(4 * static_cast<std::size_t>(nt));
    for (int t = 0; t < nt; ++t) {
      const Tet& tv = m.tets_[t];
      for (int i = 0; i < 4; ++i) {
        inc[4 * t + i] = {sorted3(tv[kTetFace[i][0]], tv[kTetFace[i][1]], tv[kTetFace[i][2]]),
                          4 * t + i};
      }
    }
    std::sort(inc.begin(), inc.end());
    m.tet_halffaces_.assign(4 * static_cast<std::size_t>(nt), -1);
    for (std::size_t i = 0; i < inc.size();) {
      std::size_t j = i;
      while (j < inc.size() && inc[j].first == inc[i].first) ++j;
      const int f = static_cast<int>(m.face_keys_.size());
      m.face_keys_.push_back(inc[i].first);
      const int n = static_cast<int>(j - i);
      const auto& k = inc[i].first;
      const std::string where =
          std::to_string(k[0]) + " " + std::to_string(k[1]) + " " + std::to_string(k[2]);
      if (n > 2) nonmanifold_face.add(f, "face " + where + " in " + std::to_string(n) + " tets");
      for (int s = 0; s < 2; ++s) {
        if (s < n) {
          const int code = inc[i + s].second;
          m.halfface_tet_.push_back(code / 4);
          m.halfface_local_.push_back(code % 4);
          m.tet_halffaces_[code] = 2 * f + s;
        } else {
          m.halfface_tet_.push_back(-1);
          m.halfface_local_.push_back(-1);
        }
      }
      // Any further tets on a non-manifold face still need a half-face id; point them at side 1.
      for (int s = 2; s < n; ++s) m.tet_halffaces_[inc[i + s].second] = 2 * f + 1;
      if (n == 1) ++m.n_boundary_faces_;
      i = j;
    }
    const int nf = static_cast<int>(m.face_keys_.size());
    m.face_vertices_.resize(nf);
    for (int f = 0; f < nf; ++f) {
      m.face_vertices_[f] = m.halfface_vertices(2 * f);
      if (m.halfface_tet_[2 * f + 1] >= 0) {
        const auto o1 = m.halfface_vertices(2 * f + 1);
        if (same_cyclic(m.face_vertices_[f], o1)) {
          inconsistent.add(f, "face " + std::to_string(o1[0]) + " " + std::to_string(o1[1]) + " " +
                                  std::to_string(o1[2]) + " of tets " +
                                  std::to_string(m.halfface_tet_[2 * f]) + " and " +
                                  std::to_string(m.halfface_tet_[2 * f + 1]));
        }
      }
    }
  }

  // Edges.
  std::vector<std::pair<std::array<int, 2>, int>> einc(6 * static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    const Tet& tv = m.tets_[t];
    for (int j = 0; j < 6; ++j) {
      const int a = tv[kTetEdge[j][0]], b = tv[kTetEdge[j][1]];
      einc[6 * t + j] = {{std::min(a, b), std::max(a, b)}, 6 * t + j};
    }
  }
  std::sort(einc.begin(), einc.end());
  m.tet_edges_.assign(6 * static_cast<std::size_t>(nt), -1);
  m.edge_tet_offset_.push_back(0);
  m.edge_face_offset_.push_back(0);
  const bool topology_ok = nonmanifold_face.count == 0 && inconsistent.count == 0;
  struct Incidence {
    int tet, entry, exit;  // entry/exit faces counter-clockwise around a -> b
  };
  std::vector<Incidence> group;
  std::vector<char> used;
  for (std::size_t i = 0; i < einc.size();) {
    std::size_t j = i;
    while (j < einc.size() && einc[j].first == einc[i].first) ++j;
    const int e = static_cast<int>(m.edge_vertices_.size());
    m.edge_vertices_.push_back(einc[i].first);
    group.clear();
    for (std::size_t k = i; k < j; ++k) {
      const int t = einc[k].second / 6, le = einc[k].second % 6;
      m.tet_edges_[einc[k].second] = e;
      int i0 = kTetEdge[le][0], i1 = kTetEdge[le][1];
      if (m.tets_[t][i0] != einc[i].first[0]) std::swap(i0, i1);
      int x = -1, y = -1;
      for (int l = 0; l < 4; ++l) {
        if (l == i0 || l == i1) continue;
        (x < 0 ? x : y) = l;
      }
      // Around v_i0 -> v_i1, v_x -> v_y is counter-clockwise iff (i0, i1, x, y) is even.
      const int p[4] = {i0, i1, x, y};
      int inversions = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) inversions += p[a] > p[b];
      if (inversions % 2 != 0) std::swap(x, y);
      // The face containing v_x is the one opposite v_y.
      group.push_back({t, m.tet_halffaces_[4 * t + y] >> 1, m.tet_halffaces_[4 * t + x] >> 1});
    }
    if (topology_ok) {
      const int n = static_cast<int>(group.size());
      used.assign(n, 0);
      int start = 0;
      for (int k = 0; k < n; ++k) {
        if (m.is_boundary_face(group[k].entry)) start = k;
      }
      const bool boundary = m.is_boundary_face(group[start].entry);
      int cur = start, visited = 0;
      m.edge_faces_.push_back(group[start].entry);
      while (true) {
        used[cur] = 1;
        ++visited;
        m.edge_tets_.push_back(group[cur].tet);
        const int exit = group[cur].exit;
        int next = -1;
        for (int k = 0; k < n; ++k) {
          if (k != cur && group[k].entry == exit) next = k;
        }
        if (!boundary && next == start) break;  // closed the cycle; exit == first entry
        m.edge_faces_.push_back(exit);
        if (boundary && m.is_boundary_face(exit)) break;
        if (next < 0 || used[next]) break;  // broken fan: reported below
        cur = next;
      }
      if (visited != n) {
        const auto& k = einc[i].first;
        nonmanifold_edge.add(e, "edge " + std::to_string(k[0]) + " " + std::to_string(k[1]) +
                                    " (" + std::to_string(n) + " tets, " +
                                    std::to_string(visited) + " in one fan)");
      }
    }
    m.edge_tet_offset_.push_back(static_cast<int>(m.edge_tets_.size()));
    m.edge_face_offset_.push_back(static_cast<int>(m.edge_faces_.size()));
    i = j;
  }

  // Vertex stars.
  m.vertex_tet_offset_.assign(nv + 1, 0);
  for (const Tet& tv : m.tets_)
    for (int v : tv) ++m.vertex_tet_offset_[v + 1];
  for (int v = 0; v < nv; ++v) m.vertex_tet_offset_[v + 1] += m.vertex_tet_offset_[v];
  m.vertex_tets_.resize(4 * static_cast<std::size_t>(nt));
  {
    std::vector<int> fill(m.vertex_tet_offset_.begin(), m.vertex_tet_offset_.end() - 1);
    for (int t = 0; t < nt; ++t)
      for (int v : m.tets_[t]) m.vertex_tets_[fill[v]++] = t;
  }
  m.vertex_boundary_.assign(nv, 0);
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f))
      for (int v : m.face_vertices_[f]) m.vertex_boundary_[v] = 1;
  }
  for (int v = 0; v < nv; ++v) m.n_unused_vertices_ += m.vertex_tet_offset_[v + 1] == m.vertex_tet_offset_[v];

  if (topology_ok && nonmanifold_edge.count == 0) {
    // A vertex is manifold iff its star is face-connected and its link is a disk (boundary vertex,
    // Euler characteristic 1) or a sphere (interior vertex, 2): link vertices = edges at v,
    // link edges = faces at v, link triangles = tets at v.
    std::vector<int> edges_at(nv, 0), faces_at(nv, 0);
    for (const auto& ev : m.edge_vertices_) {
      ++edges_at[ev[0]];
      ++edges_at[ev[1]];
    }
    for (const auto& fv : m.face_vertices_)
      for (int v : fv) ++faces_at[v];
    std::vector<int> mark(nt, -1), stack;
    for (int v = 0; v < nv; ++v) {
      const auto star = m.vertex_tets(v);
      if (star.empty()) continue;
      const int chi = edges_at[v] - faces_at[v] + static_cast<int>(star.size());
      int reached = 0;
      stack.assign(1, star[0]);
      mark[star[0]] = v;
      while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        ++reached;
        for (int i = 0; i < 4; ++i) {
          if (m.tets_[t][i] == v) continue;  // the face opposite v does not contain v
          const int h = m.tet_halffaces_[4 * t + i];
          const int n = m.halfface_tet_[h ^ 1];
          if (n >= 0 && mark[n] != v) {
            mark[n] = v;
            stack.push_back(n);
          }
        }
      }
      const int expected_chi = m.vertex_boundary_[v] ? 1 : 2;
      if (reached != static_cast<int>(star.size()) || chi != expected_chi) {
        nonmanifold_vertex.add(v, "vertex " + std::to_string(v) + " (link Euler characteristic " +
                                      std::to_string(chi) + ", " + std::to_string(reached) +
                                      " of " + std::to_string(star.size()) +
                                      " tets connected)");
      }
    }
  }

  std::string message;
  std::vector<int> offending;
  for (const DefectLog* d : {&duplicate, &nonmanifold_face, &inconsistent, &nonmanifold_edge,
                             &nonmanifold_vertex}) {
    if (d->count == 0) continue;
    if (!message.empty()) message += "; ";
    message += std::to_string(d->count) + " " + d->what + " (first: " + d->example + ")";
    if (offending.empty()) offending = d->ids;
  }
  if (!message.empty()) return make_error(ErrorCode::InvalidInput, message, offending);
  return m;
}

}  // namespace hexquant
