// SPDX-License-Identifier: MIT
// The hex geometry stage (hexopt.md §8): classify vertices, snap onto the input surface,
// untangle (corner tets, then the 58-tet sets of hexes failing certification), smooth, raise the
// minimum scaled Jacobian, and verify every guarantee exactly at the end.
#include <algorithm>
#include <cmath>

#include "optimize/geometry.h"

namespace hexquant {

using namespace optimize_detail;

namespace {

/// Hex-boundary quads as point quadruples.
std::vector<std::array<Vec3d, 4>> boundary_quads(const HexMesh& m, const HexTopology& topo) {
  std::vector<std::array<Vec3d, 4>> q;
  q.reserve(topo.boundary_quads.size());
  for (const auto& c : topo.boundary_quads)
    q.push_back({m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]});
  return q;
}

/// Quality, exact validity (per-hex status in `status` if given), volume and, unless `same_as`
/// says the boundary did not move, the Hausdorff distance.
GeometryStats measure(const HexMesh& m, const HexTopology& topo, const SurfaceProjector& proj,
                      const std::vector<VertexClass>& cls, const OptimizeOptions& o,
                      std::vector<std::int8_t>* status = nullptr,
                      const GeometryStats* same_boundary = nullptr) {
  GeometryStats g;
  const SurfaceReference& ref = proj.reference();
  g.quality = hex_quality(m);
  if (status) status->assign(m.n_hexes(), 0);
  for (int h = 0; h < m.n_hexes(); ++h) {
    const Hex x = hex_corners(m, h);
    const HexCertificate c = certify_hex(x, o.certificate_depth);
    if (status)
      (*status)[h] =
          std::string(c.method) == "corner" ? 0 : (c.status == HexValidity::Valid ? 2 : 1);
    g.corner_negative += std::string(c.method) == "corner";
    g.certified += c.status == HexValidity::Valid;
    g.invalid += c.status == HexValidity::Invalid;
    g.undecided += c.status == HexValidity::Undecided;
    g.certified_by_tets58 += std::string(c.method) == "tets58";
    g.volume += hex_volume(x);
  }
  g.volume_ratio = ref.volume != 0 ? g.volume / ref.volume : 0;
  const double diag = ref.diagonal();
  if (same_boundary) {
    g.hausdorff = same_boundary->hausdorff;
    g.hausdorff_upper = same_boundary->hausdorff_upper;
    g.hausdorff_relative = same_boundary->hausdorff_relative;
  } else if (o.hausdorff && !proj.boundary_tree().empty()) {
    const auto hd = extract_detail::hausdorff_quads(
        boundary_quads(m, topo), proj.boundary_tree(), proj.boundary_triangles(),
        proj.boundary_stars(), o.hausdorff_accuracy, o.hausdorff_floor * diag);
    o.logger.verbose("optimize: Hausdorff " + std::to_string(hd.lower) +
                     " <= " + std::to_string(hd.upper) + " after " +
                     std::to_string(hd.evaluations) + " distance queries on " +
                     std::to_string(topo.boundary_quads.size()) + " quads");
    g.hausdorff = hd.lower;
    g.hausdorff_upper = hd.upper;
    g.hausdorff_relative = diag > 0 ? hd.lower / diag : 0;
  }
  for (int v = 0; v < m.n_vertices(); ++v) {
    const VertexClass& c = cls[v];
    double d2 = 0;
    if (c.kind == VertexKind::Surface || c.kind == VertexKind::Feature) {
      d2 = project(proj, c, m.vertices[v]).distance2;
    } else if (c.kind == VertexKind::Corner) {
      d2 = proj.on_corner(m.vertices[v]).distance2;
    }
    if (diag > 0) g.max_surface_distance = std::max(g.max_surface_distance, std::sqrt(d2) / diag);
  }
  return g;
}

/// Why hex h (not positive) cannot be fixed by moving vertices, as far as we can tell.
std::string unfixed_reason(const Workspace& ws, int h) {
  const auto& hex = ws.mesh.hexes[h];
  if (std::none_of(hex.begin(), hex.end(), [&](int v) { return ws.movable(v); }))
    return "fixed_corners";
  auto on_crease = [&](int a, int b) {
    const VertexClass &ca = ws.cls[a], &cb = ws.cls[b];
    auto pinned = [](const VertexClass& c) {
      return c.kind == VertexKind::Corner || c.kind == VertexKind::Fixed;
    };
    if (ca.kind == VertexKind::Feature && cb.kind == VertexKind::Feature)
      return ca.curve == cb.curve;
    return (pinned(ca) && (pinned(cb) || cb.kind == VertexKind::Feature)) ||
           (pinned(cb) && ca.kind == VertexKind::Feature);
  };
  bool flat = false, doublet = false;
  for (const auto& e : kHexEdge) {
    const int a = hex[e[0]], b = hex[e[1]];
    const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
    const auto it = std::lower_bound(ws.topo.edges.begin(), ws.topo.edges.end(), key);
    if (it == ws.topo.edges.end() || *it != key) continue;
    const std::size_t i = it - ws.topo.edges.begin();
    // A boundary edge in one hex is a 90-degree crease of the hex boundary: it needs an input
    // crease under it, otherwise the hex has two faces on one smooth patch (hexopt.md §3.5).
    if (ws.topo.edge_boundary[i] && ws.topo.edge_hexes[i] == 1 && !on_crease(a, b)) flat = true;
    if (!ws.topo.edge_boundary[i] && ws.topo.edge_hexes[i] <= 2) doublet = true;
  }
  if (flat) return "flat_angle";
  if (doublet) return "doublet";
  return "stalled";
}

Error input_error(const std::string& what) {
  return make_error(ErrorCode::InvalidInput, "optimize: " + what);
}

}  // namespace

GeometryStats measure_geometry(const HexMesh& mesh, const SurfaceReference& ref,
                               const OptimizeOptions& options) {
  const HexTopology topo = hex_topology(mesh);
  const SurfaceProjector proj(ref);
  const auto cls = classify_vertices(mesh, topo, proj, options.surface_tolerance * ref.diagonal());
  return measure(mesh, topo, proj, cls, options);
}

namespace {

void phase_time(OptimizeReport& rep, const char* name, Stopwatch& sw) {
  rep.seconds.push_back({name, sw.seconds()});
  sw.reset();
}

/// Rounds over the neighbourhoods of the hexes with status < goal until none is left, nothing
/// improves for 3 rounds, or the round/time budget is spent. Boundary vertices stay put until
/// moving interior vertices alone stops helping: every boundary move can only add chord error
/// (the bilinear quads leave the curved surface), so it is the second resort.
void untangle_rounds(Workspace& ws, int goal) {
  const OptimizeOptions& o = ws.options;
  int rings = std::max(1, o.rings), stalls = 0;
  bool with_boundary = false;
  auto below = [&](int h) { return ws.status[h] < goal && (goal < 2 || ws.use58[h]); };
  auto count_bad = [&] {
    int n = 0;
    for (int h = 0; h < ws.mesh.n_hexes(); ++h) n += below(h);
    return n;
  };
  int prev = count_bad();
  for (int round = 0; round < o.max_rounds && prev > 0 && ws.time_left() > 0; ++round) {
    std::vector<int> bad;
    for (int h = 0; h < ws.mesh.n_hexes(); ++h)
      if (below(h)) bad.push_back(h);
    std::vector<int> free = free_vertices_around(ws, bad, rings);
    if (!with_boundary)
      free.erase(std::remove_if(free.begin(), free.end(),
                                [&](int v) { return ws.topo.boundary_vertex[v] != 0; }),
                 free.end());
    int now = prev;
    std::string stop = "no free vertex";
    bool untangled = true;
    std::size_t n_parts = 0;
    if (!free.empty()) {
      const int refused = ws.report.snaps_refused, reverted = ws.report.reverted_vertices;
      int forced_inverted = 0;
      stop.clear();
      // Bounded parts solved in turn: the stage's cost stays linear in the hexes.
      const auto parts = split_free_set(ws, free, bad, std::max(1, o.max_part_vertices));
      n_parts = parts.size();
      for (const auto& part : parts) {
        if (ws.time_left() <= 0) {
          untangled = false;
          stop = "time limit";
          break;
        }
        // Interior-only rounds are a cheap first try: a short budget.
        const UntangleReport ur = optimize_round(
            ws, part, with_boundary ? RoundBudget{false, 60, 10} : RoundBudget{false, 15, 5});
        untangled = untangled && ur.untangled;
        forced_inverted += ur.forced_inverted;
        if (stop.empty() || !ur.untangled) stop = ur.stop_reason;
      }
      stop += " (" + std::to_string(forced_inverted) + " fixed inverted tets; " +
              std::to_string(ws.report.snaps_refused - refused) + " snaps refused, " +
              std::to_string(ws.report.reverted_vertices - reverted) + " vertices restored)";
      ++ws.report.rounds;
      now = count_bad();
    }
    o.logger.verbose("optimize: round " + std::to_string(round) + " (goal " + std::to_string(goal) +
                     ", " + std::to_string(rings) + " rings, " +
                     (with_boundary ? "boundary free, " : "boundary fixed, ") +
                     std::to_string(free.size()) + " free vertices in " + std::to_string(n_parts) +
                     " parts): " + std::to_string(prev) + " -> " + std::to_string(now) +
                     " hexes below goal; untangler: " + stop);
    // With the boundary fixed, an untangler that could not untangle its problem (every interior
    // vertex near the bad hexes free) points at the boundary: free it now rather than after
    // rounds of slow partial progress (n12c requantized: 275 -> 102 -> 90 -> 77 -> 72 in 120 CPU
    // s with the boundary fixed; the first boundary-free round fixes all).
    if (!with_boundary && now > 0 && !untangled) {
      with_boundary = true;
    } else if (now >= prev) {
      if (!with_boundary) {
        with_boundary = true;
      } else {
        rings = std::min(2 * rings, 16);
        if (++stalls >= 3) break;
      }
    } else {
      stalls = 0;
    }
    prev = now;
  }
}

/// Boundary recovery (issue 14: the stage must not make the Hausdorff distance or the volume
/// worse). Untangling frees whole neighbourhoods including boundary vertices, and every boundary
/// move on a curved surface changes the chord of the bilinear quads. Here every boundary quad with
/// a moved corner is measured by the same branch and bound as the reported Hausdorff distance and
/// compared with a distance realized on the input's boundary (the budget: no quad above it means
/// the result's Hausdorff distance is not above the input's).
class BoundaryRecovery {
 public:
  BoundaryRecovery(Workspace& ws, const HexMesh& input) : ws_(ws), input_(input) {
    const int nq = static_cast<int>(ws.topo.boundary_quads.size());
    quads_at_.resize(ws.mesh.n_vertices());
    for (int q = 0; q < nq; ++q)
      for (int v : ws.topo.boundary_quads[q]) quads_at_[v].push_back(q);
    dist_.assign(nq, -1);
    target_ = ws.proj.reference().volume;
    volume_error_in_ = std::fabs(total_volume(input) - target_);
    // The budget: the input's realized Hausdorff distance (measured before, if it was), else the
    // largest of a 3 x 3 sampling of every input quad and the branch and bound of the quads that
    // moved; all are distances attained on the input's boundary, so lower bounds of its
    // Hausdorff distance.
    budget_ = ws.report.before.hausdorff;
    for (int q = 0; q < nq; ++q) budget_ = std::max(budget_, sampled(input, q));
    std::vector<std::pair<double, int>> top;
    for (int q : touched_quads()) top.push_back({-sampled(input, q), q});
    std::sort(top.begin(), top.end());
    for (std::size_t i = 0; i < top.size() && i < 8; ++i)
      budget_ = std::max(budget_, distance(input, top[i].second));
    ws.report.hausdorff_budget = budget_;
    double m = 2;
    for (int h = 0; h < ws.mesh.n_hexes(); ++h) m = std::min(m, hex_sj(ws, h));
    sj_floor_ = 0.5 * m;
  }

  void run() {
    volume_ = total_volume(ws_.mesh);
    for (int q : touched_quads()) dist_[q] = distance(ws_.mesh, q);
    for (int pass = 0; pass < 4 && needed() && ws_.time_left() > 0; ++pass)
      if (pull_back_pass() == 0) break;
    for (int attempt = 0; attempt < 2 && over_budget() > 0 && ws_.time_left() > 0; ++attempt) {
      if (!hold_and_untangle()) break;
      for (int pass = 0; pass < 2 && needed(); ++pass)
        if (pull_back_pass() == 0) break;
    }
    ws_.report.quads_over_budget = 0;
    ws_.report.positivity_limited_vertices.clear();
    for (int q : touched_quads()) {
      if (!(dist_[q] > budget_)) continue;
      ++ws_.report.quads_over_budget;
      for (int v : ws_.topo.boundary_quads[q])
        if (moved(v)) ws_.report.positivity_limited_vertices.push_back(v);
    }
    auto& lim = ws_.report.positivity_limited_vertices;
    std::sort(lim.begin(), lim.end());
    lim.erase(std::unique(lim.begin(), lim.end()), lim.end());
    ws_.report.volume_error_grew = volume_error() > volume_error_in_;
  }

 private:
  static double total_volume(const HexMesh& m) { return total_hex_volume(m); }
  double local_volume(int v) const { return hex_volume_around(ws_, v); }
  double volume_error() const { return std::fabs(volume_ - target_); }
  bool moved(int v) const {
    return ws_.topo.boundary_vertex[v] && !(ws_.mesh.vertices[v] == input_.vertices[v]);
  }
  std::vector<int> touched_quads() const {
    std::vector<int> out;
    for (int v = 0; v < ws_.mesh.n_vertices(); ++v)
      if (moved(v)) out.insert(out.end(), quads_at_[v].begin(), quads_at_[v].end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  std::array<Vec3d, 4> quad(const HexMesh& m, int q) const {
    const auto& c = ws_.topo.boundary_quads[q];
    return {m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]};
  }
  double sampled(const HexMesh& m, int q) const {
    const auto x = quad(m, q);
    double worst = 0;
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; j <= 4; ++j) {
        if ((i == 0 || i == 4) && (j == 0 || j == 4)) continue;  // corners: on the surface
        const double s = 0.25 * i, t = 0.25 * j;
        const Vec3d p = ((1 - s) * (1 - t)) * x[0] + (s * (1 - t)) * x[1] + (s * t) * x[2] +
                        ((1 - s) * t) * x[3];
        worst = std::max(worst, ws_.proj.boundary_tree().distance(p));
      }
    return worst;
  }
  /// Realized distance of quad q of m (the lower value of the branch and bound, to the stage's
  /// Hausdorff accuracy).
  /// A quad sampled below 0.7 x the budget is taken as its sample (a 4 x 4 sampling of a bilinear
  /// patch misses far less than 30 % of its distance to a surface its corners lie on); others get
  /// the branch and bound (5 % accuracy: the decision is "above the budget or not").
  double distance(const HexMesh& m, int q) const {
    const double s = sampled(m, q);
    if (budget_ > 0 && s < 0.7 * budget_) return s;
    const OptimizeOptions& o = ws_.options;
    const double abs =
        std::max(o.hausdorff_floor * ws_.proj.reference().diagonal(), 0.02 * budget_);
    return std::max(s, extract_detail::hausdorff_quads({quad(m, q)}, ws_.proj.boundary_tree(),
                                                       ws_.proj.boundary_triangles(),
                                                       ws_.proj.boundary_stars(), 0.05, abs)
                           .lower);
  }
  double excess(int v) const {
    double e = 0;
    for (int q : quads_at_[v]) e += std::max(0.0, dist_[q] - budget_);
    return e;
  }
  int over_budget() const {
    int n = 0;
    for (int q : touched_quads()) n += dist_[q] > budget_;
    return n;
  }
  bool needed() const { return over_budget() > 0 || volume_error() > volume_error_in_; }

  /// Moves moved boundary vertices of over-budget quads (all moved boundary vertices while the
  /// volume error is above the input's) back towards their input positions, projected onto
  /// their patch or curve; a move is kept if no hex at the vertex loses its status, the vertex's
  /// excess over the budget does not grow, the volume error stays within max(input, current)
  /// and one of the two strictly improves.
  int pull_back_pass() {
    const bool volume = volume_error() > volume_error_in_;
    std::vector<std::pair<double, int>> cand;
    for (int v = 0; v < ws_.mesh.n_vertices(); ++v) {
      if (!moved(v) || !ws_.movable(v)) continue;
      const bool over = excess(v) > 0;
      if (over || volume) cand.push_back({-norm(ws_.mesh.vertices[v] - input_.vertices[v]), v});
    }
    std::sort(cand.begin(), cand.end());
    int accepted = 0;
    for (const auto& [neg, v] : cand) {
      const Vec3d x0 = ws_.mesh.vertices[v];
      const double ex0 = excess(v), ev0 = volume_error(), lv0 = local_volume(v);
      const double sj0 = local_min_sj(v);
      std::vector<double> d0;
      for (int q : quads_at_[v]) d0.push_back(dist_[q]);
      bool ok = false;
      for (double t = 1; t >= 0.125 && !ok; t *= 0.5) {
        const Vec3d target = (1 - t) * x0 + t * input_.vertices[v];
        ws_.mesh.vertices[v] =
            t == 1 ? input_.vertices[v] : project(ws_.proj, ws_.cls[v], target).point;
        if (!keeps_status(v, sj0)) continue;
        const double ev1 = std::fabs(volume_ + local_volume(v) - lv0 - target_);
        if (ev1 > std::max(volume_error_in_, ev0)) continue;
        for (int q : quads_at_[v]) dist_[q] = distance(ws_.mesh, q);
        const double ex1 = excess(v);
        ok = ex1 <= ex0 && (ex1 < ex0 || ev1 < ev0);
        if (!ok)
          for (std::size_t i = 0; i < d0.size(); ++i) dist_[quads_at_[v][i]] = d0[i];
      }
      if (!ok) {
        ws_.mesh.vertices[v] = x0;
        continue;
      }
      volume_ += local_volume(v) - lv0;
      for (auto [it, end] = ws_.topo.hexes_of(v); it != end; ++it)
        ws_.status[*it] = hex_status_of(hex_corners(ws_.mesh, *it), ws_.options.certificate_depth);
      ++accepted;
      ++ws_.report.recovered_vertices;
    }
    return accepted;
  }
  /// No hex at v loses its status, and their minimum scaled Jacobian stays above
  /// min(its value before the move, half the global minimum when recovery started): distance is
  /// bought with quality, but not down to a barely positive hex.
  bool keeps_status(int v, double local_min_before) const {
    double m = 2;
    for (auto [it, end] = ws_.topo.hexes_of(v); it != end; ++it) {
      const Hex x = hex_corners(ws_.mesh, *it);
      if (hex_status_of(x, ws_.options.certificate_depth) < ws_.status[*it]) return false;
      m = std::min(m, scaled_jacobian(x));
    }
    return m >= std::min(local_min_before, sj_floor_);
  }
  double local_min_sj(int v) const {
    double m = 2;
    for (auto [it, end] = ws_.topo.hexes_of(v); it != end; ++it)
      m = std::min(m, scaled_jacobian(hex_corners(ws_.mesh, *it)));
    return m;
  }

  /// The moved corners of over-budget quads go back to their input positions and are held there
  /// while everything else untangles again (interior vertices first, as always). Kept only if
  /// every hex ends with at least its status before, the total excess falls and the volume error
  /// stays within max(input, before).
  bool hold_and_untangle() {
    const HexMesh saved = ws_.mesh;
    const std::vector<std::int8_t> saved_status = ws_.status;
    const std::vector<double> saved_dist = dist_;
    const double saved_volume = volume_;
    double ex0 = 0;
    std::vector<int> held;
    for (int v = 0; v < ws_.mesh.n_vertices(); ++v) {
      if (!moved(v) || !ws_.movable(v)) continue;
      const double e = excess(v);
      if (e > 0) held.push_back(v);
    }
    for (int q : touched_quads()) ex0 += std::max(0.0, dist_[q] - budget_);
    if (held.empty()) return false;
    ws_.pinned.assign(ws_.mesh.n_vertices(), 0);
    for (int v : held) {
      ws_.pinned[v] = 1;
      ws_.mesh.vertices[v] = input_.vertices[v];
    }
    for (int h : hexes_touching(ws_, held))
      ws_.status[h] = hex_status_of(hex_corners(ws_.mesh, h), ws_.options.certificate_depth);
    untangle_rounds(ws_, 1);
    if (ws_.options.certify) {
      for (int h = 0; h < ws_.mesh.n_hexes(); ++h) ws_.use58[h] = ws_.status[h] == 1;
      untangle_rounds(ws_, 2);
    }
    ws_.pinned.clear();
    bool ok = true;
    for (int h = 0; h < ws_.mesh.n_hexes() && ok; ++h) ok = ws_.status[h] >= saved_status[h];
    volume_ = total_volume(ws_.mesh);
    double ex1 = 0;
    if (ok) {
      for (int q : touched_quads()) {
        dist_[q] = distance(ws_.mesh, q);
        ex1 += std::max(0.0, dist_[q] - budget_);
      }
      ok = ex1 < ex0 &&
           volume_error() <= std::max(volume_error_in_, std::fabs(saved_volume - target_));
    }
    ws_.options.logger.verbose("optimize: boundary recovery held " + std::to_string(held.size()) +
                               " vertices: excess " + std::to_string(ex0) + " -> " +
                               std::to_string(ex1) + (ok ? ", kept" : ", rejected"));
    if (!ok) {
      ws_.mesh = saved;
      ws_.status = saved_status;
      dist_ = saved_dist;
      volume_ = saved_volume;
      return false;
    }
    // The re-untangled neighbourhood is only positive: raise its minimum again (the min pass's
    // own boundary guard), then re-measure what it moved.
    improve_minimum(ws_, input_, 2);
    volume_ = total_volume(ws_.mesh);
    for (int q : touched_quads()) dist_[q] = distance(ws_.mesh, q);
    return true;
  }

  Workspace& ws_;
  const HexMesh& input_;
  std::vector<std::vector<int>> quads_at_;
  std::vector<double> dist_;
  double budget_ = 0, target_ = 0, volume_error_in_ = 0, volume_ = 0, sj_floor_ = 0;
};

/// The final exact verification: every hex at least its input status, constrained vertices on
/// their entity within tol, pinned vertices bit-for-bit unchanged. Restores what fails.
void verify(Workspace& ws, const HexMesh& input, const std::vector<std::int8_t>& status0,
            double tol) {
  const SurfaceReference& ref = ws.proj.reference();
  std::vector<int> all(ws.mesh.n_hexes());
  for (int h = 0; h < ws.mesh.n_hexes(); ++h) all[h] = h;
  revert_closure(ws, input, status0, all);
  ws.report.off_surface_vertices = 0;
  for (int v = 0; v < ws.mesh.n_vertices(); ++v) {
    const VertexClass& c = ws.cls[v];
    const Vec3d& p = ws.mesh.vertices[v];
    bool ok = true;
    if (c.kind == VertexKind::Surface) {
      const ClosestPoint cp = ws.proj.on_patch(c.patch, p);
      const auto& t = ref.triangles[cp.triangle];
      ok =
          within_distance_exact(p, ref.points[t[0]], ref.points[t[1]], ref.points[t[2]], tol * tol);
    } else if (c.kind == VertexKind::Feature) {
      const ClosestPoint cp = ws.proj.on_curve(c.curve, p);
      const auto& e = ref.curve_edges[cp.triangle];
      ok =
          within_distance_exact(p, ref.points[e[0]], ref.points[e[1]], ref.points[e[1]], tol * tol);
    } else if (c.kind == VertexKind::Corner || c.kind == VertexKind::Fixed) {
      ok = p == input.vertices[v];
    }
    if (!ok) {
      ++ws.report.off_surface_vertices;
      if (c.kind == VertexKind::Corner || c.kind == VertexKind::Fixed)
        ws.mesh.vertices[v] = input.vertices[v];
    }
  }
}

}  // namespace

Result<OptimizeResult> optimize_hex_mesh(const HexMesh& mesh, const SurfaceReference& ref,
                                         const OptimizeOptions& o) {
  Stopwatch total, sw;
  const CpuStopwatch total_cpu;
  if (mesh.hexes.empty()) return input_error("the hex mesh has no hexes");
  for (const auto& h : mesh.hexes)
    for (int v : h)
      if (v < 0 || v >= mesh.n_vertices()) return input_error("a hex corner index is out of range");
  for (const Vec3d& p : mesh.vertices)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return input_error("a vertex position is not finite");
  if (ref.triangles.empty()) return input_error("the reference surface has no triangles");

  OptimizeResult res;
  OptimizeReport& rep = res.report;
  const HexTopology topo = hex_topology(mesh);
  const SurfaceProjector proj(ref);
  const double tol = o.surface_tolerance * ref.diagonal();
  const std::vector<VertexClass> cls = classify_vertices(mesh, topo, proj, tol);
  rep.vertices = mesh.n_vertices();
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    rep.boundary_vertices += topo.boundary_vertex[v] != 0;
    rep.feature_vertices += cls[v].kind == VertexKind::Feature;
    rep.corner_vertices += cls[v].kind == VertexKind::Corner || cls[v].kind == VertexKind::Fixed;
  }
  phase_time(rep, "classify", sw);
  std::vector<std::int8_t> status;
  rep.before = measure(mesh, topo, proj, cls, o, &status);
  phase_time(rep, "measure_before", sw);

  Workspace ws{mesh,
               topo,
               proj,
               cls,
               o,
               rep,
               std::move(status),
               std::vector<char>(mesh.n_hexes(), 0),
               CpuStopwatch(),
               {},
               {},
               {},
               {}};
  const std::vector<std::int8_t> status0 = ws.status;

  // Snap constrained vertices that are not on their entity (meshes of other tools; extracted
  // vertices are within rounding of it and stay where they are).
  {
    const double snap2 = (0.01 * tol) * (0.01 * tol);
    std::vector<int> off;
    for (int v = 0; v < mesh.n_vertices(); ++v)
      if ((cls[v].kind == VertexKind::Surface || cls[v].kind == VertexKind::Feature) &&
          project(proj, cls[v], mesh.vertices[v]).distance2 > snap2)
        off.push_back(v);
    if (!off.empty()) {
      for (int v : off) ws.mesh.vertices[v] = project(proj, cls[v], mesh.vertices[v]).point;
      revert_closure(ws, mesh, status0, hexes_touching(ws, off));
    }
  }
  phase_time(rep, "snap", sw);

  untangle_rounds(ws, 1);
  phase_time(rep, "untangle", sw);
  if (o.certify) {
    for (int h = 0; h < mesh.n_hexes(); ++h) ws.use58[h] = ws.status[h] == 1;
    untangle_rounds(ws, 2);
  }
  phase_time(rep, "certify", sw);

  if (o.smooth && ws.time_left() > 0) {
    const HexMesh pre = ws.mesh;
    const std::vector<std::int8_t> pre_status = ws.status;
    const QualityStats q0 = hex_quality(ws.mesh);
    std::vector<int> free;
    for (int v = 0; v < mesh.n_vertices(); ++v)
      if (ws.movable(v)) free.push_back(v);
    optimize_round(ws, free, RoundBudget{true, 200, 20});
    const QualityStats q1 = hex_quality(ws.mesh);
    if (q1.mean_sj < q0.mean_sj || q1.min_sj < q0.min_sj || q1.nonpositive > q0.nonpositive) {
      ws.mesh = pre;  // smoothing made some number worse: keep the untangled mesh
      ws.status = pre_status;
      rep.stop_reason = "smoothing rejected";
    }
  }
  phase_time(rep, "smooth", sw);
  pull_back(ws, mesh);
  phase_time(rep, "pull_back", sw);
  if (o.improve_min) improve_minimum(ws, mesh, o.min_passes);
  phase_time(rep, "improve_min", sw);
  if (o.recover_boundary && !proj.boundary_tree().empty()) BoundaryRecovery(ws, mesh).run();
  phase_time(rep, "boundary_recovery", sw);

  verify(ws, mesh, status0, tol);
  for (int v = 0; v < mesh.n_vertices(); ++v)
    rep.moved_vertices += !(ws.mesh.vertices[v] == mesh.vertices[v]);
  for (int h = 0; h < mesh.n_hexes(); ++h)
    if (ws.status[h] == 0) rep.unfixed.push_back({h, unfixed_reason(ws, h), hex_sj(ws, h)});
  phase_time(rep, "verify", sw);
  bool boundary_moved = false;
  for (int v = 0; v < mesh.n_vertices() && !boundary_moved; ++v)
    boundary_moved = topo.boundary_vertex[v] && !(ws.mesh.vertices[v] == mesh.vertices[v]);
  rep.after = measure(ws.mesh, topo, proj, cls, o, nullptr, boundary_moved ? nullptr : &rep.before);
  phase_time(rep, "measure_after", sw);
  if (rep.stop_reason.empty())
    rep.stop_reason = rep.unfixed.empty() ? "all hexes positive" : "hexes left non-positive";
  rep.total_seconds = total.seconds();
  rep.total_cpu_seconds = total_cpu.seconds();
  res.mesh = std::move(ws.mesh);
  return res;
}

}  // namespace hexquant
