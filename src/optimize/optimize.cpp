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
    const auto hd = extract_detail::hausdorff_quads(boundary_quads(m, topo), proj.boundary_tree(),
                                                    proj.boundary_triangles(), o.hausdorff_accuracy,
                                                    o.hausdorff_floor * diag);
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
    if (!free.empty()) {
      const int refused = ws.report.snaps_refused, reverted = ws.report.reverted_vertices;
      // Interior-only rounds are a cheap first try: a short budget.
      const UntangleReport ur = optimize_round(
          ws, free, with_boundary ? RoundBudget{false, 60, 10} : RoundBudget{false, 15, 5});
      stop = ur.stop_reason + " (" + std::to_string(ur.forced_inverted) + " fixed inverted tets; " +
             std::to_string(ws.report.snaps_refused - refused) + " snaps refused, " +
             std::to_string(ws.report.reverted_vertices - reverted) + " vertices restored)";
      ++ws.report.rounds;
      now = count_bad();
    }
    o.logger.verbose("optimize: round " + std::to_string(round) + " (goal " + std::to_string(goal) +
                     ", " + std::to_string(rings) + " rings, " +
                     (with_boundary ? "boundary free, " : "boundary fixed, ") +
                     std::to_string(free.size()) + " free vertices): " + std::to_string(prev) +
                     " -> " + std::to_string(now) + " hexes below goal; untangler: " + stop);
    if (now >= prev) {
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

  Workspace ws{
      mesh,       topo, proj, cls, o, rep, std::move(status), std::vector<char>(mesh.n_hexes(), 0),
      Stopwatch()};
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
  res.mesh = std::move(ws.mesh);
  return res;
}

}  // namespace hexquant
