// SPDX-License-Identifier: MIT
#include "cli/optimize_report.h"

#include <algorithm>

namespace hexquant::cli {

Json geometry_json(const GeometryStats& g) {
  Json j = Json::object();
  j["min_scaled_jacobian"] = g.quality.min_sj;
  j["mean_scaled_jacobian"] = g.quality.mean_sj;
  j["min_scaled_jacobian_centre"] = g.quality.min_sj_centre;
  j["mean_scaled_jacobian_centre"] = g.quality.mean_sj_centre;
  j["negative_jacobian_hexes"] = g.quality.negative;
  j["nonpositive_jacobian_hexes"] = g.quality.nonpositive;
  Json hist = Json::array();
  for (int c : g.quality.histogram) hist.push_back(c);
  j["scaled_jacobian_histogram"] = hist;
  j["certified_hexes"] = g.certified;
  j["invalid_hexes"] = g.invalid;
  j["undecided_hexes"] = g.undecided;
  j["corner_invalid_hexes"] = g.corner_negative;
  j["certified_by_tets58"] = g.certified_by_tets58;
  j["hex_volume"] = g.volume;
  j["volume_ratio"] = g.volume_ratio;
  j["hausdorff"] = g.hausdorff;
  j["hausdorff_upper"] = g.hausdorff_upper;
  j["hausdorff_relative"] = g.hausdorff_relative;
  j["max_surface_distance_relative"] = g.max_surface_distance;
  return j;
}

Json optimize_report_json(const OptimizeReport& r) {
  Json j = Json::object();
  j["before"] = geometry_json(r.before);
  j["after"] = geometry_json(r.after);
  j["vertices"] = r.vertices;
  j["boundary_vertices"] = r.boundary_vertices;
  j["feature_vertices"] = r.feature_vertices;
  j["fixed_vertices"] = r.corner_vertices;
  j["moved_vertices"] = r.moved_vertices;
  j["rounds"] = r.rounds;
  j["untangle_calls"] = r.untangle_calls;
  j["newton_iterations"] = r.newton_iterations;
  Json eps = Json::array();
  for (double e : r.eps_schedule) eps.push_back(e);
  j["eps_schedule"] = eps;
  j["snaps_backtracked"] = r.snaps_backtracked;
  j["snaps_refused"] = r.snaps_refused;
  j["reverted_vertices"] = r.reverted_vertices;
  j["off_surface_vertices"] = r.off_surface_vertices;
  Json recovery{{"hausdorff_budget", r.hausdorff_budget},
                {"recovered_vertices", r.recovered_vertices},
                {"quads_over_budget", r.quads_over_budget},
                {"volume_error_grew", r.volume_error_grew}};
  Json limited = Json::array();
  for (int v : r.positivity_limited_vertices)
    if (limited.size() < 1000) limited.push_back(v);
  recovery["positivity_limited_vertices"] = limited;
  j["boundary_recovery"] = recovery;
  Json unfixed = Json::array();
  Json reasons = Json::object();
  for (const auto& u : r.unfixed) {
    if (unfixed.size() < 1000)
      unfixed.push_back({{"hex", u.hex}, {"reason", u.reason}, {"sj", u.sj}});
    reasons[u.reason] = reasons.value(u.reason, 0) + 1;
  }
  j["unfixed_hexes"] = static_cast<int>(r.unfixed.size());
  j["unfixed_reasons"] = reasons;
  j["unfixed"] = unfixed;
  j["stop_reason"] = r.stop_reason;
  Json secs = Json::object();
  for (const auto& [name, s] : r.seconds) secs[name] = s;
  j["phase_seconds"] = secs;
  j["seconds"] = r.total_seconds;
  j["cpu_seconds"] = r.total_cpu_seconds;
  return j;
}

}  // namespace hexquant::cli
