// SPDX-License-Identifier: MIT
// hexquant extract IGM.hexex -o OUT.(mesh|vtk|ovm): hex extraction, quality and validity report.
#include <cstdio>

#include "cli/common.h"
#include "extract/extract.h"

namespace hexquant::cli {
namespace {

struct ExtractCliOptions {
  CommonOptions common;
  std::string input, output;
  bool force = false;
  bool require_positive = false;
  int hausdorff_samples = 3;
};

Json valence_json(const std::map<std::pair<bool, int>, std::int64_t>& m) {
  Json j = Json::object();
  j["interior"] = Json::object();
  j["boundary"] = Json::object();
  for (const auto& [k, n] : m) j[k.first ? "boundary" : "interior"][std::to_string(k.second)] = n;
  return j;
}

Json report_json(const ExtractCliOptions& o, const ExtractStats& st, const HexMesh& hm,
                 const HexMeshReport& rep, const MapReference& ref) {
  const QualityStats& q = rep.quality;
  Json j = Json::object();
  j["file"] = o.input;
  j["output"] = o.output;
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
  for (int b = 0; b <= QualityStats::kBins; ++b) edges.push_back(-1.0 + 2.0 * b / QualityStats::kBins);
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
  Json in = Json::object();
  in["tets"] = st.tets;
  in["proper_tets"] = st.proper_tets;
  in["inverted_tets"] = st.inverted_tets;
  in["degenerate_tets"] = st.degenerate_tets;
  in["integer_grid_map"] = st.igm.ok();
  in["igm_problem"] = st.igm.first_problem;
  in["non_integer_translations"] = st.igm.non_integer_translations;
  in["non_seamless_faces"] = st.igm.non_seamless_faces;
  in["off_grid_singular_edges"] = st.igm.off_grid_singular_edges + st.igm.unaligned_singular_edges;
  in["off_grid_boundary_faces"] = st.igm.off_grid_boundary_faces + st.igm.unaligned_boundary_faces;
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
  j["extraction"] = sk;
  return j;
}

void print_table(const Json& j) {
  auto row = [](const std::string& k, const std::string& v) {
    std::printf("  %-30s %s\n", k.c_str(), v.c_str());
  };
  std::printf("%s -> %s\n", j["file"].get<std::string>().c_str(),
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

int run_extract(const ExtractCliOptions& o) {
  Stopwatch total, sw;
  const Logger log = o.common.logger();
  Json stage = Json::object();
  auto format = hex_format_for(o.output);
  if (!format) return report_error(format.error(), o.common);

  auto pm = load_param_mesh(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  stage["read"] = sw.seconds();
  log.info("read " + o.input + ": " + std::to_string(pm->mesh.n_tets()) + " tets in " +
           std::to_string(stage["read"].get<double>()) + " s");
  sw.reset();
  const ParamAnalysis pa = analyze(*pm);
  stage["analyze"] = sw.seconds();
  log.info("analysis: " + std::to_string(pa.singular_edges.size()) + " singular edges, " +
           std::to_string(pa.inverted_tets) + " inverted and " +
           std::to_string(pa.degenerate_tets) + " degenerate tets in " +
           std::to_string(stage["analyze"].get<double>()) + " s");
  sw.reset();

  ExtractOptions eo;
  eo.force = o.force;
  eo.logger = log;
  auto ex = extract_hex_mesh(*pm, pa, eo);
  if (!ex) return report_error(ex.error(), o.common);
  stage["extract"] = sw.seconds();
  sw.reset();
  if (!ex->stats.igm.ok()) log.info("warning: --force: " + ex->stats.igm.first_problem);

  const MapReference ref = map_reference(*pm, pa);
  CheckOptions co;
  co.hausdorff_samples = o.hausdorff_samples;
  const HexMeshReport rep = check_hex_mesh(ex->mesh, ref, co);
  stage["check"] = sw.seconds();
  log.info(std::string("checks: ") + (rep.valid_mesh ? "valid" : "INVALID") + ", min scaled Jacobian " +
           std::to_string(rep.quality.min_sj) + " in " +
           std::to_string(stage["check"].get<double>()) + " s");
  sw.reset();

  const bool positive_ok = !o.require_positive || rep.quality.nonpositive == 0;
  const bool pass = rep.valid_mesh && positive_ok;
  bool written = false;
  if (pass || o.force) {
    auto w = write_hex_mesh(o.output, ex->mesh);
    if (!w) return report_error(w.error(), o.common);
    written = true;
  }
  stage["write"] = sw.seconds();

  Json j = report_json(o, ex->stats, ex->mesh, rep, ref);
  j["written"] = written;
  j["ok"] = pass;
  j["stage_seconds"] = stage;
  j["seconds"] = total.seconds();
  if (o.common.json) {
    print_json(j);
  } else {
    print_table(j);
  }
  if (!pass) {
    std::string failed;
    for (const auto& c : rep.checks)
      if (!c.pass) failed += (failed.empty() ? "" : "; ") + c.name + " (" + c.detail + ")";
    if (!positive_ok)
      failed += (failed.empty() ? "" : "; ") + std::to_string(rep.quality.nonpositive) +
                " hexes with non-positive scaled Jacobian";
    std::fprintf(stderr, "verdict: the hex mesh failed its checks: %s; %s\n", failed.c_str(),
                 written ? ("written anyway (--force) to " + o.output).c_str()
                         : "nothing written (use --force to write it anyway)");
    return kCheckFailed;
  }
  return kOk;
}

}  // namespace

void register_extract(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<ExtractCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "extract",
      "Extract the hex mesh of an integer-grid map (the pre-image of the integer grid, decided "
      "exactly), check it and write it. Reports hexes, vertices, scaled Jacobians (Knupp's "
      "8-corner value is the headline; the Verdict/HexaLab variant with the centre sample is "
      "given too), a histogram, the structural checks and what was skipped. Exit code 0 only if "
      "every check passed; 1 otherwise (then nothing is written unless --force); 3 if the input "
      "is not an integer-grid map (unless --force)");
  cmd->add_option("IGM", o->input, "Input .hexex integer-grid map")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output,
                  "Output hex mesh; the format follows the extension: .mesh (MEDIT, hex-only, "
                  "opens in HexaLab/Gmsh), .vtk (VTK legacy ASCII), .ovm (OpenVolumeMesh ASCII)")
      ->required();
  cmd->add_flag("--force", o->force,
                "Extract even if the input is not an integer-grid map, and write the output even "
                "if it fails a check (the exit code still reports the failure)");
  cmd->add_flag("--require-positive", o->require_positive,
                "Also fail (exit 1) if a hex has a non-positive scaled Jacobian");
  cmd->add_option("--hausdorff-samples", o->hausdorff_samples,
                  "Samples per boundary-quad direction for the Hausdorff distance (default 3)")
      ->check(CLI::Range(2, 64));
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_extract(*o); }});
}

}  // namespace hexquant::cli
