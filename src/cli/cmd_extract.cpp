// SPDX-License-Identifier: MIT
// hexquant extract IGM.hexex -o OUT.(mesh|vtk|ovm): hex extraction, quality and validity report.
#include <cstdio>

#include "cli/common.h"
#include "cli/extract_report.h"
#include "extract/extract.h"
#include "io/files.h"
#include "pipeline/pipeline.h"

namespace hexquant::cli {
namespace {

struct ExtractCliOptions {
  CommonOptions common;
  std::string input, output;
  bool force = false;
  bool require_positive = false;
  int density = 1;
  double hausdorff_accuracy = 0.01;
  std::string method = "auto";
};

int run_extract(const ExtractCliOptions& o) {
  Stopwatch total, sw;
  const Logger log = o.common.logger();
  Json stage = Json::object();
  if (int rc = check_output_names({o.input}, {o.output}, o.force, o.common)) return rc;
  auto format = hex_format_for(o.output);
  if (!format) return report_error(format.error(), o.common);
  OutputTransaction outputs;  // committed after the report is built

  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  // Coordinates beyond +-1e100 overflow the hex mesh's measures (inverted 3D tets are accepted:
  // the hex mesh produced is checked).
  if (auto ok = check_meshing_input(*pm, /*allow_inverted=*/true); !ok)
    return report_error(ok.error(), o.common);
  if (o.density > 1) *pm = scale_map(*pm, o.density);  // K^3 hexes per integer cell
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
  eo.method = o.method == "raster"   ? ExtractMethod::Raster
              : o.method == "pieces" ? ExtractMethod::Pieces
                                     : ExtractMethod::Auto;
  eo.logger = log;
  auto ex = extract_hex_mesh(*pm, pa, eo);
  if (!ex) return report_error(ex.error(), o.common);
  stage["extract"] = sw.seconds();
  sw.reset();
  if (!ex->stats.igm.grid_ok()) log.info("warning: --force: " + ex->stats.igm.grid_reason);

  const MapReference ref = map_reference(*pm, pa);
  CheckOptions co;
  co.hausdorff_accuracy = o.hausdorff_accuracy;
  const HexMeshReport rep = check_hex_mesh(ex->mesh, ref, co);
  stage["check"] = sw.seconds();
  log.info(std::string("checks: ") + (rep.valid_mesh ? "valid" : "INVALID") +
           ", min scaled Jacobian " + std::to_string(rep.quality.min_sj) + " in " +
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

  Json j = hex_report_json(o.input, o.output, ex->stats, ex->mesh, rep, ref);
  j["density"] = o.density;
  j["written"] = written;
  j["ok"] = pass;
  j["stage_seconds"] = stage;
  j["seconds"] = total.seconds();
  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common);
  if (o.common.json) {
    print_json(j);
  } else {
    print_hex_report(j);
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
  cmd->add_option("IGM", o->input, "Input .hexex integer-grid map")->required();
  cmd->add_option("-o,--output", o->output,
                  "Output hex mesh; the format follows the extension: .mesh (MEDIT, hex-only, "
                  "opens in HexaLab/Gmsh), .vtk (VTK legacy ASCII), .ovm (OpenVolumeMesh ASCII)")
      ->required();
  cmd->add_flag("--force", o->force,
                "Extract even if the input is not an integer-grid map, and write the output even "
                "if it fails a check (the exit code still reports the failure)");
  cmd->add_option("--method", o->method,
                  "auto (default): the rasterizing extractor for locally injective maps, the "
                  "defect-tolerant piece extractor otherwise; raster or pieces: that one only")
      ->check(CLI::IsMember({"auto", "raster", "pieces"}));
  cmd->add_flag("--require-positive", o->require_positive,
                "Also fail (exit 1) if a hex has a non-positive scaled Jacobian");
  cmd->add_option("--density", o->density,
                  "Sub-integer resolution (paper Sec. 7.2.1): K hexes per parametric unit along "
                  "every axis, K^3 per integer cell (the map is scaled by K, which keeps it an "
                  "integer-grid map; every check applies to the scaled map)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--hausdorff-accuracy", o->hausdorff_accuracy,
                  "Relative accuracy of the one-sided Hausdorff distance: refined until its proven "
                  "upper bound is within this fraction of the realized value (default 0.01; or "
                  "within 1e-4 x the bbox diagonal)")
      ->check(CLI::Range(1e-6, 1.0));
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_extract(*o); }});
}

}  // namespace hexquant::cli
