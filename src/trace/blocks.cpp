// SPDX-License-Identifier: MIT
// Snapshots of the refined mesh and block discovery with the exact cuboid check (mc.md §5.1-5.3).
#include "trace/blocks.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "core/predicates.h"

namespace hexquant::trace {

FaceTransitions FaceTransitions::from_analysis(const ParamMesh& pm, const ParamAnalysis& pa) {
  FaceTransitions ft;
  ft.id.assign(pm.mesh.n_faces(), 0);
  std::vector<int> faces;
  faces.reserve(pa.transitions.size());
  for (const auto& [f, t] : pa.transitions) faces.push_back(f);
  std::sort(faces.begin(), faces.end());
  for (int f : faces) {
    const Transition& t = pa.transitions.at(f);
    ft.id[f] = static_cast<int>(ft.table.size());
    ft.table.push_back(t);
    ft.table.push_back(t.inverse());
  }
  return ft;
}

Result<Snapshot> make_snapshot(RefineMesh& rm, const ParamMesh& input) {
  Snapshot s;
  std::vector<int> vmap(rm.n_vertices(), -1);
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
  tets.reserve(rm.n_alive_tets());
  chart.reserve(4 * static_cast<std::size_t>(rm.n_alive_tets()));
  for (int t = 0; t < rm.n_tets(); ++t) {
    if (!rm.alive(t)) continue;
    Tet tv;
    for (int i = 0; i < 4; ++i) {
      const int v = rm.tet(t)[i];
      if (vmap[v] < 0) {
        vmap[v] = static_cast<int>(s.refine_vertex.size());
        s.refine_vertex.push_back(v);
      }
      tv[i] = vmap[v];
      chart.push_back(rm.take_param(t, i));
    }
    tets.push_back(tv);
    s.refine_tet.push_back(t);
  }
  std::vector<Vec3d> pos(s.refine_vertex.size());
  for (std::size_t v = 0; v < pos.size(); ++v) pos[v] = rm.position(s.refine_vertex[v]);
  auto pm = make_param_mesh(std::move(pos), std::move(tets), std::move(chart));
  if (!pm) {
    Error e = pm.error();
    e.code = ErrorCode::StageFailed;
    e.message = "trace: refined mesh is broken: " + e.message;
    return e;
  }
  s.pm = std::move(pm).value();
  s.pm.source = input.source;
  s.pm.rational_tokens = true;
  s.pm.has_walls = true;
  const TetMesh& m = s.pm.mesh;
  s.transitions.table = rm.transition_table();
  s.transitions.id.assign(m.n_faces(), 0);
  s.pm.has_features = input.has_features;
  for (int t = 0; t < m.n_tets(); ++t) {
    const int rt = s.refine_tet[t];
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(t, i), f = h >> 1;
      if (rm.is_wall(rt, i)) {
        s.pm.wall_face[f] = 1;
        s.pm.wall_distance[f] = rm.wall_distance(rt, i);
      }
      if (s.pm.has_features && (rm.face_flags(rt, i) & kFeature)) s.pm.feature_face[f] = 1;
      if ((h & 1) == 0) s.transitions.id[f] = rm.transition_id(rt, i);
    }
  }
  s.special.assign(m.n_edges(), 0);
  s.boundary_edge.assign(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    const int a = s.refine_vertex[m.edge_vertices(e)[0]];
    const int b = s.refine_vertex[m.edge_vertices(e)[1]];
    s.special[e] = static_cast<std::int8_t>(rm.special_edge(a, b));
    s.boundary_edge[e] = m.is_boundary_edge(e) ? 1 : 0;
    if (s.pm.has_features && rm.is_feature_edge(a, b)) s.pm.feature_edge[e] = 1;
  }
  if (s.pm.has_features) {
    for (int v = 0; v < m.n_vertices(); ++v)
      s.pm.feature_vertex[v] = rm.is_feature_vertex(s.refine_vertex[v]) ? 1 : 0;
  }
  return s;
}

void restore_charts(RefineMesh& rm, const Snapshot& snap) {
  for (int t = 0; t < snap.pm.mesh.n_tets(); ++t)
    for (int i = 0; i < 4; ++i) rm.restore_param(snap.refine_tet[t], i, snap.pm.param(t, i));
}

int normal_dir(const ParamMesh& pm, int t, int i) {
  const Vec3Q& p0 = pm.param(t, (i + 1) % 4);
  const Vec3Q& p1 = pm.param(t, (i + 2) % 4);
  const Vec3Q& p2 = pm.param(t, (i + 3) % 4);
  int axis = -1, n = 0;
  for (int c = 0; c < 3; ++c) {
    if (p0[c] == p1[c] && p1[c] == p2[c]) {
      axis = c;
      ++n;
    }
  }
  if (n != 1) return -1;
  const int s = cmp(p0[axis], pm.param(t, i)[axis]);  // outward: away from the opposite vertex
  return 2 * axis + (s > 0 ? 0 : 1);
}

int rotate_dir(Rotation r, int d) {
  int sg = 1;
  const int slot = r.image_of_axis(d >> 1, sg);
  const bool neg = ((d & 1) != 0) != (sg < 0);
  return 2 * slot + (neg ? 1 : 0);
}

int Blocks::toroidal() const {
  int n = 0;
  for (const auto& b : blocks) n += b.toroidal;
  return n;
}
int Blocks::self_adjacent() const {
  int n = 0;
  for (const auto& b : blocks) n += b.self_adjacent;
  return n;
}
int Blocks::non_cuboid() const {
  int n = 0;
  for (const auto& b : blocks) n += !b.toroidal && !b.cuboid;
  return n;
}

namespace {

void add_axis(std::vector<int>& axes, int a) {
  if (std::find(axes.begin(), axes.end(), a) == axes.end()) axes.push_back(a);
}

void check_cuboid(const ParamMesh& pm, const std::vector<char>& wall, Blocks& bl, int b) {
  BlockInfo& info = bl.blocks[b];
  const TetMesh& m = pm.mesh;
  bool first = true;
  Rational vol6 = 0;
  Vec3Q moved;
  for (int t : info.tets) {
    for (int i = 0; i < 4; ++i) {
      if (!bl.identity_frame(t)) moved = bl.to_block(t).apply(pm.param(t, i));
      const Vec3Q& p = bl.identity_frame(t) ? pm.param(t, i) : moved;
      for (int c = 0; c < 3; ++c) {
        if (first || p[c] < info.lo[c]) info.lo[c] = p[c];
        if (first || p[c] > info.hi[c]) info.hi[c] = p[c];
      }
      first = false;
    }
    vol6 += det3(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
  }
  for (int c = 0; c < 3; ++c) {
    if (!(info.lo[c] < info.hi[c])) {
      info.problem = "empty box";
      return;
    }
  }
  const Rational box6 = 6 * (info.hi[0] - info.lo[0]) * (info.hi[1] - info.lo[1]) *
                        (info.hi[2] - info.lo[2]);
  if (vol6 != box6) {
    info.problem = "volume " + to_string(Rational(vol6 / 6)) + " != box volume " +
                   to_string(Rational(box6 / 6));
    return;
  }
  for (int t : info.tets) {
    const Transition& T = bl.to_block(t);
    for (int i = 0; i < 4; ++i) {
      if (!wall[m.tet_face(t, i)]) continue;
      const int d = normal_dir(pm, t, i);
      if (d < 0) {
        info.problem = "wall face of tet " + std::to_string(t) + " not on an iso-plane";
        return;
      }
      const int db = rotate_dir(T.rotation, d);
      const int axis = db >> 1;
      // Coordinate `axis` of the block frame is read from source axis T.rotation.axis(axis).
      const Rational& src = pm.param(t, (i + 1) % 4)[T.rotation.axis(axis)];
      const Rational& want = (db & 1) ? info.lo[axis] : info.hi[axis];
      const bool on_side = bl.identity_frame(t)
                               ? src == want
                               : (T.rotation.sign(axis) > 0 ? Rational(src + T.translation[axis])
                                                            : Rational(T.translation[axis] - src)) == want;
      if (!on_side) {
        info.problem = "wall face of tet " + std::to_string(t) + " inside the box";
        return;
      }
    }
  }
  info.cuboid = true;
}

}  // namespace

Blocks discover_blocks(const ParamMesh& pm, const std::vector<char>& wall,
                       const FaceTransitions& tr, bool check_cuboids) {
  const TetMesh& m = pm.mesh;
  const int n = m.n_tets();
  Blocks bl;
  bl.block_of.assign(n, -1);
  bl.frame_id.assign(n, -1);
  std::vector<int> queue;
  for (int root = 0; root < n; ++root) {
    if (bl.block_of[root] >= 0) continue;
    const int b = static_cast<int>(bl.blocks.size());
    bl.blocks.emplace_back();
    BlockInfo& info = bl.blocks.back();
    bl.block_of[root] = b;
    queue.assign(1, root);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int x = queue[q];
      info.tets.push_back(x);
      for (int i = 0; i < 4; ++i) {
        const int h = m.tet_halfface(x, i);
        if (wall[h >> 1]) continue;
        const int y = m.halfface_tet(h ^ 1);
        if (y < 0) continue;
        const bool step_id = tr.id[h >> 1] < 2;
        bool same = true;
        Transition cand;  // chart of y -> chart of x -> block frame (unless step_id)
        if (step_id) {
          // y's frame is x's frame: share it (no copy).
          if (bl.block_of[y] < 0) {
            bl.block_of[y] = b;
            bl.frame_id[y] = bl.frame_id[x];
            queue.push_back(y);
            continue;
          }
          same = bl.frame_id[y] == bl.frame_id[x] || bl.to_block(y) == bl.to_block(x);
        } else {
          cand = tr.of_halfface(h ^ 1).then(bl.to_block(x));
          const bool cand_id = cand.is_identity();
          if (bl.block_of[y] < 0) {
            bl.block_of[y] = b;
            if (!cand_id) {
              bl.frame_id[y] = static_cast<int>(bl.frames.size());
              bl.frames.push_back(std::move(cand));
            }
            queue.push_back(y);
            continue;
          }
          same = cand_id ? bl.identity_frame(y) : cand == bl.to_block(y);
        }
        if (!same && !info.toroidal) {
          info.toroidal = true;
          const Transition& cx = step_id ? bl.to_block(x) : cand;
          const Transition h_loop = cx.inverse().then(bl.to_block(y));
          if (h_loop.rotation.is_identity()) {
            for (int c = 0; c < 3 && info.torus_axis < 0; ++c)
              if (sgn(h_loop.translation[c]) != 0) info.torus_axis = c;
          }
        }
      }
    }
  }
  for (int b = 0; b < static_cast<int>(bl.blocks.size()); ++b) {
    if (check_cuboids && !bl.blocks[b].toroidal) check_cuboid(pm, wall, bl, b);
  }

  // Self-adjacency across faces.
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!wall[f] || m.is_boundary_face(f)) continue;
    const int t0 = m.halfface_tet(2 * f), t1 = m.halfface_tet(2 * f + 1);
    const int b = bl.block_of[t0];
    if (b != bl.block_of[t1]) continue;
    BlockInfo& info = bl.blocks[b];
    info.self_adjacent = true;
    const int d = normal_dir(pm, t0, m.halfface_local(2 * f));
    if (d >= 0) add_axis(info.self_axes, rotate_dir(bl.to_block(t0).rotation, d) >> 1);
  }
  // Across edges: the same block in two sectors of the edge.
  std::vector<int> sector_block, sorted;
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto tets = m.edge_tets(e);
    const auto faces = m.edge_faces(e);
    const bool closed = faces.size() == tets.size();
    sector_block.clear();
    for (std::size_t j = 0; j < tets.size(); ++j) {
      const bool cut = j == 0 || wall[faces[j]];
      if (cut) sector_block.push_back(bl.block_of[tets[j]]);
    }
    // A closed ring whose first face is not a wall: the last sector continues into the first.
    if (closed && !wall[faces[0]] && sector_block.size() > 1) sector_block.pop_back();
    if (sector_block.size() < 2) continue;
    sorted.assign(sector_block.begin(), sector_block.end());
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t j = 1; j < sorted.size(); ++j) {
      if (sorted[j] != sorted[j - 1]) continue;
      BlockInfo& info = bl.blocks[sorted[j]];
      info.self_adjacent = true;
      // Split planes containing the edge direction: the two axes orthogonal to it.
      const int t = tets[0];
      const auto& ev = m.edge_vertices(e);
      const Vec3Q& pa = pm.param_of(t, ev[0]);
      const Vec3Q& pb = pm.param_of(t, ev[1]);
      for (int c = 0; c < 3; ++c) {
        if (pa[c] != pb[c]) continue;
        add_axis(info.self_axes, rotate_dir(bl.to_block(t).rotation, 2 * c) >> 1);
      }
    }
  }
  // Across vertices: the same block in two face-connected components around the vertex.
  std::vector<int> comp;
  std::vector<std::array<int, 2>> pairs;
  for (int v = 0; v < m.n_vertices(); ++v) {
    const auto vt = m.vertex_tets(v);
    const int k = static_cast<int>(vt.size());
    comp.resize(k);
    std::iota(comp.begin(), comp.end(), 0);
    auto find = [&](int x) {
      while (comp[x] != x) x = comp[x] = comp[comp[x]];
      return x;
    };
    for (int a = 0; a < k; ++a) {
      const int t = vt[a];
      for (int i = 0; i < 4; ++i) {
        if (m.tet(t)[i] == v) continue;
        const int h = m.tet_halfface(t, i);
        if (wall[h >> 1]) continue;
        const int y = m.halfface_tet(h ^ 1);
        if (y < 0) continue;
        const auto it = std::lower_bound(vt.begin(), vt.end(), y);  // vertex_tets is sorted
        if (it != vt.end() && *it == y) comp[find(a)] = find(static_cast<int>(it - vt.begin()));
      }
    }
    pairs.clear();
    for (int a = 0; a < k; ++a) pairs.push_back({bl.block_of[vt[a]], find(a)});
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (std::size_t j = 1; j < pairs.size(); ++j) {
      if (pairs[j][0] != pairs[j - 1][0]) continue;
      BlockInfo& info = bl.blocks[pairs[j][0]];
      info.self_adjacent = true;
      for (int ax = 0; ax < 3; ++ax) add_axis(info.self_axes, ax);
    }
  }
  return bl;
}

}  // namespace hexquant::trace
