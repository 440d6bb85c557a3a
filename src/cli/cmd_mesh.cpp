// SPDX-License-Identifier: MIT
// hexquant mesh IN.hexex -o OUT.mesh: the whole pipeline (src/pipeline) in one command.
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "cli/blockwise_report.h"
#include "cli/common.h"
#include "cli/extract_report.h"
#include "cli/igm_report.h"
#include "cli/optimize_report.h"
#include "cli/render_png.h"
#include "io/files.h"
#include "pipeline/pipeline.h"

namespace hexquant::cli {
namespace {

struct MeshCliOptions {
  CommonOptions common;
  std::string input, output, igm_output;
  double hexes = 0, scale = -1;  // scale < 0: not given (1)
  bool coarsest = false;
  double coarsest_max = 20000;
  std::string range = "integer", quantizer = "qgp", igm_method = "auto";
  bool walls_from_input = false, no_sanitize = false, keep_invalid = false;
  bool require_positive = false, no_optimize = false, force = false, allow_inverted_input = false;
  double time_limit = 300, hausdorff_accuracy = 0.01;
  PngCliOptions png;
};

ArcRange parse_range(const std::string& r) {
  return r == "positive"      ? ArcRange::Positive
         : r == "nonnegative" ? ArcRange::NonNegative
                              : ArcRange::Integer;
}

// --coarsest: the coarsest hex mesh that passes every check. s = 0 first (the paper's maximal
// coarseness; qgp only); if its map or mesh fails, the smallest target N found by searching
// upward in log N from 1 (doubling) and then bisecting between the last failing and the first
// passing target (find_coarsest_valid, which assumes validity monotone in N). Every evaluation is
// reported in `report`; the result is the passing run of smallest N, else the s = 0 (or last) run.
Result<PipelineResult> run_coarsest(const ParamMesh& pm, const PipelineOptions& po, double max_n,
                                    const Logger& log, Json& report) {
  Json evals = Json::array();
  std::optional<Result<PipelineResult>> best, fallback;
  double best_n = -1;
  std::map<double, bool> seen;
  auto evaluate = [&](double n) -> Result<bool> {
    if (auto it = seen.find(n); it != seen.end()) return it->second;
    PipelineOptions e = po;
    e.target_hexes = n;
    e.scale = 0;
    auto r = run_pipeline(pm, e);
    const bool ok = r && r->ok();
    Json ev = {{"target_hexes", n}, {"ok", ok}};
    if (r) {
      ev["scale"] = r->scale;
      ev["quantized_hexes"] = r->quantized_hexes();
      ev["hexes"] = r->mesh ? r->mesh->n_hexes() : 0;
      ev["failed_stage"] = r->failed_stage;
      ev["verdict"] = r->ok() ? "every check passed" : r->verdict;
    } else {
      ev["failed_stage"] = "error";
      ev["verdict"] = r.error().message;
    }
    log.info("coarsest: " + (n > 0 ? "N = " + std::to_string(n) : std::string("s = 0")) + ": " +
             (ok ? "every check passed" : ev["verdict"].get<std::string>()));
    evals.push_back(ev);
    seen[n] = ok;
    if (ok && (best_n < 0 || n < best_n)) {
      best = std::move(r);
      best_n = n;
    } else if (!ok && (!fallback || n == 0)) {
      fallback = std::move(r);
    }
    return ok;
  };
  bool done = po.quantizer == Quantizer::Qgp && evaluate(0).value();
  if (!done) {
    double lo = 0, hi = 1;
    while (hi <= max_n && !evaluate(hi).value()) {
      lo = hi;
      hi *= 2;
    }
    if (hi <= max_n && lo > 0) find_coarsest_valid(evaluate, lo, hi);
  }
  report = {{"coarsest_target_hexes", best ? Json(best_n) : Json(nullptr)},
            {"hexes", best ? Json((*best)->mesh ? (*best)->mesh->n_hexes() : 0) : Json(nullptr)},
            {"quantized_hexes", best ? Json((*best)->quantized_hexes()) : Json(nullptr)},
            {"evaluations", evals}};
  if (best) return std::move(*best);
  return std::move(*fallback);
}

int run_mesh(const MeshCliOptions& o) {
  Stopwatch total, sw;
  const Logger log = o.common.logger();
  if (int rc = check_output_names({o.input}, {o.output, o.igm_output}, o.force, o.common))
    return rc;
  auto format = hex_format_for(o.output);
  if (!format) return report_error(format.error(), o.common);
  if (auto p = check_png_options(o.png); !p) return report_error(p.error(), o.common);
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  if (int rc = check_target(*pm, o.scale >= 0 ? o.scale : 1.0, o.scale >= 0, o.hexes, o.common))
    return rc;
  const double read_s = sw.seconds();
  log.info("read: " + std::to_string(pm->mesh.n_tets()) + " tets from " + o.input);

  PipelineOptions po;
  po.quantizer = o.quantizer == "rounding" ? Quantizer::Rounding : Quantizer::Qgp;
  po.target_hexes = o.hexes;
  po.scale = o.scale >= 0 ? o.scale : 1.0;
  po.allow_inverted_input = o.allow_inverted_input;
  po.range = parse_range(o.range);
  po.sanitize = !o.no_sanitize;
  po.walls_from_input = o.walls_from_input;
  po.quantize_time_limit = o.time_limit;
  po.require_positive_jacobian = o.require_positive;
  po.optimize = !o.no_optimize;
  po.hex_check.hausdorff_accuracy = o.hausdorff_accuracy;
  po.optimization.hausdorff_accuracy = o.hausdorff_accuracy;
  po.igm_method = parse_igm_method(o.igm_method);
  po.logger = log;
  Json coarsest = nullptr;
  auto r = o.coarsest ? run_coarsest(*pm, po, o.coarsest_max, log, coarsest)
                      : run_pipeline(std::move(*pm), po);
  if (!r) return report_error(r.error(), o.common);

  // Every output of the command is staged here and committed together after the report is
  // built: a failed check (without --keep-invalid) or a failed write leaves nothing behind.
  OutputTransaction outputs;
  bool written = false;
  double write_s = 0;
  sw.reset();
  if (r->mesh && (r->ok() || o.keep_invalid)) {
    std::string png;  // rendered before anything is written
    if (!o.png.path.empty()) {
      const std::string name = o.input.substr(o.input.find_last_of('/') + 1);
      auto p = hex_mesh_png(*r->mesh, o.png, name + " (" + to_string(r->quantizer) + ")");
      if (!p) return report_error(p.error(), o.common);
      png = std::move(*p);
    }
    set_activity("writing " + o.output);
    if (auto w = write_hex_mesh(o.output, *r->mesh); !w) return report_error(w.error(), o.common);
    if (!o.png.path.empty()) {
      set_activity("writing " + o.png.path);
      if (auto w = write_file_atomic(o.png.path, png); !w) return report_error(w.error(), o.common);
      log.info("write: " + o.png.path);
    }
    if (!o.igm_output.empty() && r->igm) {
      set_activity("writing " + o.igm_output);
      auto w = write_hexex(o.igm_output, to_hexex(r->igm->map));
      if (!w) return report_error(w.error(), o.common);
    }
    written = true;
    write_s = sw.seconds();
  }

  Json j = Json::object();
  if (r->mesh && r->mesh_report) {
    j = hex_report_json(o.input, o.output, *r->extract_stats, *r->mesh, *r->mesh_report,
                        *r->reference);
  } else {
    j["file"] = o.input;
    j["output"] = o.output;
    j["hexes"] = 0;
    j["min_scaled_jacobian"] = nullptr;
    j["mean_scaled_jacobian"] = nullptr;
    j["negative_jacobian_hexes"] = nullptr;
    j["valid_mesh"] = false;
  }
  j["ok"] = r->ok();
  j["failed_stage"] = r->failed_stage;
  j["verdict"] = r->ok() ? "every check passed" : r->verdict;
  j["warnings"] = r->warnings;
  j["quantizer"] = to_string(r->quantizer);
  j["range"] = to_string(po.range);
  j["target_hexes"] = o.coarsest && coarsest["coarsest_target_hexes"].is_number()
                          ? coarsest["coarsest_target_hexes"].get<double>()
                          : o.hexes;
  j["coarsest"] = coarsest;
  j["scale"] = r->scale;
  j["quantized_hexes"] = r->quantized_hexes();
  j["input_tets"] = r->input_tets;
  j["tets"] = r->tets;
  j["sanitized"] = r->sanitized;
  j["sanitize_max_displacement"] = r->sanitize_max_displacement;
  {
    Json sz = Json::object();  // the same object as the other commands report
    sz["ran"] = r->sanitized;
    sz["skipped"] = o.no_sanitize;
    sz["max_displacement"] = r->sanitize_max_displacement;
    double secs = 0;
    for (const auto& st : r->stages)
      if (st.name == "sanitize") secs = st.seconds;
    sz["seconds"] = secs;
    j["sanitize"] = sz;
  }
  if (r->quantizer == Quantizer::Qgp) {
    Json c = Json::object();
    c["blocks"] = r->blocks;
    c["patches"] = r->patches;
    c["arcs"] = r->arcs;
    c["nodes"] = r->nodes;
    j["complex"] = c;
    if (r->quantization) {
      Json q = Json::object();
      q["valid"] = r->quantization_check.valid;
      q["optimal"] = r->quantization->optimal;
      q["objective"] = r->quantization->objective;
      q["zero_arcs"] = r->quantization->zero_arcs;
      q["negative_arcs"] = r->quantization->negative_arcs;
      q["iterations"] = r->quantization->iterations;
      q["checker_rounds"] = r->quantization->checker_rounds;
      q["path_constraints"] = r->path_constraints;
      j["quantization"] = q;
    }
  }
  if (r->igm) {
    const IgmReport& ir = r->igm->report;
    Json g = Json::object();
    g["valid_igm"] = ir.valid_igm;
    g["inverted_tets_before"] = ir.inverted_tets_before;
    g["inverted_tets"] = ir.inverted_tets;
    g["min_det"] = ir.min_det;
    g["mean_det"] = ir.mean_det;
    g["stiffening_iterations"] = ir.stiffening_iterations;
    // The global map's own report (untangling, refinement, step seconds; its "method" is the
    // global solver's) and then the pipeline's choice: "global" or "blockwise".
    const Json method = igm_method_json(ir);
    for (const auto& [k, v] : method.items()) g[k == "method" ? "global_method" : k] = v;
    add_igm_method_json(*r, g);
    j["igm"] = g;
  }
  if (r->optimize_report) {
    Json opt = optimize_report_json(*r->optimize_report);
    opt["ran"] = true;
    j["optimize"] = opt;
  } else {
    j["optimize"] = {{"ran", false}};
  }
  j["written"] = written;
  if (!o.png.path.empty()) j["png"] = written ? Json(o.png.path) : Json(nullptr);
  Json stages = Json::object();
  stages["read"] = read_s;
  for (const auto& s : r->stages) stages[s.name] = s.seconds;
  if (written) stages["write"] = write_s;
  j["stage_seconds"] = stages;
  j["seconds"] = total.seconds();

  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common);
  if (written) log.info("write: " + o.output + (o.igm_output.empty() ? "" : ", " + o.igm_output));
  if (o.common.json) {
    print_json(j);
  } else if (r->mesh && r->mesh_report) {
    print_hex_report(j);
  }
  if (!r->ok()) {
    log.info("FAILED at stage " + r->failed_stage + ": " + r->verdict +
             (written ? " (mesh written anyway: --keep-invalid)" : " (nothing written)"));
    return kCheckFailed;
  }
  for (const auto& w : r->warnings) log.info("warning: " + w);
  log.info("done: " + std::to_string(r->mesh->n_hexes()) + " hexes, every check passed, " +
           std::to_string(j["seconds"].get<double>()) + " s");
  return kOk;
}

}  // namespace

void register_mesh(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<MeshCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mesh",
      "The whole pipeline: seamless map -> motorcycle complex -> quantization -> integer-grid "
      "map -> hex mesh, every stage checked (exit 0 only if the mesh passed every check)");
  cmd->add_option("IN", o->input, "Input .hexex file (tet mesh + seamless parametrization)")
      ->required();
  cmd->add_option("-o,--output", o->output, "Output hex mesh (.mesh, .vtk or .ovm)")->required();
  cmd->add_option("--hexes", o->hexes,
                  "Target number of hexes N (scale s = cbrt(N / parametric volume)), at most 1e9")
      ->check(finite_range(0, kMaxHexes, /*lo_open=*/true));
  auto* scale = cmd->add_option("--scale", o->scale,
                                "Scale s >= 0 of the parametrization (default 1; 0: the coarsest "
                                "quantization, target lengths 0 in objective (9), qgp only)")
                    ->check(finite_range(0, kMaxScale))
                    ->excludes("--hexes");
  cmd->add_flag("--coarsest", o->coarsest,
                "The coarsest hex mesh passing every check: s = 0 first, then the smallest "
                "target N (upward in log N from 1, then bisection); every evaluation is reported")
      ->excludes(scale)
      ->excludes("--hexes");
  cmd->add_option("--coarsest-max", o->coarsest_max,
                  "Largest target N the --coarsest search tries (default 20000)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--range", o->range,
                  "Arc length range of the quantization: positive (Z>0), nonnegative (Z>=0) or "
                  "integer (Z, coarsest; default)")
      ->check(CLI::IsMember({"positive", "nonnegative", "integer"}));
  cmd->add_option("--quantizer", o->quantizer,
                  "qgp: guaranteed-valid quantization (default); rounding: the classical "
                  "incremental rounding baseline")
      ->check(CLI::IsMember({"qgp", "rounding"}));
  cmd->add_option("--igm-method", o->igm_method,
                  "Integer-grid map: global (path constraints + injectivity repair), blockwise "
                  "(collapse + cube maps, injective by construction; needs arc lengths >= 0) or "
                  "auto (global, blockwise if that fails; default)")
      ->check(CLI::IsMember({"auto", "global", "blockwise"}));
  cmd->add_flag("--walls-from-input", o->walls_from_input,
                "Build the motorcycle complex from the input's wall section instead of tracing");
  cmd->add_flag("--no-sanitize", o->no_sanitize,
                "Require an exactly seamless input instead of sanitizing it first");
  cmd->add_option("--time-limit", o->time_limit, "Seconds for the quantization's IQP solves")
      ->check(finite_range(0, kMaxSeconds, /*lo_open=*/true));
  cmd->add_flag("--require-positive", o->require_positive,
                "Count hexes with a negative scaled Jacobian as a failed check (default: warn)");
  cmd->add_flag("--no-optimize", o->no_optimize,
                "Keep the vertex positions the integer-grid map gives (no hex geometry stage: "
                "hexes may be inverted)");
  cmd->add_option("--hausdorff-accuracy", o->hausdorff_accuracy,
                  "Relative accuracy of the reported Hausdorff distance (default 0.01)")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--igm", o->igm_output,
                  "Also write the integer-grid map (.hexex), together with the mesh");
  cmd->add_flag("--keep-invalid", o->keep_invalid,
                "Write the hex mesh (and --igm) even if a check failed (exit code stays 1)");
  cmd->add_flag("--allow-inverted-input", o->allow_inverted_input,
                "Mesh an input with tets that are inverted or flat in 3D (refused with exit code "
                "3 otherwise: the hex mesh would fold there)");
  add_force(cmd, o->force);
  add_png_options(cmd, o->png);
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_mesh(*o); }});
}

}  // namespace hexquant::cli
