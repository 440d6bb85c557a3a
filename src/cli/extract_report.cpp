// SPDX-License-Identifier: MIT
#include "cli/extract_report.h"

#include <cstdio>

namespace hexquant::cli {
namespace {

Json valence_json(const std::map<std::pair<bool, int>, std::int64_t>& m) {
  Json j = Json::object();
  j["interior"] = Json::object();
  j["boundary"] = Json::object();
  for (const auto& [k, n] : m) j[k.first ? "boundary" : "interior"][std::to_string(k.second)] = n;
  return j;
}

}  // namespace

Json hex_report_json(const std::string& input, const std::string& output, const ExtractStats& st,
                     const HexMesh& hm, const HexMeshReport& rep, const MapReference& ref) {
  const QualityStats& q = rep.quality;
  Json j = Json::object();
  j["file"] = input;
  j["output"] = output;
  j["hexes"] = hm.n_hexes();
  j["vertices"] = hm.n_vertices();
  j["min_scaled_jacobian"] = q.min_sj;
  j["mean_scaled_jacobian"] = q.mean_sj;
  j["min_scaled_jacobian_centre"] = q.min_sj_centre;
  j["mean_scaled_jacobian_centre"] = q.mean_sj_centre;
  j["negative_jacobian_hexes"] = q.negative;
  j["nonpositive_jacobian_hexes"] = q.nonpositive;
  Json hist = Json::object();
  Json edges = Json::array(), counts = Json::array();
  for (int b = 0; b <= QualityStats::kBins; ++b)
    edges.push_back(-1.0 + 2.0 * b / QualityStats::kBins);
  for (int c : q.histogram) counts.push_back(c);
  hist["edges"] = edges;
  hist["counts"] = counts;
  j["scaled_jacobian_histogram"] = hist;
  j["valid_mesh"] = rep.valid_mesh;
  j["parametric_volume"] = ref.parametric_volume.get_d();
  j["parametric_volume_exact"] = to_string(ref.parametric_volume);
  Json checks = Json::object();
  for (const auto& c : rep.checks) checks[c.name] = {{"pass", c.pass}, {"detail", c.detail}};
  j["checks"] = checks;
  j["interior_quads"] = rep.interior_quads;
  j["boundary_quads"] = rep.boundary_quads;
  j["hex_edges"] = rep.edges;
  j["hex_singular_edges"] = valence_json(rep.singular_edges);
  j["hex_volume"] = rep.hex_volume;
  j["tet_volume"] = rep.tet_volume;
  j["volume_ratio"] = rep.tet_volume != 0 ? rep.hex_volume / rep.tet_volume : 0.0;
  j["hausdorff"] = rep.hausdorff;
  j["hausdorff_relative"] = rep.hausdorff_relative;
  j["hausdorff_upper"] = rep.hausdorff_upper;
  j["hausdorff_converged"] = rep.hausdorff_converged;
  Json in = Json::object();
  in["tets"] = st.tets;
  in["proper_tets"] = st.proper_tets;
  in["inverted_tets"] = st.inverted_tets;
  in["degenerate_tets"] = st.degenerate_tets;
  in["integer_grid_map"] = st.igm.grid_ok();
  in["igm_problem"] = st.igm.grid_reason;
  in["non_integer_translations"] = st.igm.non_integer_transitions;
  in["non_seamless_faces"] = st.igm.non_seamless_faces;
  in["off_grid_singular_edges"] =
      st.igm.non_integer_singular_edges + st.igm.unaligned_singular_edges;
  in["off_grid_boundary_faces"] =
      st.igm.non_integer_boundary_faces + st.igm.unaligned_boundary_faces;
  j["input"] = in;
  Json sk = Json::object();
  sk["cells"] = st.cells;
  sk["skipped_cells"] = st.skipped_cells();
  sk["near_inverted"] = st.skipped_cells_near_inverted;
  sk["open"] = st.skipped_cells_open;
  sk["inconsistent"] = st.skipped_cells_inconsistent;
  sk["repeated_vertex"] = st.skipped_cells_repeated_vertex;
  sk["oversized_tets"] = st.oversized_tets;
  sk["merged_vertices"] = st.merged_vertices;
  sk["bridged_degenerate_faces"] = st.bridged_degenerate_faces;
  sk["pieces"] = st.pieces;
  sk["exact_fallback_tets"] = st.exact_fallback_tets;
  sk["method"] = st.method;
  if (!st.raster_fallback.empty()) sk["raster_fallback"] = st.raster_fallback;
  sk["grid_points"] = st.grid_points;
  j["extraction"] = sk;
  return j;
}

void print_hex_report(const Json& j) {
  auto row = [](const std::string& k, const std::string& v) {
    out_printf("  %-30s %s\n", k.c_str(), v.c_str());
  };
  out_printf("%s -> %s\n", j["file"].get<std::string>().c_str(),
             j["output"].get<std::string>().c_str());
  for (const char* k : {"hexes", "vertices", "min_scaled_jacobian", "mean_scaled_jacobian",
                        "min_scaled_jacobian_centre", "mean_scaled_jacobian_centre",
                        "negative_jacobian_hexes", "parametric_volume_exact", "hex_volume",
                        "tet_volume", "volume_ratio", "hausdorff", "hausdorff_relative"}) {
    row(k, j[k].dump());
  }
  const Json& h = j["scaled_jacobian_histogram"];
  std::string hist;
  for (std::size_t b = 0; b < h["counts"].size(); ++b)
    hist += (b ? " " : "") + h["counts"][b].dump();
  row("SJ histogram [-1,1] x10", hist);
  for (auto& [k, v] : j["hex_singular_edges"].items()) {
    std::string s;
    for (auto& [val, n] : v.items()) s += (s.empty() ? "" : ", ") + n.dump() + " x valence " + val;
    row("singular edges (" + k + ")", s.empty() ? "none" : s);
  }
  for (auto& [k, v] : j["extraction"].items()) row("extraction." + k, v.dump());
  for (auto& [k, v] : j["checks"].items())
    row("check " + k, std::string(v["pass"].get<bool>() ? "pass" : "FAIL") + ": " +
                          v["detail"].get<std::string>());
  row("valid_mesh", j["valid_mesh"].get<bool>() ? "yes" : "no");
  row("written", j["written"].get<bool>() ? "yes" : "no");
  std::string t;
  for (auto& [k, v] : j["stage_seconds"].items()) t += (t.empty() ? "" : ", ") + k + " " + v.dump();
  row("seconds", j["seconds"].dump() + " (" + t + ")");
}

}  // namespace hexquant::cli
