// SPDX-License-Identifier: MIT
// Edge structure of the snapped map: singular edges (holonomy, boundary creases and folds),
// explicitly aligned edges (features, folds), and branch edges (sanitize.md §5.4).
#include <algorithm>
#include <cmath>

#include "seamless/detail.h"

namespace hexquant::seamless_detail {
namespace {

Rotation halfface_rotation(const Working& w, int h) {
  const Rotation r = Rotation::from_index(w.rotation[h >> 1]);
  return (h & 1) ? r.inverse() : r;
}

int halfface_in(const TetMesh& m, int f, int t) {
  return m.halfface_tet(2 * f) == t ? 2 * f : 2 * f + 1;
}

const Vec3d& corner_d(const TetMesh& m, const Working& w, int t, int v) {
  return w.value_d[4 * static_cast<std::size_t>(t) + m.local_vertex(t, v)];
}

// Outward parametric normal of boundary face f along `axis`, in the chart of its tet: +1 or -1
// (the opposite vertex lies on the inner side).
int outward_sign(const TetMesh& m, const Working& w, int f, int axis) {
  const int t = m.halfface_tet(2 * f);
  const double opposite =
      w.value_d[4 * static_cast<std::size_t>(t) + m.halfface_local(2 * f)][axis];
  double plane = 0;
  for (int v : m.face_vertices(f)) plane += corner_d(m, w, t, v)[axis];
  return opposite > plane / 3 ? -1 : 1;
}

// Rotation mapping the chart of the tet at the other end of boundary edge e's fan into the
// chart of the tet of boundary face f; writes that other boundary face. False if f is not an
// end face of the fan.
bool across_boundary_edge(const TetMesh& m, const Working& w, int e, int f, int& other,
                          Rotation& to_f) {
  const auto tets = m.edge_tets(e);
  const auto faces = m.edge_faces(e);
  Rotation acc = Rotation::identity();  // chart of tets.back() -> chart of tets.front()
  for (std::size_t k = 0; k + 1 < tets.size(); ++k)
    acc = acc * halfface_rotation(w, halfface_in(m, faces[k + 1], tets[k])).inverse();
  if (faces.front() == f) {
    other = faces.back();
    to_f = acc;
  } else if (faces.back() == f) {
    other = faces.front();
    to_f = acc.inverse();
  } else {
    return false;
  }
  return true;
}

// For interior edge e with identity holonomy and exactly two aligned faces f and `other`: the
// rotation mapping the chart of other's tet (halfface_tet(2 other)) into the chart of f's tet.
bool across_sheet_edge(const ParamMesh& pm, const Working& w, const SanitizeOptions& o, int e,
                       int f, int& other, Rotation& to_f) {
  const TetMesh& m = pm.mesh;
  if (m.is_boundary_edge(e)) return false;
  const auto tets = m.edge_tets(e);
  const auto faces = m.edge_faces(e);
  const std::size_t n = tets.size();
  other = -1;
  for (int g : faces) {
    if (g == f || !is_aligned_face(pm, g, o)) continue;
    if (other >= 0) return false;  // a crossing of sheets
    other = g;
  }
  if (other < 0) return false;
  // to_first[k] maps the chart of tets[k] into the chart of tets[0].
  std::vector<Rotation> to_first(n + 1, Rotation::identity());
  for (std::size_t k = 0; k < n; ++k)
    to_first[k + 1] =
        to_first[k] * halfface_rotation(w, halfface_in(m, faces[(k + 1) % n], tets[k])).inverse();
  if (!to_first[n].is_identity()) return false;  // singular: transport depends on the way round
  auto index_of = [&](int t) {
    return static_cast<std::size_t>(std::find(tets.begin(), tets.end(), t) - tets.begin());
  };
  const std::size_t i = index_of(m.halfface_tet(2 * f)), j = index_of(m.halfface_tet(2 * other));
  to_f = to_first[i].inverse() * to_first[j];
  return true;
}

// Frames of the tets of `ball` reachable from tet `base` across decided faces (frame[t]: the
// rotation from the chart of base into the chart of t; -1 unreached; tets outside the ball -2).
// False if the decided faces of the ball are inconsistent (a cycle of them does not close:
// holonomy inside the ball, i.e. a singular edge, so transports depend on the way round).
bool ball_frames(const TetMesh& m, const Working& w, const std::vector<char>& decided,
                 const std::vector<int>& ball, int base, std::vector<int>& frame) {
  for (int t : ball) frame[t] = -1;
  std::vector<int> queue{base};
  frame[base] = Rotation::identity().index();
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int t = queue[q];
    const Rotation ft = Rotation::from_index(frame[t]);
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(t, i);
      const int g = h >> 1, n = m.halfface_tet(h ^ 1);
      if (n < 0 || !decided[g] || frame[n] == -2) continue;
      const int fn = (halfface_rotation(w, h) * ft).index();
      if (frame[n] < 0) {
        frame[n] = fn;
        queue.push_back(n);
      } else if (frame[n] != fn) {
        return false;
      }
    }
  }
  return true;
}

// The charts g of tet t (in the frames of the ball) under which every interior face of t towards
// a tet of known frame gets a rotation that is one of its candidates (pending faces) or its
// decided rotation. Writes the first such g in `first`; returns their number. `same_axes`: all
// of them carry the alignment axes of t's boundary faces onto the same axes of the ball (they
// differ by rotations about the boundary normals only).
int enclosed_charts(const TetMesh& m, const Working& w, const std::vector<char>& decided,
                    const std::vector<int>& frame, const std::vector<int>& pending_index,
                    const std::vector<std::vector<int>>& candidates, int t, int& first,
                    bool& same_axes) {
  int count = 0;
  first = -1;
  same_axes = true;
  std::array<int, 4> first_axes{};
  for (int gi = 0; gi < Rotation::kCount; ++gi) {
    const Rotation g = Rotation::from_index(gi);
    bool fits = true;
    for (int i = 0; i < 4 && fits; ++i) {
      const int h = m.tet_halfface(t, i);
      const int f = h >> 1, n = m.halfface_tet(h ^ 1);
      if (n < 0 || frame[n] < 0) continue;
      // Chart of n -> chart of t is g F_n^-1; the face stores tet(2f) -> tet(2f + 1).
      const Rotation nt = g * Rotation::from_index(frame[n]).inverse();
      const int stored = ((h & 1) ? nt : nt.inverse()).index();
      if (decided[f]) {
        fits = stored == w.rotation[f];
      } else {
        const auto& c = candidates[pending_index[f]];
        fits = std::find(c.begin(), c.end(), stored) != c.end();
      }
    }
    if (!fits) continue;
    // The axis of each boundary face of t, carried into the frames of the ball.
    std::array<int, 4> axes{-1, -1, -1, -1};
    for (int i = 0; i < 4; ++i) {
      const int f = m.tet_face(t, i);
      if (!m.is_boundary_face(f) || w.axis[f] < 0) continue;
      int sign;
      axes[i] = g.inverse().image_of_axis(w.axis[f], sign);
    }
    if (count++ == 0) {
      first = gi;
      first_axes = axes;
    } else if (axes != first_axes) {
      same_axes = false;
    }
  }
  return count;
}

// The tets around f's vertices (one ring).
std::vector<int> one_ring(const TetMesh& m, int f, std::vector<char>& mark) {
  std::vector<int> ball;
  for (int v : m.face_vertices(f))
    for (int t : m.vertex_tets(v))
      if (!mark[t]) mark[t] = 1, ball.push_back(t);
  for (int t : ball) mark[t] = 0;
  return ball;
}

// The tets around the vertices of the tets around f's vertices (two rings).
std::vector<int> two_ring(const TetMesh& m, int f, std::vector<char>& mark) {
  std::vector<int> ball, verts;
  for (int v : m.face_vertices(f))
    for (int t : m.vertex_tets(v))
      for (int u : m.tet(t))
        if (std::find(verts.begin(), verts.end(), u) == verts.end()) verts.push_back(u);
  for (int u : verts)
    for (int t : m.vertex_tets(u))
      if (!mark[t]) mark[t] = 1, ball.push_back(t);
  for (int t : ball) mark[t] = 0;
  return ball;
}

}  // namespace

std::vector<SnapIssue> resolve_rotations(const ParamMesh& pm, Working& w,
                                         const std::vector<SnapIssue>& pending,
                                         const std::vector<std::vector<int>>& candidates) {
  const TetMesh& m = pm.mesh;
  std::vector<char> decided(m.n_faces(), 1);
  for (const SnapIssue& p : pending) decided[p.element] = 0;
  auto identity_holonomy = [&](int e) {
    const auto tets = m.edge_tets(e);
    const auto faces = m.edge_faces(e);
    Rotation acc = Rotation::identity();
    for (std::size_t k = 0; k < tets.size(); ++k)
      acc = acc *
            halfface_rotation(w, halfface_in(m, faces[(k + 1) % faces.size()], tets[k])).inverse();
    return acc.is_identity();
  };
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const int f = pending[i].element;
      if (decided[f]) continue;
      // Interior edges of f whose other faces are all decided.
      std::vector<int> edges;
      const auto& fv = m.face_vertices(f);
      for (int k = 0; k < 3; ++k) {
        const int e = m.find_edge(fv[k], fv[(k + 1) % 3]);
        if (m.is_boundary_edge(e)) continue;
        bool ready = true;
        for (int g : m.edge_faces(e)) ready = ready && (g == f || decided[g]);
        if (ready) edges.push_back(e);
      }
      if (edges.empty()) continue;
      int best = -1, best_votes = -1;
      bool tie = false;
      for (int r : candidates[i]) {
        w.rotation[f] = static_cast<std::int8_t>(r);
        int votes = 0;
        for (int e : edges) votes += identity_holonomy(e);
        if (votes > best_votes) {
          best = r;
          best_votes = votes;
          tie = false;
        } else if (votes == best_votes) {
          tie = true;
        }
      }
      w.rotation[f] = static_cast<std::int8_t>(best);
      if (!tie && best_votes > 0) {
        decided[f] = 1;
        progress = true;
      }
    }
  }
  // Clusters of needle faces (noise larger than the faces: the other faces around their edges
  // are undecided too) are decided by the chart consistency around their vertices: a face takes
  // the rotation that the decided faces transport around each of its vertices whose star has no
  // holonomy (star_transport), when every such vertex gives the same candidate; otherwise it
  // stays undecided and is reported.
  std::vector<int> frame(m.n_tets(), -2), pending_index(m.n_faces(), -1);
  std::vector<char> mark(m.n_tets(), 0);
  for (std::size_t i = 0; i < pending.size(); ++i)
    pending_index[pending[i].element] = static_cast<int>(i);
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const int f = pending[i].element;
      if (decided[f]) continue;
      std::vector<int> ball = two_ring(m, f, mark);
      // From the side of f that reaches more of the ball; the other side either is reached (the
      // transport decides f) or is enclosed by undecided faces: then its chart is the unique one
      // that fits all its faces towards reached tets, or, if it has no boundary face (its chart
      // is then only a gauge: every choice describes the same map), the first that fits.
      int decided_as = -1;
      for (int side = 0; side < 2 && decided_as < 0; ++side) {
        const int base = m.halfface_tet(2 * f + side), other = m.halfface_tet(2 * f + 1 - side);
        if (!ball_frames(m, w, decided, ball, base, frame)) {
          // Holonomy in the two rings: the stars of f's vertices alone.
          for (int t : ball) frame[t] = -2;
          ball = one_ring(m, f, mark);
          if (!ball_frames(m, w, decided, ball, base, frame)) break;
        }
        if (frame[other] >= 0) {
          const Rotation r = Rotation::from_index(frame[other]);  // base -> other
          const int stored = (side == 0 ? r : r.inverse()).index();
          const auto& c = candidates[i];
          if (std::find(c.begin(), c.end(), stored) != c.end()) decided_as = stored;
          break;
        }
        int g = -1;
        bool same_axes = true;
        const int fits =
            enclosed_charts(m, w, decided, frame, pending_index, candidates, other, g, same_axes);
        if (fits >= 1 && same_axes) {
          frame[other] = g;
          const Rotation r = Rotation::from_index(g);
          decided_as = (side == 0 ? r : r.inverse()).index();
        }
      }
      for (int t : ball) frame[t] = -2;
      if (decided_as < 0) continue;
      w.rotation[f] = static_cast<std::int8_t>(decided_as);
      decided[f] = 1;
      progress = true;
    }
  }
  std::vector<SnapIssue> unresolved;
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (decided[pending[i].element]) continue;
    unresolved.push_back(pending[i]);
    w.rotation[pending[i].element] = static_cast<std::int8_t>(candidates[i].front());
  }
  return unresolved;
}

std::vector<SnapIssue> resolve_alignments(const ParamMesh& pm, Working& w,
                                          const std::vector<SnapIssue>& pending,
                                          const std::vector<std::array<double, 3>>& var,
                                          const SanitizeOptions& o) {
  const TetMesh& m = pm.mesh;
  std::vector<char> decided(m.n_faces(), 1);
  for (const SnapIssue& p : pending) decided[p.element] = 0;
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const int f = pending[i].element;
      if (decided[f]) continue;
      std::array<int, 3> votes{0, 0, 0};
      const auto& fv = m.face_vertices(f);
      for (int k = 0; k < 3; ++k) {
        const int e = m.find_edge(fv[k], fv[(k + 1) % 3]);
        int g;
        Rotation to_f;
        const bool boundary = m.is_boundary_face(f);
        if (boundary ? !m.is_boundary_edge(e) || !across_boundary_edge(m, w, e, f, g, to_f)
                     : !across_sheet_edge(pm, w, o, e, f, g, to_f))
          continue;
        if (!decided[g] || w.axis[g] < 0) continue;
        int sign;
        const int slot = to_f.image_of_axis(w.axis[g], sign);
        if (!(var[i][slot] <= w.tolerance(o.snap_tolerance, pending[i].scale))) continue;
        if (boundary && sign * outward_sign(m, w, g, w.axis[g]) != outward_sign(m, w, f, slot))
          continue;
        ++votes[slot];  // g lies on the same plane as f would with axis `slot`
      }
      int best = -1;
      for (int c = 0; c < 3; ++c) {
        if (votes[c] > 0 && (best < 0 || votes[c] > votes[best] ||
                             (votes[c] == votes[best] && var[i][c] < var[i][best])))
          best = c;
      }
      if (best >= 0) {
        w.axis[f] = static_cast<std::int8_t>(best);
        decided[f] = 1;
        progress = true;
      }
    }
  }
  std::vector<SnapIssue> unresolved;
  for (const SnapIssue& p : pending)
    if (!decided[p.element]) unresolved.push_back(p);
  return unresolved;
}

bool edge_alignment(const ParamMesh& pm, const Working& w, int e, const SanitizeOptions& o,
                    EdgeAlignment& out, SnapIssue& issue) {
  const TetMesh& m = pm.mesh;
  const int t = m.edge_tets(e)[0];
  const auto& ev = m.edge_vertices(e);
  const Vec3d d = corner_d(m, w, t, ev[1]) - corner_d(m, w, t, ev[0]);
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (std::fabs(d[c]) > std::fabs(d[axis])) axis = c;
  double off = 0;
  for (int c = 0; c < 3; ++c)
    if (c != axis) off += d[c] * d[c];
  off = std::sqrt(off);
  out = {e, t, axis};
  issue = {SnapIssue::Kind::FeatureEdge, e, off, 0, norm(d), w.floor};
  return off <= w.tolerance(o.snap_tolerance, norm(d)) && norm(d) > 0;
}

EdgeStructure classify_edges(const ParamMesh& pm, const Working& w, const SanitizeOptions& o) {
  const TetMesh& m = pm.mesh;
  EdgeStructure es;
  es.singular.assign(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto tets = m.edge_tets(e);
    const auto faces = m.edge_faces(e);
    const int n = static_cast<int>(tets.size());
    bool needs_constraint = pm.has_features && pm.feature_edge[e];
    // acc maps the chart of the current tet into the chart of tets[0].
    Rotation acc = Rotation::identity();
    if (!m.is_boundary_edge(e)) {
      for (int k = 0; k < n; ++k) {
        const int f_exit = faces[(k + 1) % faces.size()];
        acc = acc * halfface_rotation(w, halfface_in(m, f_exit, tets[k])).inverse();
      }
      es.singular[e] = !acc.is_identity();
    } else {
      for (int k = 0; k + 1 < n; ++k)
        acc = acc * halfface_rotation(w, halfface_in(m, faces[k + 1], tets[k])).inverse();
      const int f0 = faces.front(), f1 = faces.back();
      int sign;
      const int slot = acc.image_of_axis(w.axis[f1], sign);
      if (slot != w.axis[f0]) {
        es.singular[e] = 1;  // crease: two aligned planes meet along the edge
      } else if (sign * outward_sign(m, w, f1, w.axis[f1]) != outward_sign(m, w, f0, w.axis[f0])) {
        es.singular[e] = 1;  // fold (full turn): one plane only, so align the edge explicitly
        needs_constraint = true;
      }
    }
    if (needs_constraint) {
      EdgeAlignment a;
      SnapIssue issue;
      if (edge_alignment(pm, w, e, o, a, issue)) {
        es.constraints.push_back(a);
      } else {
        es.issues.push_back(issue);
      }
    }
  }
  return es;
}

void count_branches(const ParamMesh& pm, const SystemSolution& s, const EdgeStructure& es,
                    int& branch_edges, int& branches) {
  const TetMesh& m = pm.mesh;
  std::vector<char> branch(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    bool b = es.singular[e] || (pm.has_features && pm.feature_edge[e]);
    if (!b) {
      int count = 0;
      std::pair<int, int> label[2];
      for (int f : m.edge_faces(e)) {
        const int cs = s.face_cut_sheet[f], pl = s.face_plane[f];
        if (cs < 0 && pl < 0) continue;
        if (count < 2) label[count] = {cs, pl};  // a face can be both cut and aligned
        ++count;
      }
      b = count == 1 || count > 2 || (count == 2 && label[0] != label[1]);
    }
    branch[e] = b;
  }
  // Chains: branch edges joined at vertices with exactly two branch edges.
  std::vector<int> degree(m.n_vertices(), 0);
  branch_edges = 0;
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!branch[e]) continue;
    ++branch_edges;
    for (int v : m.edge_vertices(e)) ++degree[v];
  }
  std::vector<int> parent(m.n_edges());
  for (int e = 0; e < m.n_edges(); ++e) parent[e] = e;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<int> seen_at(m.n_vertices(), -1);
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!branch[e]) continue;
    for (int v : m.edge_vertices(e)) {
      if (degree[v] != 2) continue;
      if (seen_at[v] < 0) {
        seen_at[v] = e;
      } else {
        const int a = find(seen_at[v]), b = find(e);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  branches = 0;
  for (int e = 0; e < m.n_edges(); ++e) branches += branch[e] && find(e) == e;
}

}  // namespace hexquant::seamless_detail
