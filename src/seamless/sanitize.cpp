// SPDX-License-Identifier: MIT
// Sanitization driver: check, snap, (re-chart), solve exactly, re-verify (sanitize.md §5).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <unordered_map>

#include "seamless/detail.h"

namespace hexquant {
namespace {

using namespace seamless_detail;

std::string id_list(const std::vector<int>& ids, std::size_t shown = 10) {
  std::string s;
  for (std::size_t i = 0; i < std::min(shown, ids.size()); ++i)
    s += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > shown) s += ", ...";
  return s;
}

Error failure(const std::string& what, std::vector<int> offending = {},
              ErrorCode code = ErrorCode::SanitizeFailed) {
  return make_error(code, "sanitize: " + what, std::move(offending));
}

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", x);
  return buf;
}

double bbox_diagonal(const ParamMesh& pm) {
  if (pm.chart_d.empty()) return 0;
  Vec3d lo = pm.chart_d[0], hi = pm.chart_d[0];
  for (const Vec3d& x : pm.chart_d) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], x[c]);
      hi[c] = std::max(hi[c], x[c]);
    }
  }
  return norm(hi - lo);
}

// Flipped input is invalid input (never repaired); a flipped result is a sanitization failure.
Error flipped_error(const char* whose, const SeamlessCheck& c, ErrorCode code) {
  std::vector<int> bad = c.inverted_tets;
  bad.insert(bad.end(), c.degenerate_tets.begin(), c.degenerate_tets.end());
  std::string msg = std::string(whose) + " has " + std::to_string(c.inverted_tets.size()) +
                    " flipped and " + std::to_string(c.degenerate_tets.size()) +
                    " degenerate tets in parameter space";
  if (!c.inverted_tets.empty()) msg += "; flipped: tet " + id_list(c.inverted_tets);
  if (!c.degenerate_tets.empty()) msg += "; degenerate: tet " + id_list(c.degenerate_tets);
  if (code == ErrorCode::InvalidInput) msg += " (inverted or degenerate charts are never repaired)";
  return failure(msg, std::move(bad), code);
}

// Solves with the structure ties: up to this many rounds of releasing ties after a failed check.
constexpr int kStructureRounds = 8;

Error snap_error(const std::vector<SnapIssue>& issues, const SanitizeOptions& o) {
  std::vector<int> ids;
  for (const SnapIssue& s : issues) ids.push_back(s.element);
  std::string msg = "input is not nearly seamless: " + describe(issues.front(), o);
  if (issues.size() > 1) msg += "; " + std::to_string(issues.size()) + " elements in total";
  return failure(msg, std::move(ids));
}

// After a failed check of a solution with structure rows: the tets of the failing elements release
// the merges of the planes their vertices are tied to, or else their tied vertex with the largest
// gap. Returns the number of released merges and vertices.
int release_structure(const ParamMesh& pm, const SeamlessCheck& c, const SystemSolution& sol,
                      SystemOptions& so, StructureReport& rep) {
  const TetMesh& m = pm.mesh;
  std::vector<int> bad = c.inverted_tets;
  bad.insert(bad.end(), c.degenerate_tets.begin(), c.degenerate_tets.end());
  for (int f : c.unaligned_faces) bad.push_back(m.halfface_tet(2 * f));
  for (int e : c.unaligned_singular_edges) bad.push_back(m.edge_tets(e)[0]);
  for (int e : c.unaligned_feature_edges) bad.push_back(m.edge_tets(e)[0]);
  const StructureRows& sr = sol.structure_rows;
  std::vector<std::vector<int>> ties(m.n_vertices());        // per vertex: its tie rows
  std::unordered_map<std::string, std::vector<int>> merges;  // form -> merge rows
  for (std::size_t i = 0; i < sr.rows.size(); ++i) {
    if (sr.row_vertex[i] >= 0) {
      ties[sr.row_vertex[i]].push_back(static_cast<int>(i));
    } else {
      merges[form_key(sr.rows[i].first)].push_back(static_cast<int>(i));
      merges[form_key(sr.rows[i].second)].push_back(static_cast<int>(i));
    }
  }
  if (so.excluded_vertex.empty()) so.excluded_vertex.assign(m.n_vertices(), 0);
  int released = 0;
  for (int t : bad) {
    bool merge_released = false;
    int pick = -1;
    for (int v : m.tet(t)) {
      for (int i : ties[v]) {
        for (const Expr* f : {&sr.rows[i].first, &sr.rows[i].second}) {
          const auto it = merges.find(form_key(*f));
          if (it == merges.end()) continue;
          for (int j : it->second) {
            if (so.excluded_merges.insert(merge_key(sr.rows[j].first, sr.rows[j].second)).second) {
              ++rep.released_merges;
              ++released;
              merge_released = true;
            }
          }
        }
      }
      if (!so.excluded_vertex[v] && !ties[v].empty() &&
          (pick < 0 || sol.structure.vertex_gap[v] > sol.structure.vertex_gap[pick]))
        pick = v;
    }
    if (merge_released || pick < 0) continue;
    so.excluded_vertex[pick] = 1;
    ++rep.released_vertices;
    ++released;
  }
  return released;
}

// Sanitizes an input that failed the check (or is forced); `pa`/`check` describe the input.
Result<SanitizeResult> run(const ParamMesh& pm, const SeamlessCheck& input_check,
                           const SanitizeOptions& o, const Stopwatch& sw) {
  const Logger& log = o.logger;
  if (!input_check.inverted_tets.empty() || !input_check.degenerate_tets.empty())
    return flipped_error("input", input_check, ErrorCode::InvalidInput);

  Working w;
  w.value = pm.chart;
  w.value_d = pm.chart_d;
  w.floor = o.snap_absolute * bbox_diagonal(pm);
  if (auto issues = snap_faces(pm, w, o); !issues.empty()) return snap_error(issues, o);
  if (o.recharts) recharts(pm, w, o.identity_tolerance);
  EdgeStructure es = classify_edges(pm, w, o);
  if (!es.issues.empty()) return snap_error(es.issues, o);
  log.verbose("sanitize: snapped " + std::to_string(pm.mesh.n_faces()) + " faces in " +
              std::to_string(sw.seconds()) + " s");

  SystemOptions so;
  so.identity_tolerance = o.identity_tolerance;
  so.floor = w.floor;
  so.double_grid = o.double_grid;
  so.keep_untouched = !w.recharted;
  so.structure_tolerance = o.structure_tolerance;
  so.structure_merges = o.structure_merges;
  so.structure_noise = o.structure_noise;
  so.singular = &es.singular;
  std::vector<EdgeAlignment> constraints = es.constraints;
  SanitizeResult res;
  SanitizeReport& rep = res.report;
  rep.ran = true;
  rep.recharted = w.recharted;
  rep.bbox_diagonal = bbox_diagonal(pm);
  rep.structure.tolerance = o.structure_tolerance;
  int edge_rounds = 0, structure_rounds = 0;
  for (;;) {
    SystemSolution sol = solve_system(pm, w, constraints, so);
    log.verbose("sanitize: " + std::to_string(sol.cut_sheets) + " cut sheets, " +
                std::to_string(sol.boundary_sheets + sol.feature_sheets) + " aligned sheets, " +
                std::to_string(sol.equations) + " node equations (rank " +
                std::to_string(sol.rank) + "), " + std::to_string(sw.seconds()) + " s");
    if (so.structure_tolerance > 0) {
      log.verbose("sanitize: structure: tolerance " + sci(sol.structure.tolerance) + " (absolute " +
                  sci(sol.structure.tolerance_absolute) + ", noise " + sci(sol.structure.noise) +
                  "), " + std::to_string(sol.structure.planes) + " planes, " +
                  std::to_string(sol.structure.vertex_rows) + " vertex ties, " +
                  std::to_string(sol.structure.merge_rows) + " plane merges, " +
                  std::to_string(sol.structure.near_misses) + " near misses");
    }
    ParamMesh out = pm;
    out.chart = std::move(sol.value);
    for (std::size_t i = 0; i < out.chart.size(); ++i) out.chart_d[i] = to_double(out.chart[i]);
    ParamAnalysis pa = analyze(out);
    SeamlessCheck c = check_truly_seamless(out, pa, o.align_walls);
    if (!c.inverted_tets.empty() || !c.degenerate_tets.empty()) {
      // Slivers thinner than the noise flip under the mean of their vertices' copies: move those
      // vertices within the freedom the equations leave (repair.cpp), then check again.
      const OrientationRepair fix = repair_orientation(pm.mesh, sol, w.noise, out.chart);
      log.info("sanitize: " + std::to_string(fix.bad_before) +
               " flipped or degenerate tets after the solve; moved " +
               std::to_string(fix.moved_vertices) +
               " vertices within their free coordinates (max " + sci(fix.max_move) + "), " +
               std::to_string(fix.bad_after) + " left");
      if (fix.moved_vertices > 0) {
        rep.repaired_vertices += fix.moved_vertices;
        rep.repaired_tets += fix.bad_before - fix.bad_after;
        for (std::size_t i = 0; i < out.chart.size(); ++i) out.chart_d[i] = to_double(out.chart[i]);
        pa = analyze(out);
        c = check_truly_seamless(out, pa, o.align_walls);
      }
    }
    const bool structure_used =
        so.structure_tolerance > 0 && sol.structure.vertex_rows + sol.structure.merge_rows > 0;
    if (!c.ok() && structure_used && structure_rounds < kStructureRounds) {
      // The ties to the structure are a refinement, never a reason to fail. Each element that
      // fails the check releases the plane merges of the planes its tet's vertices are tied to
      // (two walls that were close but distinct: merging them flattened the tets between), or
      // else its tied vertex with the largest gap; persisting failures drop all merges, then the
      // whole snapping.
      ++structure_rounds;
      const int released = release_structure(pm, c, sol, so, rep.structure);
      const bool other = !c.non_seamless_faces.empty() || !c.undecided_edges.empty();
      if (structure_rounds == kStructureRounds - 1 || other) {
        so.structure_tolerance = 0;
        rep.structure.dropped = true;
      } else if (released == 0 || structure_rounds == kStructureRounds - 2) {
        so.structure_merges = false;
        rep.structure.merges_dropped = true;
      }
      log.info("sanitize: snapping to the structure left " + c.message() +
               "; solving again with fewer ties");
      continue;
    }
    if (!c.ok()) {
      if (!c.inverted_tets.empty() || !c.degenerate_tets.empty())
        return flipped_error("sanitized map", c, ErrorCode::SanitizeFailed);
      const bool only_edges = c.non_seamless_faces.empty() && c.unaligned_faces.empty() &&
                              c.unaligned_feature_edges.empty();
      if (edge_rounds++ > 0 || !only_edges)
        return failure(
            "sanitized map fails the exact check: " + c.message(),
            c.non_seamless_faces.empty() ? c.unaligned_singular_edges : c.non_seamless_faces);
      // Singular edges that the equations do not align (identity holonomy with a non-flat
      // angle): align them explicitly along their dominant direction and solve once more.
      std::vector<int> edges = c.unaligned_singular_edges;
      edges.insert(edges.end(), c.undecided_edges.begin(), c.undecided_edges.end());
      for (int e : edges) {
        EdgeAlignment a;
        SnapIssue issue;
        if (!edge_alignment(pm, w, e, o, a, issue)) return snap_error({issue}, o);
        constraints.push_back(a);
      }
      rep.extra_edge_constraints = static_cast<int>(edges.size());
      log.info("sanitize: aligning " + std::to_string(edges.size()) +
               " singular edges explicitly and solving again");
      continue;
    }
    const int interior = pm.mesh.n_faces() - pm.mesh.n_boundary_faces();
    if (!w.recharted && 2 * sol.cut_faces > interior) {
      log.info("sanitize: " + std::to_string(sol.cut_faces) + " of " + std::to_string(interior) +
               " interior faces are cut faces (many small charts); re-charting (--recharts) "
               "would make the system much smaller");
    }
    rep.cut_faces = sol.cut_faces;
    rep.cut_sheets = sol.cut_sheets;
    rep.boundary_sheets = sol.boundary_sheets;
    rep.feature_sheets = sol.feature_sheets;
    rep.sectors = sol.sectors;
    rep.nodes = sol.nodes;
    rep.node_sectors = sol.node_sectors;
    rep.equations = sol.equations;
    rep.unknowns = sol.unknowns;
    rep.rank = sol.rank;
    count_branches(pm, sol, es, rep.branch_edges, rep.branches);
    // Displacement against the input in the same (possibly re-charted, i.e. rigidly moved) chart.
    // (In doubles: a measurement, accurate to ~1e-16 of the parameter magnitude.)
    for (std::size_t i = 0; i < out.chart.size(); ++i)
      rep.max_displacement = std::max(rep.max_displacement, norm(out.chart_d[i] - w.value_d[i]));
    rep.max_displacement_relative =
        rep.bbox_diagonal > 0 ? rep.max_displacement / rep.bbox_diagonal : 0;
    rep.double_exact = is_double_exact(out);
    {
      StructureReport& sr = rep.structure;
      const StructureStats& st = sol.structure;
      sr.tolerance = st.tolerance;
      sr.tolerance_absolute = st.tolerance_absolute;
      sr.noise = st.noise;
      sr.planes = st.planes;
      sr.visits = st.visits;
      sr.truncated = st.truncated;
      sr.near_misses = st.near_misses;
      sr.vertex_rows = st.vertex_rows;
      sr.merge_rows = st.merge_rows;
    }
    rep.verification = std::move(c);
    res.mesh = std::move(out);
    res.analysis = std::move(pa);
    break;
  }
  rep.already_seamless = input_check.ok();
  rep.seconds = sw.seconds();
  log.verbose("sanitize: ran, max displacement " + sci(rep.max_displacement) + " (" +
              sci(rep.max_displacement_relative) + " of bbox), " + std::to_string(rep.sheets()) +
              " sheets, " + std::to_string(rep.nodes) + " nodes, " + std::to_string(rep.seconds) +
              " s");
  return res;
}

// An exactly seamless map from floating-point data still needs the snapping to the structure if a
// vertex or a plane lies within the tolerance of a wall plane without being on it. A map written
// with exact rationals (p/q tokens, e.g. the MC3D samples) is taken as its author's exact intent.
bool near_structure(const ParamMesh& pm, const ParamAnalysis& pa, const SanitizeOptions& o) {
  if (!(o.structure_tolerance > 0) || pm.rational_tokens) return false;
  if (!pa.unaligned_singular_edges.empty() || !pa.undecided_edges.empty()) return false;
  const bool near = structure_near_misses(pm, pa, o.structure_tolerance, 64) > 0;
  if (near)
    o.logger.verbose("sanitize: the map is truly seamless but has vertices near its wall planes");
  return near;
}

}  // namespace

// For a map that passes the check: the snapping to the structure if it has near misses; nothing
// (an empty result) if it has none, if the snapping changes nothing, or if it fails (the map is
// valid as it is, the snapping only a refinement).
std::optional<SanitizeResult> snap_seamless(const ParamMesh& pm, const ParamAnalysis& pa,
                                            const SeamlessCheck& check, const SanitizeOptions& o,
                                            const Stopwatch& sw) {
  if (!near_structure(pm, pa, o)) return std::nullopt;
  auto r = run(pm, check, o, sw);
  if (!r) {
    o.logger.info("sanitize: snapping to the structure failed, the map is used as it is: " +
                  r.error().message);
    return std::nullopt;
  }
  if (r->mesh.chart == pm.chart) return std::nullopt;
  return std::move(r).value();
}

Result<SanitizeResult> sanitize(const ParamMesh& pm, const SanitizeOptions& o) {
  Stopwatch sw;
  ParamAnalysis pa = analyze(pm);
  SeamlessCheck check = check_truly_seamless(pm, pa, o.align_walls);
  if (check.ok() && !o.force) {
    if (auto snapped = snap_seamless(pm, pa, check, o, sw)) return std::move(*snapped);
    SanitizeResult res;
    res.mesh = pm;
    res.analysis = std::move(pa);
    SanitizeReport& rep = res.report;
    rep.already_seamless = true;
    rep.bbox_diagonal = bbox_diagonal(pm);
    rep.double_exact = is_double_exact(pm);
    rep.verification = std::move(check);
    rep.seconds = sw.seconds();
    return res;
  }
  if (!check.ok()) o.logger.verbose("sanitize: input is not truly seamless: " + check.message());
  return run(pm, check, o, sw);
}

std::string SanitizeSummary::line() const {
  char buf[240];
  if (ran) {
    std::snprintf(buf, sizeof buf,
                  "sanitize: ran, max displacement %.2g (%.2g of bbox), %d vertex ties and %d "
                  "plane merges to the structure, %.2f s",
                  max_displacement, max_displacement_relative, structure.vertex_rows,
                  structure.merge_rows, seconds);
  } else {
    std::snprintf(buf, sizeof buf, "sanitize: skipped (already truly seamless), %.2f s", seconds);
  }
  return buf;
}

Result<SanitizeSummary> ensure_truly_seamless(ParamMesh& pm, const SanitizeOptions& o,
                                              ParamAnalysis* analysis) {
  Stopwatch sw;
  ParamAnalysis pa = analyze(pm);
  SeamlessCheck check = check_truly_seamless(pm, pa, o.align_walls);
  SanitizeSummary s;
  std::optional<SanitizeResult> r;
  if (check.ok() && !o.force) {
    r = snap_seamless(pm, pa, check, o, sw);
    if (!r) {
      if (analysis) *analysis = std::move(pa);
      s.seconds = sw.seconds();
      return s;
    }
  } else {
    auto ran = run(pm, check, o, sw);
    if (!ran) return ran.error();
    r = std::move(ran).value();
  }
  s.ran = true;
  s.max_displacement = r->report.max_displacement;
  s.max_displacement_relative = r->report.max_displacement_relative;
  s.seconds = r->report.seconds;
  s.structure = r->report.structure;
  pm = std::move(r->mesh);
  if (analysis) *analysis = std::move(r->analysis);
  return s;
}

bool is_double_exact(const ParamMesh& pm) {
  for (const Vec3Q& x : pm.chart) {
    for (int c = 0; c < 3; ++c) {
      const double d = x[c].get_d();
      if (!std::isfinite(d) || Rational(d) != x[c]) return false;
    }
  }
  return true;
}

}  // namespace hexquant
