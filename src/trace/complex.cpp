// SPDX-License-Identifier: MIT
// Patch / arc / node bookkeeping on an immutable mesh and the greedy reduction (mc.md §5.5, §6).
// Patches are union-find classes of wall faces joined across non-arc edges; blocks are
// union-find classes of the discovered blocks. Reduction only removes walls, so arcs only
// disappear and patches and blocks only merge, which keeps both structures incremental.
#include <algorithm>
#include <numeric>
#include <queue>

#include "trace/blocks.h"

namespace hexquant::trace {

Complex::Complex(const ParamMesh& pm, const FaceTransitions& tr, std::vector<char> wall,
                 std::vector<std::int8_t> special, const Blocks& blocks)
    : pm_(pm), tr_(tr), wall_(std::move(wall)), special_(std::move(special)), blocks_(blocks),
      tet_block_(blocks.block_of) {
  const TetMesh& m = pm.mesh;
  const std::vector<int>& block_of = blocks.block_of;
  const int nb = static_cast<int>(blocks.blocks.size());
  block_parent_.resize(nb);
  std::iota(block_parent_.begin(), block_parent_.end(), 0);
  block_to_root_.assign(nb, Transition::identity());
  members_.resize(nb);
  for (int b = 0; b < nb; ++b) members_[b] = {b};

  block_tets_.resize(nb);
  for (int t = 0; t < m.n_tets(); ++t) block_tets_[block_of[t]].push_back(t);
  feature_edge_.assign(m.n_edges(), 0);
  feature_face_.assign(m.n_faces(), 0);
  if (pm.has_features) {
    feature_edge_ = pm.feature_edge;
    feature_face_ = pm.feature_face;
  }
  singular_degree_.assign(m.n_vertices(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    if (special_[e] == 0) continue;
    ++singular_degree_[m.edge_vertices(e)[0]];
    ++singular_degree_[m.edge_vertices(e)[1]];
  }
  patch_parent_.resize(m.n_faces());
  std::iota(patch_parent_.begin(), patch_parent_.end(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    if (is_arc(e)) continue;
    int first = -1;
    for (int f : m.edge_faces(e)) {
      if (!wall_[f]) continue;
      if (first < 0) {
        first = f;
      } else {
        const int a = find_patch(first), b = find_patch(f);
        if (a != b) patch_parent_[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  patch_faces_.resize(m.n_faces());
  patch_dist_.assign(m.n_faces(), 0);
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!wall_[f]) continue;
    const int r = find_patch(f);
    if (patch_faces_[r].empty() || pm.wall_distance[f] < patch_dist_[r]) patch_dist_[r] = pm.wall_distance[f];
    patch_faces_[r].push_back(f);
  }
}

int Complex::local_face(int t, int f) const {
  for (int i = 0; i < 4; ++i)
    if (pm_.mesh.tet_face(t, i) == f) return i;
  return -1;
}

Transition Complex::root_frame(int t) const {
  return blocks_.to_block(t).then(block_to_root_[tet_block_[t]]);
}

// `from` and `to` are the block roots on the two sides of patch `root`; the face used decides
// which tet is on which side.
Transition Complex::frame_across(int root, int from, int to) const {
  const TetMesh& m = pm_.mesh;
  const int f = patch_faces_[root][0];
  int tt = m.halfface_tet(2 * f), tf = m.halfface_tet(2 * f + 1), hf = 2 * f + 1;
  if (find_block(tet_block_[tt]) != to) {
    std::swap(tt, tf);
    hf = 2 * f;
  }
  (void)from;  // the other side
  return root_frame(tf).inverse().then(tr_.of_halfface(hf)).then(root_frame(tt));
}

bool Complex::union_is_rectangle(const std::vector<int>& roots, int b1, int b2,
                                 const Transition& b2_to_b1) const {
  const TetMesh& m = pm_.mesh;
  bool first = true;
  int axis = -1;
  Rational area2 = 0;
  std::array<Rational, 2> lo, hi;
  for (int r : roots) {
    for (int f : patch_faces_[r]) {
      int t = -1, s = 0;
      for (int side = 0; side < 2 && t < 0; ++side) {
        const int x = m.halfface_tet(2 * f + side);
        if (x < 0) continue;
        const int b = find_block(tet_block_[x]);
        if (b == b1 || b == b2) {
          t = x;
          s = side;
        }
      }
      if (t < 0) return false;
      Transition T = root_frame(t);
      if (find_block(tet_block_[t]) == b2 && b2 != b1) T = T.then(b2_to_b1);
      const int li = m.halfface_local(2 * f + s);
      std::array<Vec3Q, 3> p;
      for (int k = 0; k < 3; ++k) p[k] = T.apply(pm_.param(t, (li + 1 + k) % 4));
      int a = -1;
      for (int c = 0; c < 3; ++c)
        if (p[0][c] == p[1][c] && p[1][c] == p[2][c]) a = c;
      if (a < 0 || (axis >= 0 && a != axis)) return false;
      axis = a;
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      Rational cr = (p[1][u] - p[0][u]) * (p[2][v] - p[0][v]) - (p[1][v] - p[0][v]) * (p[2][u] - p[0][u]);
      area2 += sgn(cr) < 0 ? Rational(-cr) : cr;
      for (int k = 0; k < 3; ++k) {
        for (int d = 0; d < 2; ++d) {
          const Rational& x = p[k][d == 0 ? u : v];
          if (first || x < lo[d]) lo[d] = x;
          if (first || x > hi[d]) hi[d] = x;
        }
        first = false;
      }
    }
  }
  return !first && area2 == 2 * (hi[0] - lo[0]) * (hi[1] - lo[1]);
}

bool Complex::merges_into_rectangles(int root, int b1, int b2) {
  const TetMesh& m = pm_.mesh;
  const std::vector<int>& faces = patch_faces_[root];
  std::vector<int> edges;
  for (int f : faces) {
    wall_[f] = 0;
    const auto& v = m.face_vertices(f);
    for (int k = 0; k < 3; ++k) edges.push_back(m.find_edge(v[k], v[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  // Groups of patch roots joined by edges that stop being arcs.
  std::vector<std::pair<int, int>> joins;
  for (int e : edges) {
    if (is_arc(e)) continue;
    int a = -1, b = -1;
    for (int f : m.edge_faces(e)) {
      if (!wall_[f]) continue;
      (a < 0 ? a : b) = f;
    }
    if (a < 0 || b < 0) continue;
    const int ra = find_patch(a), rb = find_patch(b);
    if (ra != rb) joins.push_back({ra, rb});
  }
  for (int f : faces) wall_[f] = 1;
  if (joins.empty()) return true;
  std::vector<int> roots;
  for (const auto& [a, b] : joins) {
    roots.push_back(a);
    roots.push_back(b);
  }
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  std::vector<int> parent(roots.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto idx = [&](int r) { return static_cast<int>(std::lower_bound(roots.begin(), roots.end(), r) - roots.begin()); };
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [a, b] : joins) parent[find(idx(a))] = find(idx(b));
  const Transition b2_to_b1 = frame_across(root, b2, b1);
  for (std::size_t g = 0; g < roots.size(); ++g) {
    if (find(static_cast<int>(g)) != static_cast<int>(g)) continue;
    std::vector<int> group;
    for (std::size_t x = 0; x < roots.size(); ++x)
      if (find(static_cast<int>(x)) == static_cast<int>(g)) group.push_back(roots[x]);
    if (!union_is_rectangle(group, b1, b2, b2_to_b1)) return false;
  }
  return true;
}

int Complex::find_patch(int f) const {
  while (patch_parent_[f] != f) f = patch_parent_[f] = patch_parent_[patch_parent_[f]];
  return f;
}

int Complex::find_block(int b) const {
  while (block_parent_[b] != b) b = block_parent_[b] = block_parent_[block_parent_[b]];
  return b;
}

int Complex::bent(int e, int j, bool up) const {
  const TetMesh& m = pm_.mesh;
  const auto tets = m.edge_tets(e);
  const auto faces = m.edge_faces(e);
  const int nt = static_cast<int>(tets.size());
  const bool closed = faces.size() == tets.size();
  int x = up ? j : j - 1;
  if (closed) x = (x + nt) % nt;
  if (x < 0 || x >= nt) return -1;
  const int start = tets[x];
  const int nf = normal_dir(pm_, start, local_face(start, faces[j]));
  if (nf < 0) return -1;
  Rotation r;  // chart of start -> chart of tets[x]
  for (int steps = 0; steps <= nt; ++steps) {
    int fj = up ? x + 1 : x;
    if (closed) fj %= nt;
    const int t = tets[x];
    const int li = local_face(t, faces[fj]);
    if (wall_[faces[fj]]) {
      const int ng = normal_dir(pm_, t, li);
      if (ng < 0) return -1;
      return rotate_dir(r.inverse(), ng) != nf ? 1 : 0;
    }
    r = tr_.of_halfface(m.tet_halfface(t, li)).rotation * r;
    x = up ? x + 1 : x - 1;
    if (closed) x = (x + nt) % nt;
    if (x < 0 || x >= nt) return -1;
  }
  return -1;
}

bool Complex::is_arc(int e) const {
  const auto faces = pm_.mesh.edge_faces(e);
  int nb = 0, j0 = -1;
  for (int j = 0; j < static_cast<int>(faces.size()); ++j) {
    if (!wall_[faces[j]]) continue;
    if (nb++ == 0) j0 = j;
  }
  if (nb == 0) return false;
  if (special_[e] != 0 || feature_edge_[e]) return true;
  if (nb != 2) return true;
  return bent(e, j0, true) != 0 || bent(e, j0, false) == 1;
}

Result<bool> Complex::count(int& patches, int& arcs, int& nodes) const {
  const TetMesh& m = pm_.mesh;
  patches = 0;
  for (int f = 0; f < m.n_faces(); ++f) patches += wall_[f] && find_patch(f) == f;
  std::vector<char> arc(m.n_edges(), 0);
  std::vector<int> degree(m.n_vertices(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    int nb = 0;
    for (int f : m.edge_faces(e)) nb += wall_[f];
    if (nb == 1) {
      return make_error(ErrorCode::StageFailed,
                        "trace: edge " + std::to_string(e) + " has exactly one wall face", {e});
    }
    if (!is_arc(e)) continue;
    arc[e] = 1;
    ++degree[m.edge_vertices(e)[0]];
    ++degree[m.edge_vertices(e)[1]];
  }
  std::vector<int> offset(m.n_vertices() + 1, 0);
  for (int v = 0; v < m.n_vertices(); ++v) offset[v + 1] = offset[v] + degree[v];
  std::vector<int> adj(offset.back());
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!arc[e]) continue;
    adj[fill[m.edge_vertices(e)[0]]++] = e;
    adj[fill[m.edge_vertices(e)[1]]++] = e;
  }
  nodes = 0;
  for (int v = 0; v < m.n_vertices(); ++v) {
    if (degree[v] == 1) {
      return make_error(ErrorCode::StageFailed,
                        "trace: vertex " + std::to_string(v) + " ends an arc without a node", {v});
    }
    nodes += degree[v] >= 3;
  }
  arcs = 0;
  std::vector<char> used(m.n_edges(), 0);
  auto walk = [&](int v, int e) {
    while (!used[e]) {
      used[e] = 1;
      const auto& ev = m.edge_vertices(e);
      v = ev[0] == v ? ev[1] : ev[0];
      if (degree[v] != 2) return;
      e = adj[offset[v]] == e ? adj[offset[v] + 1] : adj[offset[v]];
    }
  };
  for (int v = 0; v < m.n_vertices(); ++v) {
    if (degree[v] < 3) continue;
    for (int i = offset[v]; i < offset[v + 1]; ++i) {
      if (used[adj[i]]) continue;
      ++arcs;
      walk(v, adj[i]);
    }
  }
  for (int e = 0; e < m.n_edges(); ++e) {  // circular arcs: one artificial node each
    if (!arc[e] || used[e]) continue;
    ++arcs;
    ++nodes;
    walk(m.edge_vertices(e)[0], e);
  }
  return true;
}

int Complex::non_rectangular_patch() const {
  const TetMesh& m = pm_.mesh;
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!wall_[f] || find_patch(f) != f) continue;
    const int b = find_block(tet_block_[m.halfface_tet(2 * f)]);
    if (!union_is_rectangle({f}, b, b, Transition::identity())) return f;
  }
  return -1;
}

int Complex::n_blocks() const {
  int n = 0;
  for (int b = 0; b < static_cast<int>(block_parent_.size()); ++b) n += find_block(b) == b;
  return n;
}

std::vector<int> Complex::block_ids() const {
  std::vector<int> compact(block_parent_.size(), -1);
  int next = 0;
  std::vector<int> out(tet_block_.size());
  for (std::size_t t = 0; t < tet_block_.size(); ++t) {
    const int r = find_block(tet_block_[t]);
    if (compact[r] < 0) compact[r] = next++;
    out[t] = compact[r];
  }
  return out;
}

bool Complex::shares_more(int b1, int b2, int root) const {
  const TetMesh& m = pm_.mesh;
  const std::vector<int>& pf = patch_faces_[root];
  std::vector<int> pe, pv;
  for (int f : pf) {
    const auto& v = m.face_vertices(f);
    for (int k = 0; k < 3; ++k) {
      pv.push_back(v[k]);
      pe.push_back(m.find_edge(v[k], v[(k + 1) % 3]));
    }
  }
  std::vector<int> pfs = pf;
  for (auto* s : {&pfs, &pe, &pv}) {
    std::sort(s->begin(), s->end());
    s->erase(std::unique(s->begin(), s->end()), s->end());
  }
  auto in = [](const std::vector<int>& s, int x) { return std::binary_search(s.begin(), s.end(), x); };
  const bool first_small = block_tets_[b1].size() <= block_tets_[b2].size();
  const int small = first_small ? b1 : b2, other = first_small ? b2 : b1;
  auto of = [&](int t) { return find_block(tet_block_[t]); };
  for (int t : block_tets_[small]) {
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(t, i);
      const int y = m.halfface_tet(h ^ 1);
      if (y >= 0 && wall_[h >> 1] && of(y) == other && !in(pfs, h >> 1)) return true;
    }
    for (int j = 0; j < 6; ++j) {
      const int e = m.tet_edge(t, j);
      if (in(pe, e)) continue;
      for (int y : m.edge_tets(e))
        if (of(y) == other) return true;
    }
    for (int v : m.tet(t)) {
      if (in(pv, v)) continue;
      for (int y : m.vertex_tets(v))
        if (of(y) == other) return true;
    }
  }
  return false;
}

bool Complex::removable(int root, const ReduceOptions& options) {
  const TetMesh& m = pm_.mesh;
  const std::vector<int>& faces = patch_faces_[root];
  if (faces.empty() || m.is_boundary_face(faces[0])) return false;
  const int b1 = find_block(tet_block_[m.halfface_tet(2 * faces[0])]);
  const int b2 = find_block(tet_block_[m.halfface_tet(2 * faces[0] + 1)]);
  if (b1 == b2) return false;
  for (int f : faces) {
    if (feature_face_[f]) return false;
    const auto& v = m.face_vertices(f);
    for (int k = 0; k < 3; ++k) {
      const int e = m.find_edge(v[k], v[(k + 1) % 3]);
      if (!is_arc(e)) continue;
      if (feature_edge_[e]) return false;
      for (int u : m.edge_vertices(e))
        if (pm_.has_features && pm_.feature_vertex[u]) return false;
      if (options.keep_singular_walls) {
        if (special_[e] != 0) return false;
        for (int u : m.edge_vertices(e)) {
          const int d = singular_degree_[u];
          if (d != 0 && d != 2) return false;
        }
      }
      const auto ef = m.edge_faces(e);
      int j = -1, mine = 0;
      for (int q = 0; q < static_cast<int>(ef.size()); ++q) {
        if (wall_[ef[q]] && find_patch(ef[q]) == root) {
          j = q;
          ++mine;
        }
      }
      if (mine != 1) return false;  // the patch meets itself at this arc
      // Cuboid condition: the patch is a whole side of both blocks, i.e. both blocks turn at
      // every boundary arc of the patch.
      if (bent(e, j, true) != 1 || bent(e, j, false) != 1) return false;
    }
  }
  if (options.avoid_self_adjacency && shares_more(b1, b2, root)) return false;
  return merges_into_rectangles(root, b1, b2);
}

void Complex::remove(int root) {
  const TetMesh& m = pm_.mesh;
  const int b1 = find_block(tet_block_[m.halfface_tet(2 * patch_faces_[root][0])]);
  const int b2 = find_block(tet_block_[m.halfface_tet(2 * patch_faces_[root][0] + 1)]);
  const bool keep1 = block_tets_[b1].size() >= block_tets_[b2].size();
  const int keep = keep1 ? b1 : b2, gone = keep1 ? b2 : b1;
  const Transition gone_to_keep = frame_across(root, gone, keep);
  std::vector<int> faces = std::move(patch_faces_[root]);
  patch_faces_[root].clear();
  std::vector<int> edges;
  for (int f : faces) {
    wall_[f] = 0;
    const auto& v = m.face_vertices(f);
    for (int k = 0; k < 3; ++k) edges.push_back(m.find_edge(v[k], v[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  // Merge blocks (smaller tet list into the larger); re-chart the smaller one's frames.
  {
    for (int ob : members_[gone]) block_to_root_[ob] = block_to_root_[ob].then(gone_to_keep);
    members_[keep].insert(members_[keep].end(), members_[gone].begin(), members_[gone].end());
    members_[gone].clear();
  }
  block_parent_[gone] = keep;
  block_tets_[keep].insert(block_tets_[keep].end(), block_tets_[gone].begin(), block_tets_[gone].end());
  block_tets_[gone].clear();
  block_tets_[gone].shrink_to_fit();
  // Boundary arcs of the removed patch that are no longer arcs join the two patches there.
  for (int e : edges) {
    if (is_arc(e)) continue;
    int a = -1, b = -1;
    for (int f : m.edge_faces(e)) {
      if (!wall_[f]) continue;
      (a < 0 ? a : b) = f;
    }
    if (a < 0 || b < 0) continue;
    int ra = find_patch(a), rb = find_patch(b);
    if (ra == rb) continue;
    if (patch_faces_[ra].size() < patch_faces_[rb].size()) std::swap(ra, rb);
    patch_parent_[rb] = ra;
    patch_faces_[ra].insert(patch_faces_[ra].end(), patch_faces_[rb].begin(), patch_faces_[rb].end());
    patch_faces_[rb].clear();
    patch_dist_[ra] = std::min(patch_dist_[ra], patch_dist_[rb]);
    heap_.push({patch_dist_[ra], ra});
  }
}

int Complex::count_removable(const ReduceOptions& options) {
  int n = 0;
  for (int f = 0; f < pm_.mesh.n_faces(); ++f)
    if (wall_[f] && find_patch(f) == f && removable(f, options)) ++n;
  return n;
}

int Complex::reduce(const ReduceOptions& options) {
  const TetMesh& m = pm_.mesh;
  int removed = 0;
  for (int f = 0; f < m.n_faces(); ++f)
    if (wall_[f] && find_patch(f) == f) heap_.push({patch_dist_[f], f});
  while (true) {
    // Farthest-travelled walls first (max-heap on the patch's minimal wall distance).
    while (!heap_.empty()) {
      const auto [d, r] = heap_.top();
      heap_.pop();
      if (find_patch(r) != r || patch_faces_[r].empty() || d != patch_dist_[r]) continue;
      if (!removable(r, options)) continue;
      remove(r);
      ++removed;
    }
    // A patch rejected earlier may have become removable: sweep until nothing changes.
    std::vector<std::pair<double, int>> roots;
    for (int f = 0; f < m.n_faces(); ++f)
      if (wall_[f] && find_patch(f) == f) roots.push_back({patch_dist_[f], f});
    std::sort(roots.begin(), roots.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first > y.first : x.second < y.second;
    });
    bool any = false;
    for (const auto& [d, r] : roots) {
      if (find_patch(r) != r || patch_faces_[r].empty() || !removable(r, options)) continue;
      remove(r);
      ++removed;
      any = true;
    }
    if (!any) break;
  }
  return removed;
}

}  // namespace hexquant::trace
