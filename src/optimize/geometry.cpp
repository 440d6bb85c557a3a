// SPDX-License-Identifier: MIT
// One optimization round in reduced variables (hexopt.md §3.1, §4), flip-free snapping (§4) and
// the revert closure that keeps every hex's status (§5, "every hex keeps the strongest status it
// has reached").
#include "optimize/geometry.h"

#include <algorithm>
#include <cmath>

#include "core/predicates.h"

namespace hexquant::optimize_detail {
namespace {

// Verdict's corner tets (apex; u-, v-, w-neighbour).
constexpr int kCornerTets[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                   {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
// Edges of each local direction (u, v, w) in VTK order.
constexpr int kAxisEdges[3][4][2] = {{{0, 1}, {3, 2}, {4, 5}, {7, 6}},
                                     {{0, 3}, {1, 2}, {4, 7}, {5, 6}},
                                     {{0, 4}, {1, 5}, {2, 6}, {3, 7}}};

/// Orthonormal tangent basis of the entity vertex v is constrained to, at position p: the
/// columns of T (x = p + T y).
int tangent_frame(const Workspace& ws, int v, const Vec3d& p, Vec3d t[3]) {
  const VertexClass& c = ws.cls[v];
  if (c.kind == VertexKind::Interior) {
    t[0] = {1, 0, 0};
    t[1] = {0, 1, 0};
    t[2] = {0, 0, 1};
    return 3;
  }
  if (c.kind == VertexKind::Feature) {
    const ClosestPoint cp = ws.proj.on_curve(c.curve, p);
    t[0] = ws.proj.curve_direction(cp.triangle);
    return 1;
  }
  if (c.kind == VertexKind::Surface) {
    const ClosestPoint cp = ws.proj.on_patch(c.patch, p);
    const Vec3d n = ws.proj.triangle_normal(cp.triangle);
    // Any unit vector orthogonal to n, then n x it.
    const Vec3d a = std::fabs(n[0]) < 0.6 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
    Vec3d u = cross(n, a);
    u = (1.0 / norm(u)) * u;
    t[0] = u;
    t[1] = cross(n, u);
    return 2;
  }
  return 0;
}

/// Inverse of the target edge matrix of tet i of a hex: the sub-tet of a box with the hex's mean
/// edge lengths per local direction (hexopt.md §3.1 "target element", anisotropic).
std::array<double, 9> target_inverse(const Hex& x, int i) {
  double len[3];
  for (int a = 0; a < 3; ++a) {
    len[a] = 0;
    for (const auto& e : kAxisEdges[a]) len[a] += 0.25 * norm(x[e[1]] - x[e[0]]);
    if (!(len[a] > 0)) len[a] = 1e-300;
  }
  const std::array<double, 9> e = hex_tet_reference(i);  // columns, unit cube
  // M = diag(len) E; inverse = E^-1 diag(1/len).
  const double a = e[0], b = e[3], c = e[6], d = e[1], f = e[4], g = e[7], h = e[2], k = e[5],
               l = e[8];  // row-major view: M(r, col) = e[3 col + r]
  const double det = a * (f * l - g * k) - b * (d * l - g * h) + c * (d * k - f * h);
  // Inverse of E (row-major), then scale columns by 1/len.
  const double inv[3][3] = {{(f * l - g * k) / det, (c * k - b * l) / det, (b * g - c * f) / det},
                            {(g * h - d * l) / det, (a * l - c * h) / det, (c * d - a * g) / det},
                            {(d * k - f * h) / det, (b * h - a * k) / det, (a * f - b * d) / det}};
  std::array<double, 9> out;  // column-major of inv * diag(1/len)
  for (int col = 0; col < 3; ++col)
    for (int r = 0; r < 3; ++r) out[3 * col + r] = inv[r][col] / len[col];
  return out;
}

bool corners_positive_at(const HexMesh& m, int h) {
  return corners_positive(hex_corners(m, h));
}

}  // namespace

double hex_sj(const Workspace& ws, int h) {
  return scaled_jacobian(hex_corners(ws.mesh, h));
}

double total_hex_volume(const HexMesh& m) {
  double s = 0;
  for (int h = 0; h < m.n_hexes(); ++h) s += hex_volume(hex_corners(m, h));
  return s;
}

double hex_volume_around(const Workspace& ws, int v) {
  double s = 0;
  for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
    s += hex_volume(hex_corners(ws.mesh, *it));
  return s;
}

std::vector<int> free_vertices_around(const Workspace& ws, const std::vector<int>& seed_hexes,
                                      int rings) {
  const int nv = ws.mesh.n_vertices();
  std::vector<char> in(nv, 0);
  std::vector<int> frontier;
  for (int h : seed_hexes)
    for (int v : ws.mesh.hexes[h])
      if (!in[v]) {
        in[v] = 1;
        frontier.push_back(v);
      }
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int v : frontier)
      for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
        for (int w : ws.mesh.hexes[*it])
          if (!in[w]) {
            in[w] = 1;
            next.push_back(w);
          }
    frontier.swap(next);
  }
  std::vector<int> out;
  for (int v = 0; v < nv; ++v)
    if (in[v] && ws.movable(v)) out.push_back(v);
  return out;
}

std::vector<int> hexes_touching(const Workspace& ws, const std::vector<int>& free) {
  std::vector<int> out;
  for (int v : free)
    for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it) out.push_back(*it);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

template <typename T>
void size_scratch(std::vector<T>& v, int n, T fill) {
  if (static_cast<int>(v.size()) != n) v.assign(n, fill);
}

/// The revert closure with the previous positions and the floors as functions: prev(v) is the
/// position to restore (nullptr: v did not move), floor(h) the status hex h must keep. Costs in
/// proportion to the hexes visited (the queue marks are the workspace's scratch).
template <typename Prev, typename Floor>
int revert_closure_with(Workspace& ws, const Prev& prev, const Floor& floor,
                        std::vector<int> hexes) {
  int restored = 0;
  std::vector<char>& queued = ws.hex_mark;
  size_scratch(queued, ws.mesh.n_hexes(), char{0});
  for (int h : hexes) queued[h] = 1;
  while (!hexes.empty()) {
    std::vector<int> next;
    for (int h : hexes) queued[h] = 0;
    for (int h : hexes) {
      ws.status[h] = hex_status_of(hex_corners(ws.mesh, h), ws.options.certificate_depth);
      if (ws.status[h] >= floor(h)) continue;
      for (int v : ws.mesh.hexes[h]) {
        const Vec3d* p = prev(v);
        if (p == nullptr || ws.mesh.vertices[v] == *p) continue;
        ws.mesh.vertices[v] = *p;
        ++restored;
        for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
          if (!queued[*it]) {
            queued[*it] = 1;
            next.push_back(*it);
          }
      }
    }
    hexes.swap(next);
  }
  ws.report.reverted_vertices += restored;
  return restored;
}

}  // namespace

int revert_closure(Workspace& ws, const HexMesh& prev, const std::vector<std::int8_t>& floor,
                   std::vector<int> hexes) {
  return revert_closure_with(
      ws, [&](int v) { return &prev.vertices[v]; }, [&](int h) { return floor[h]; },
      std::move(hexes));
}

void snap_vertices(Workspace& ws, const std::vector<int>& verts, const std::vector<Vec3d>& before) {
  for (std::size_t i = 0; i < verts.size(); ++i) {
    const int v = verts[i];
    const VertexClass& c = ws.cls[v];
    if (c.kind != VertexKind::Surface && c.kind != VertexKind::Feature) continue;
    const Vec3d x_new = ws.mesh.vertices[v], x_old = before[i];
    // Guard: incident hexes that are corner-positive before snapping stay so.
    std::vector<int> guard;
    for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
      if (corners_positive_at(ws.mesh, *it)) guard.push_back(*it);
    bool placed = false;
    double alpha = 1;
    for (int k = 0; k <= 10 && !placed; ++k, alpha *= 0.5) {
      const Vec3d target = (1 - alpha) * x_old + alpha * x_new;
      ws.mesh.vertices[v] = project(ws.proj, c, target).point;
      placed = std::all_of(guard.begin(), guard.end(),
                           [&](int h) { return corners_positive_at(ws.mesh, h); });
      if (placed && k > 0) ++ws.report.snaps_backtracked;
    }
    if (!placed) {
      ws.mesh.vertices[v] = x_old;
      ++ws.report.snaps_refused;
    }
  }
}

namespace {

/// One linearization: the affine map x = c + L y at the current positions (y = 0; tangent frames
/// at the current footpoints), the simplices of `hexes`, one untangle() call, and the new
/// positions (boundary vertices still in their tangent planes). Returns the moved vertices.
std::vector<int> linearized_untangle(Workspace& ws, const std::vector<int>& free,
                                     const std::vector<int>& hexes, const RoundBudget& budget,
                                     UntangleReport& rep) {
  // Local points: the corners of `hexes` (every free vertex is one), numbered in order of
  // appearance; everything else is outside this problem. x = c + L y over these points only.
  std::vector<int>& slot = ws.vertex_slot;
  size_scratch(slot, ws.mesh.n_vertices(), -1);
  std::vector<int> points;
  for (int h : hexes)
    for (int v : ws.mesh.hexes[h])
      if (slot[v] < 0) {
        slot[v] = static_cast<int>(points.size());
        points.push_back(v);
      }
  const int np = static_cast<int>(points.size());
  AffineMap map;
  map.constant.resize(3 * static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 3; ++k) map.constant[3 * p + k] = ws.mesh.vertices[points[p]][k];
  std::vector<int> first(np, -1), count(np, 0);
  std::vector<std::array<Vec3d, 3>> frame(np);
  int n = 0;
  for (int v : free) {
    Vec3d t[3];
    const int d = tangent_frame(ws, v, ws.mesh.vertices[v], t);
    if (d == 0) continue;
    const int p = slot[v];
    first[p] = n;
    count[p] = d;
    for (int i = 0; i < d; ++i) frame[p][i] = t[i];
    n += d;
  }
  map.n_unknowns = n;
  map.row_begin.assign(3 * static_cast<std::size_t>(np) + 1, 0);
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 3; ++k) {
      const std::size_t r = 3 * static_cast<std::size_t>(p) + k;
      map.row_begin[r] = map.col.size();
      for (int i = 0; i < count[p]; ++i) {
        if (frame[p][i][k] == 0) continue;
        map.col.push_back(first[p] + i);
        map.coef.push_back(frame[p][i][k]);
      }
    }
  map.row_begin[3 * static_cast<std::size_t>(np)] = map.col.size();
  // Simplices: the corner tets of every hex touching a free vertex, or its 58 tets.
  SimplexSet set;
  for (int h : hexes) {
    const Hex x = hex_corners(ws.mesh, h);
    const int nt = ws.use58[h] ? 58 : 8;
    for (int i = 0; i < nt; ++i) {
      const auto& t = hex_tets58()[i];
      set.tets.push_back({slot[ws.mesh.hexes[h][t[0]]], slot[ws.mesh.hexes[h][t[1]]],
                          slot[ws.mesh.hexes[h][t[2]]], slot[ws.mesh.hexes[h][t[3]]]});
      set.ref_inv.push_back(target_inverse(x, i));
      set.weight.push_back(8.0 / nt);
    }
  }
  std::vector<double> y(n, 0.0);
  UntangleOptions uo;
  uo.improve_after_untangled = budget.improve;
  uo.stall_rounds = budget.stall_rounds;
  uo.max_outer = budget.max_outer;
  uo.time_limit_seconds = std::max(1.0, std::min(60.0, ws.time_left()));
  uo.logger = ws.options.logger;
  rep = untangle(set, map, y, uo);
  ++ws.report.untangle_calls;
  ws.report.newton_iterations += rep.newton_iterations;
  ws.report.eps_schedule.insert(ws.report.eps_schedule.end(), rep.eps_schedule.begin(),
                                rep.eps_schedule.end());
  std::vector<int> moved;
  for (int v : free) {
    const int q = slot[v];
    if (count[q] == 0) continue;
    Vec3d p = ws.mesh.vertices[v];
    for (int i = 0; i < count[q]; ++i) p += y[first[q] + i] * frame[q][i];
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
    ws.mesh.vertices[v] = p;
    moved.push_back(v);
  }
  for (int v : points) slot[v] = -1;
  return moved;
}

}  // namespace

UntangleReport optimize_round(Workspace& ws, const std::vector<int>& free,
                              const RoundBudget& budget) {
  // Only the free vertices move and only the hexes touching them change status: the snapshot is
  // theirs (not a copy of the mesh), so a round costs in proportion to its free set.
  std::vector<Vec3d> start(free.size());
  for (std::size_t i = 0; i < free.size(); ++i) start[i] = ws.mesh.vertices[free[i]];
  const std::vector<int> hexes = hexes_touching(ws, free);
  std::vector<std::int8_t> floor(hexes.size());
  for (std::size_t i = 0; i < hexes.size(); ++i) floor[i] = ws.status[hexes[i]];
  // The tangent planes are a linearization: on a curved surface the projection back onto it can
  // fold what the untangler unfolded. Re-linearize at the projected positions and untangle again
  // (a few times, while some hex is not corner-positive); the last projection is flip-free
  // (snap_vertices) and the revert closure restores whatever ended below its status.
  constexpr int kLinearizations = 4;
  UntangleReport rep;
  for (int it = 0; it < kLinearizations; ++it) {
    std::vector<Vec3d> before(free.size());
    for (std::size_t i = 0; i < free.size(); ++i) before[i] = ws.mesh.vertices[free[i]];
    const std::vector<int> moved = linearized_untangle(ws, free, hexes, budget, rep);
    if (it + 1 == kLinearizations) {
      // moved is a subsequence of free: its positions before, in its order.
      std::vector<Vec3d> moved_before;
      moved_before.reserve(moved.size());
      for (std::size_t i = 0, j = 0; i < moved.size(); ++i) {
        while (free[j] != moved[i]) ++j;
        moved_before.push_back(before[j]);
      }
      snap_vertices(ws, moved, moved_before);
      break;
    }
    for (int v : moved)
      if (ws.cls[v].kind == VertexKind::Surface || ws.cls[v].kind == VertexKind::Feature)
        ws.mesh.vertices[v] = project(ws.proj, ws.cls[v], ws.mesh.vertices[v]).point;
    bool all_positive = true;
    for (int h : hexes) all_positive = all_positive && corners_positive_at(ws.mesh, h);
    // Done when the projected mesh is positive; if the untangler itself could not untangle,
    // another linearization will not help either.
    if (all_positive || !rep.untangled) break;
  }
  std::vector<int>& vslot = ws.vertex_slot;
  std::vector<int>& hslot = ws.hex_slot;
  size_scratch(vslot, ws.mesh.n_vertices(), -1);
  size_scratch(hslot, ws.mesh.n_hexes(), -1);
  for (std::size_t i = 0; i < free.size(); ++i) vslot[free[i]] = static_cast<int>(i);
  for (std::size_t i = 0; i < hexes.size(); ++i) hslot[hexes[i]] = static_cast<int>(i);
  // Every hex the closure can visit touches a free vertex (only those are restored).
  revert_closure_with(
      ws, [&](int v) { return vslot[v] < 0 ? nullptr : &start[vslot[v]]; },
      [&](int h) { return floor[hslot[h]]; }, hexes);
  for (int v : free) vslot[v] = -1;
  for (int h : hexes) hslot[h] = -1;
  return rep;
}

std::vector<std::vector<int>> split_free_set(Workspace& ws, const std::vector<int>& free,
                                             const std::vector<int>& seed_hexes, int max_part) {
  std::vector<std::vector<int>> parts;
  if (static_cast<int>(free.size()) <= max_part) {
    parts.push_back(free);
    return parts;
  }
  std::vector<int>& part_of = ws.vertex_slot;  // -2: free, unassigned; >= 0: its part
  size_scratch(part_of, ws.mesh.n_vertices(), -1);
  for (int v : free) part_of[v] = -2;
  // Breadth-first from the seeds' free corners (in seed order, then in free order for what no
  // seed reaches) over free vertices that share a hex; a part closes at max_part vertices.
  auto grow = [&](const std::vector<int>& from) {
    std::vector<int> part;
    const int id = static_cast<int>(parts.size());
    for (int v : from)
      if (part_of[v] == -2) {
        part_of[v] = id;
        part.push_back(v);
      }
    for (std::size_t i = 0; i < part.size() && static_cast<int>(part.size()) < max_part; ++i)
      for (auto [it, end] = ws.topo.hexes_of(part[i]); it != end; ++it)
        for (int w : ws.mesh.hexes[*it])
          if (part_of[w] == -2 && static_cast<int>(part.size()) < max_part) {
            part_of[w] = id;
            part.push_back(w);
          }
    if (!part.empty()) parts.push_back(std::move(part));
  };
  for (int h : seed_hexes) grow({ws.mesh.hexes[h].begin(), ws.mesh.hexes[h].end()});
  for (int v : free) grow({v});
  for (int v : free) part_of[v] = -1;
  for (auto& p : parts) std::sort(p.begin(), p.end());
  return parts;
}

namespace {

/// Boundary quads at each vertex.
std::vector<std::vector<int>> quads_at_vertices(const Workspace& ws) {
  std::vector<std::vector<int>> quads_at(ws.mesh.n_vertices());
  for (int q = 0; q < static_cast<int>(ws.topo.boundary_quads.size()); ++q)
    for (int v : ws.topo.boundary_quads[q]) quads_at[v].push_back(q);
  return quads_at;
}

/// Chord distance at a boundary vertex: the largest distance of its quads' centres and edge
/// midpoints to the surface (a local proxy of the Hausdorff distance and of the volume error).
double chord_at(const Workspace& ws, const std::vector<int>& quads) {
  double m = 0;
  for (int q : quads) {
    const auto& c = ws.topo.boundary_quads[q];
    const Vec3d& a = ws.mesh.vertices[c[0]];
    const Vec3d& b = ws.mesh.vertices[c[1]];
    const Vec3d& d = ws.mesh.vertices[c[2]];
    const Vec3d& e = ws.mesh.vertices[c[3]];
    const Vec3d samples[5] = {0.25 * (a + b + d + e), 0.5 * (a + b), 0.5 * (b + d), 0.5 * (d + e),
                              0.5 * (e + a)};
    for (const Vec3d& p : samples) m = std::max(m, ws.proj.on_boundary(p).distance2);
  }
  return std::sqrt(m);
}

/// Minimum corner scaled Jacobian over the hexes at v.
double local_min_sj(const Workspace& ws, int v) {
  double m = 2;
  for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it) m = std::min(m, hex_sj(ws, *it));
  return m;
}

/// True if every hex at v still has at least its recorded status; then records the new ones.
bool keeps_status(Workspace& ws, int v) {
  for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
    if (hex_status_of(hex_corners(ws.mesh, *it), ws.options.certificate_depth) < ws.status[*it])
      return false;
  for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
    ws.status[*it] = hex_status_of(hex_corners(ws.mesh, *it), ws.options.certificate_depth);
  return true;
}

/// Chord proxy of boundary quad q: the largest distance to the input boundary over the nodes of
/// a 4 x 4 subdivision of its bilinear patch (the corners lie on the surface). Denser than
/// chord_at: it decides whether a move may raise the Hausdorff distance.
double quad_chord(const Workspace& ws, const HexMesh& m, int q) {
  const auto& c = ws.topo.boundary_quads[q];
  const Vec3d &a = m.vertices[c[0]], &b = m.vertices[c[1]];
  const Vec3d &d = m.vertices[c[2]], &e = m.vertices[c[3]];
  double worst = 0;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) {
      if ((i == 0 || i == 4) && (j == 0 || j == 4)) continue;
      const double s = 0.25 * i, t = 0.25 * j;
      const Vec3d p = ((1 - s) * (1 - t)) * a + (s * (1 - t)) * b + (s * t) * d + ((1 - s) * t) * e;
      worst = std::max(worst, ws.proj.on_boundary(p).distance2);
    }
  return std::sqrt(worst);
}

/// What a boundary move may cost: the stage must not make the Hausdorff distance or the volume
/// error worse (issue 14). A quad's chord proxy may rise only up to max(its input value, half the
/// input's largest): the largest input chord is the Hausdorff distance up to the sampling gap, and
/// for a smooth surface the gap of a 4 x 4 sampling is a small fraction (about 1/16) of the
/// chord, so quads kept below half of it stay below the input's Hausdorff distance. The volume
/// error |V - V_tet| may not exceed max(its input value, its current value).
class BoundaryGuard {
 public:
  BoundaryGuard(Workspace& ws, const HexMesh& input) : ws_(ws), quads_at_(quads_at_vertices(ws)) {
    const int nq = static_cast<int>(ws.topo.boundary_quads.size());
    allowed_.resize(nq);
    double largest = 0;
    for (int q = 0; q < nq; ++q)
      largest = std::max(largest, allowed_[q] = quad_chord(ws, input, q));
    for (double& a : allowed_) a = std::max(a, 0.5 * largest);
    target_ = ws.proj.reference().volume;
    volume_ = total_volume(ws.mesh);
    volume_error_ =
        std::max(std::fabs(total_volume(input) - target_), std::fabs(volume_ - target_));
  }
  bool guarded(int v) const { return !quads_at_[v].empty(); }
  /// Before moving v: the chords and hex volumes at the current position.
  void begin(int v) {
    chord0_.clear();
    for (int q : quads_at_[v]) chord0_.push_back(quad_chord(ws_, ws_.mesh, q));
    vol0_ = local_volume(v);
  }
  /// After moving v (ws.mesh holds the candidate): true if the move stays within the budget.
  bool accepts(int v) const {
    if (std::fabs(volume_ + local_volume(v) - vol0_ - target_) > volume_error_) return false;
    for (std::size_t i = 0; i < chord0_.size(); ++i) {
      const int q = quads_at_[v][i];
      if (quad_chord(ws_, ws_.mesh, q) > std::max(allowed_[q], chord0_[i])) return false;
    }
    return true;
  }
  void commit(int v) { volume_ += local_volume(v) - vol0_; }

 private:
  static double total_volume(const HexMesh& m) { return total_hex_volume(m); }
  double local_volume(int v) const { return hex_volume_around(ws_, v); }
  Workspace& ws_;
  std::vector<std::vector<int>> quads_at_;
  std::vector<double> allowed_, chord0_;
  double target_ = 0, volume_ = 0, volume_error_ = 0, vol0_ = 0;
};

}  // namespace

int pull_back(Workspace& ws, const HexMesh& original) {
  const auto quads_at = quads_at_vertices(ws);
  int accepted = 0;
  for (int pass = 0; pass < 2; ++pass) {
    double global_min = 2;
    for (int h = 0; h < ws.mesh.n_hexes(); ++h) global_min = std::min(global_min, hex_sj(ws, h));
    std::vector<std::pair<double, int>> moved;
    for (int v = 0; v < ws.mesh.n_vertices(); ++v)
      if (ws.topo.boundary_vertex[v] && ws.movable(v) &&
          !(ws.mesh.vertices[v] == original.vertices[v]))
        moved.push_back({-norm(ws.mesh.vertices[v] - original.vertices[v]), v});
    std::sort(moved.begin(), moved.end());
    int pass_accepted = 0;
    for (const auto& [neg, v] : moved) {
      const Vec3d x0 = ws.mesh.vertices[v];
      const double chord0 = chord_at(ws, quads_at[v]);
      bool ok = false;
      for (double t = 1; t >= 0.25 && !ok; t *= 0.5) {
        const Vec3d target = (1 - t) * x0 + t * original.vertices[v];
        ws.mesh.vertices[v] =
            t == 1 ? original.vertices[v] : project(ws.proj, ws.cls[v], target).point;
        ok = chord_at(ws, quads_at[v]) < chord0 && local_min_sj(ws, v) >= global_min &&
             keeps_status(ws, v);
      }
      if (!ok) {
        ws.mesh.vertices[v] = x0;
      } else {
        ++pass_accepted;
      }
    }
    accepted += pass_accepted;
    if (pass_accepted == 0) break;
  }
  return accepted;
}

int improve_minimum(Workspace& ws, const HexMesh& input, int passes) {
  const int nh = ws.mesh.n_hexes();
  int accepted = 0;
  BoundaryGuard guard(ws, input);
  const double beta = 30;  // soft-min sharpness on corner SJ values in [-1, 1]
  auto local = [&](int v, double* softmin) {
    double m = 2, s = 0;
    std::vector<double> vals;
    for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it) {
      const Hex x = hex_corners(ws.mesh, *it);
      for (const auto& t : kCornerTets) {
        const Vec3d a = x[t[1]] - x[t[0]], b = x[t[2]] - x[t[0]], c = x[t[3]] - x[t[0]];
        const double l = norm(a) * norm(b) * norm(c);
        const double sj = l > 0 ? det3(a, b, c) / l : -1;
        vals.push_back(sj);
        m = std::min(m, sj);
      }
    }
    for (double q : vals) s += std::exp(-beta * (q - m));
    if (softmin) *softmin = m - std::log(s) / beta;
    return m;
  };
  for (int pass = 0; pass < passes && ws.time_left() > 0; ++pass) {
    std::vector<std::pair<double, int>> order;
    for (int h = 0; h < nh; ++h) order.push_back({hex_sj(ws, h), h});
    const std::size_t k =
        std::min<std::size_t>(order.size(), std::max<std::size_t>(16, order.size() / 50));
    std::partial_sort(order.begin(), order.begin() + k, order.end());
    int pass_accepted = 0;
    for (std::size_t i = 0; i < k; ++i) {
      const int h = order[i].second;
      for (int v : ws.mesh.hexes[h]) {
        if (!ws.movable(v)) continue;
        Vec3d t[3];
        const Vec3d x0 = ws.mesh.vertices[v];
        const int d = tangent_frame(ws, v, x0, t);
        double len = 1e300;
        for (auto [it, end] = ws.topo.neighbors_of(v); it != end; ++it)
          len = std::min(len, norm(ws.mesh.vertices[*it] - x0));
        if (!(len > 0) || len > 1e299) continue;
        double f0;
        const double m0 = local(v, &f0);
        const bool guarded = guard.guarded(v);
        if (guarded) guard.begin(v);
        // Central differences of the soft minimum in the reduced coordinates.
        double g[3] = {0, 0, 0}, gn = 0;
        const double step = 1e-4 * len;
        for (int a = 0; a < d; ++a) {
          double fp, fm;
          ws.mesh.vertices[v] = x0 + step * t[a];
          local(v, &fp);
          ws.mesh.vertices[v] = x0 - step * t[a];
          local(v, &fm);
          g[a] = (fp - fm) / (2 * step);
          gn += g[a] * g[a];
        }
        ws.mesh.vertices[v] = x0;
        gn = std::sqrt(gn);
        if (!(gn > 0)) continue;
        std::vector<std::int8_t> before;
        for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
          before.push_back(ws.status[*it]);
        bool ok = false;
        for (double s = 0.2 * len; s > 1e-4 * len && !ok; s *= 0.5) {
          Vec3d p = x0;
          for (int a = 0; a < d; ++a) p += (s * g[a] / gn) * t[a];
          ws.mesh.vertices[v] = project(ws.proj, ws.cls[v], p).point;
          if (!(local(v, nullptr) > m0)) continue;
          if (guarded && !guard.accepts(v)) continue;
          ok = true;
          int j = 0;
          for (auto [it, end] = ws.topo.hexes_of(v); it != end && ok; ++it, ++j)
            ok =
                hex_status_of(hex_corners(ws.mesh, *it), ws.options.certificate_depth) >= before[j];
        }
        if (!ok) {
          ws.mesh.vertices[v] = x0;
          continue;
        }
        if (guarded) guard.commit(v);
        for (auto [it, end] = ws.topo.hexes_of(v); it != end; ++it)
          ws.status[*it] = hex_status_of(hex_corners(ws.mesh, *it), ws.options.certificate_depth);
        ++pass_accepted;
      }
    }
    accepted += pass_accepted;
    if (pass_accepted == 0) break;
  }
  return accepted;
}

}  // namespace hexquant::optimize_detail
