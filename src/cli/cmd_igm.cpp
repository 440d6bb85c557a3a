// SPDX-License-Identifier: MIT
// hexquant igm FILE: integer-grid map (quantized from path constraints, or the rounding
// baseline), or --check of an existing map against Def. 3.
#include <cstdio>

#include "cli/common.h"
#include "cli/igm_report.h"
#include "igm/igm.h"
#include "io/files.h"
#include "io/hexex.h"
#include "param/param.h"
#include "cli/blockwise_report.h"
#include "pipeline/pipeline.h"

namespace hexquant::cli {
namespace {

struct IgmCliOptions {
  CommonOptions common;
  std::string input, output, constraints, quantizer = "qgp", igm_method = "auto";
  std::string range = "integer";
  bool walls_from_input = false;
  double time_limit = 300;
  double hexes = 0, scale = -1;  // scale < 0: not given
  bool check = false, exact = false, force = false, keep_invalid = false;
  int stiffening = -1;
  bool no_barrier = false, improve = false, cg = false;
  bool no_sanitize = false;
};

Json check_json(const IgmCheck& c) {
  Json j = Json::object();
  j["valid"] = c.valid;
  j["non_seamless_faces"] = c.non_seamless_faces;
  j["non_integer_transitions"] = c.non_integer_transitions;
  j["unaligned_boundary_faces"] = c.unaligned_boundary_faces;
  j["non_integer_boundary_faces"] = c.non_integer_boundary_faces;
  j["unaligned_singular_edges"] = c.unaligned_singular_edges;
  j["non_integer_singular_edges"] = c.non_integer_singular_edges;
  j["undecided_edges"] = c.undecided_edges;
  j["inverted_tets"] = c.inverted_tets;
  j["degenerate_tets"] = c.degenerate_tets;
  j["unaligned_feature_elements"] = c.unaligned_feature_elements;
  j["non_integer_feature_elements"] = c.non_integer_feature_elements;
  j["volume"] = c.volume.get_d();
  j["reason"] = c.reason;
  return j;
}

void row(const char* k, const std::string& v) {
  out_printf("  %-30s %s\n", k, v.c_str());
}

int run_check(const IgmCliOptions& o) {
  Stopwatch sw;
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  const ParamAnalysis pa = analyze(*pm);
  const IgmCheck c = check_integer_grid_map(*pm, pa);
  Json j = Json::object();
  j["file"] = o.input;
  j["valid_igm"] = c.valid;
  j["hexes"] = c.volume.get_d();
  j["inverted_tets"] = c.inverted_tets + c.degenerate_tets;
  j["inverted_3d_tets"] = pa.inverted_3d_tets;
  j["check"] = check_json(c);
  j["seconds"] = sw.seconds();
  if (o.common.json) {
    print_json(j);
  } else {
    out_printf("%s\n", o.input.c_str());
    for (auto& [k, v] : j["check"].items()) {
      if (k == "valid" || k == "reason") continue;
      row(k.c_str(), v.dump());
    }
    row("inverted_3d_tets (not checked)", std::to_string(pa.inverted_3d_tets));
    row("valid integer-grid map", c.valid ? "yes" : "no (" + c.reason + ")");
    row("seconds", std::to_string(j["seconds"].get<double>()));
  }
  return c.valid ? kOk : kCheckFailed;
}

int run_compute(IgmCliOptions o) {
  Stopwatch total;
  const Logger log = o.common.logger();
  const bool qgp = o.quantizer == "qgp";
  if (!o.constraints.empty() && !qgp) {
    return report_error(make_error(ErrorCode::Usage, "--constraints needs --quantizer qgp"),
                        o.common);
  }
  if (o.scale == 0 && !qgp) {
    return report_error(
        make_error(ErrorCode::Usage, "--scale 0 (the coarsest quantization) needs --quantizer qgp"),
        o.common);
  }
  if (int rc = check_output_names({o.input, o.constraints}, {o.output}, o.force, o.common))
    return rc;
  const bool scale_given = o.scale >= 0;
  if (o.constraints.empty() && !(o.hexes > 0) && o.scale < 0) o.scale = 1.0;
  OutputTransaction outputs;  // -o, committed after the report is built
  Stopwatch sw;
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  if (o.scale >= 0 || o.hexes > 0) {  // else the scale of the path-constraint file
    if (int rc = check_target(*pm, o.scale, scale_given, o.hexes, o.common)) return rc;
  }
  Json sanitized;
  ParamAnalysis pa;
  if (int rc = sanitize_input(*pm, o.no_sanitize, o.common, sanitized, &pa); rc != kOk) return rc;
  if (o.no_sanitize) pa = analyze(*pm);
  const double read_s = sw.seconds();
  // < 0: the scale of the path-constraint file.
  double scale = o.scale >= 0  ? o.scale
                 : o.hexes > 0 ? scale_for_hex_count(o.hexes, pa.parametric_volume)
                               : -1;

  InjectivityOptions inj;
  if (o.stiffening >= 0) inj.stiffening_iterations = o.stiffening;
  inj.untangle = !o.no_barrier;
  inj.improve_valid = o.improve;

  Result<IgmResult> res = make_error(ErrorCode::StageFailed, "igm: not run");
  Json quantized = nullptr;  // the in-process quantization's facts
  std::vector<PipelineStage> pipeline_stages;
  if (qgp && o.constraints.empty()) {
    // Quantize in-process (src/pipeline, stopping after the map): sanitize, MC, quantization,
    // path constraints, integer-grid map.
    PipelineOptions po;
    po.target_hexes = o.hexes;
    po.scale = o.scale >= 0 ? o.scale : 1.0;
    po.range = o.range == "positive"      ? ArcRange::Positive
               : o.range == "nonnegative" ? ArcRange::NonNegative
                                          : ArcRange::Integer;
    po.walls_from_input = o.walls_from_input;
    po.sanitize = !o.no_sanitize;  // a check only: sanitize_input already ran
    po.quantize_time_limit = o.time_limit;
    po.injectivity = inj;
    po.extract = false;
    po.igm_method = parse_igm_method(o.igm_method);
    po.logger = log;
    auto pr = run_pipeline(std::move(*pm), po);
    if (!pr) return report_error(pr.error(), o.common);
    if (!pr->igm) {
      return report_error(make_error(ErrorCode::StageFailed,
                                     o.input + ": " + pr->failed_stage + ": " + pr->verdict),
                          o.common);
    }
    quantized = Json::object();
    quantized["quantized_hexes"] = pr->quantized_hexes();
    quantized["blocks"] = pr->blocks;
    quantized["arcs"] = pr->arcs;
    quantized["path_constraints"] = pr->path_constraints;
    quantized["tets"] = pr->tets;
    quantized["range"] = to_string(po.range);
    add_igm_method_json(*pr, quantized);
    pipeline_stages = pr->stages;
    res = std::move(*pr->igm);
  } else if (qgp) {
    auto pcs = read_path_constraints(o.constraints);
    if (!pcs) return report_error(pcs.error(), o.common);
    if (scale < 0) scale = pcs->scale;
    IgmOptions io;
    // s = 0 (the coarsest quantization): the energy target is the scale the constrained volume
    // realizes, cbrt(hexes / V), as in the pipeline.
    io.scale = scale > 0
                   ? scale
                   : scale_for_hex_count(static_cast<double>(pcs->hexes), pa.parametric_volume);
    io.injectivity = inj;
    io.logger = log;
    res = compute_integer_grid_map(*pm, pa, *pcs, io);
  } else {
    RoundingOptions ro;
    ro.scale = scale;
    ro.injectivity = inj;
    ro.full_resolve = !o.cg;
    ro.logger = log;
    res = compute_rounding_igm(*pm, pa, ro);
  }
  if (!res) return report_error(res.error(), o.common);
  const IgmReport& r = res->report;

  double write_s = 0;
  const bool write = !o.output.empty() && (r.valid_igm || o.keep_invalid);
  if (write) {
    Stopwatch ws;
    HexexWriteOptions wo;
    wo.exact = o.exact;
    auto w = write_hexex(o.output, to_hexex(res->map), wo);
    if (!w) return report_error(w.error(), o.common);
    write_s = ws.seconds();
  }

  Json j = Json::object();
  j["file"] = o.input;
  j["quantizer"] = o.quantizer;
  j["target_hexes"] = o.hexes;
  j["scale"] = r.scale;
  j["hexes"] = r.hexes;
  if (qgp) j["expected_hexes"] = r.expected_hexes;
  if (!quantized.is_null()) j["quantization"] = quantized;
  // Which method produced the map: global / blockwise (qgp in-process), global (--constraints),
  // rounding.
  j["method"] = !quantized.is_null() ? quantized["method"] : Json(qgp ? "global" : "rounding");
  j["volume"] = r.volume.get_d();
  j["inverted_tets_before"] = r.inverted_tets_before;
  j["inverted_tets"] = r.inverted_tets;
  j["collapsed_tets"] = r.collapsed_tets;
  j["valid_igm"] = r.valid_igm;
  j["min_det"] = r.min_det;
  j["mean_det"] = r.mean_det;
  j["energy"] = r.energy;
  j["stiffening_iterations"] = r.stiffening_iterations;
  const Json method = igm_method_json(r);
  // The global solver's own "method" (untangled / refined ...) must not overwrite which method
  // produced the map.
  for (const auto& [k, v] : method.items()) j[k == "method" ? "global_method" : k] = v;
  j["integer_unknowns"] = r.integer_unknowns;
  j["rounding_batches"] = r.rounding_batches;
  j["non_integer_dependents"] = r.non_integer_dependents;
  j["max_constraint_residual"] = r.max_constraint_residual;
  j["regions"] = r.regions;
  j["cut_faces"] = r.cut_faces;
  j["cut_pieces"] = r.cut_pieces;
  j["variables"] = r.variables;
  j["free_variables"] = r.free_variables;
  j["constraint_rows"] = r.constraint_rows;
  j["redundant_rows"] = r.redundant_rows;
  j["double_exact"] = r.double_exact;
  j["check"] = check_json(r.check);
  Json stages = Json::object();
  stages["read+analysis"] = read_s;
  for (const PipelineStage& s : pipeline_stages) stages[s.name] = s.seconds;
  if (pipeline_stages.empty())
    for (const StageTime& s : r.stages) stages[s.name] = s.seconds;
  if (!o.output.empty()) stages["write"] = write_s;
  j["stages"] = stages;
  j["sanitize"] = sanitized;
  j["output"] = o.output;
  j["written"] = write;
  j["seconds"] = total.seconds();
  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common);
  if (o.common.json) {
    print_json(j);
  } else {
    out_printf("%s (quantizer %s, scale %.6g)\n", o.input.c_str(), o.quantizer.c_str(), r.scale);
    for (auto& [k, v] : stages.items())
      row(("time " + k).c_str(), std::to_string(v.get<double>()) + " s");
    row("hexes (quantized volume)", std::to_string(r.hexes));
    row("integer unknowns", std::to_string(r.integer_unknowns));
    row("inverted tets before repair", std::to_string(r.inverted_tets_before));
    row("inverted tets after repair", std::to_string(r.inverted_tets) + " (" +
                                          std::to_string(r.collapsed_tets) +
                                          " collapsed onto a grid plane)");
    row("method", r.method + " (" + std::to_string(r.tets_added) + " tets added)");
    row("stiffening iterations", std::to_string(r.stiffening_iterations));
    row("untangling", r.untangle_ran
                          ? r.untangle.stop_reason + ", " +
                                std::to_string(r.untangle.outer_iterations) + " rounds, " +
                                std::to_string(r.untangle.newton_iterations) + " Newton steps"
                          : std::string("not needed"));
    row("min / mean det J (normalized)",
        std::to_string(r.min_det) + " / " + std::to_string(r.mean_det));
    row("valid integer-grid map", r.valid_igm ? "yes" : "no (" + r.check.reason + ")");
    row("seconds", std::to_string(j["seconds"].get<double>()));
  }
  if (!r.valid_igm) {
    log.info("the result is not a valid integer-grid map: " + r.check.reason +
             (write ? " (written anyway: --keep-invalid)" : " (nothing written)"));
    return kCheckFailed;
  }
  return kOk;
}

}  // namespace

void register_igm(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<IgmCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "igm",
      "Compute an integer-grid map (paper Sec. 6) from an exact seamless map: quantized "
      "from the guaranteed-valid quantization (--quantizer qgp, default: motorcycle complex, "
      "quantization and path constraints in-process, or the path constraints of "
      "--constraints FILE) or by the classical incremental rounding baseline "
      "(--quantizer rounding); or --check a .hexex against "
      "Def. 3. Exit code 1 if the result (or the checked file) is not a valid integer-grid "
      "map; the map is then written only with --keep-invalid.");
  cmd->add_option("FILE", o->input,
                  "Input .hexex file (seamless map, sanitized first unless truly seamless; or the "
                  "map to --check, never sanitized)")
      ->required();
  cmd->add_flag("--check", o->check,
                "Only check FILE: Oct transitions with integer translations, boundary and singular "
                "parameters integral, feature elements on the grid, det J > 0 (all exact)");
  auto* hexes = cmd->add_option("--hexes", o->hexes,
                                "Target hex count N (at most 1e9); the scale is s = cbrt(N / "
                                "parametric volume)")
                    ->check(finite_range(0, kMaxHexes, /*lo_open=*/true));
  cmd->add_option("--scale", o->scale,
                  "Scale s >= 0 of the target map s * u (instead of --hexes; 0 = the coarsest "
                  "valid quantization, qgp only)")
      ->check(finite_range(0, kMaxScale))
      ->excludes(hexes);
  cmd->add_option("--quantizer", o->quantizer,
                  "qgp: quantize the motorcycle complex (or impose the path constraints of "
                  "--constraints); rounding: the baseline (default qgp)")
      ->check(CLI::IsMember({"qgp", "rounding"}));
  cmd->add_option(
         "--range", o->range,
         "qgp: arc length range positive (Z>0), nonnegative (Z>=0) or integer (Z, default)")
      ->check(CLI::IsMember({"positive", "nonnegative", "integer"}));
  cmd->add_flag("--walls-from-input", o->walls_from_input,
                "qgp: build the motorcycle complex from the input's walls instead of tracing it");
  cmd->add_option("--time-limit", o->time_limit, "qgp: seconds for the quantization's IQP solves")
      ->check(finite_range(0, kMaxSeconds, /*lo_open=*/true));
  cmd->add_option("--igm-method", o->igm_method,
                  "qgp: global (path constraints + injectivity repair), blockwise (collapse + "
                  "cube maps, injective by construction; needs arc lengths >= 0) or auto "
                  "(global, blockwise if that fails; default)")
      ->check(CLI::IsMember({"auto", "global", "blockwise"}));
  cmd->add_option("--constraints", o->constraints,
                  "Path-constraint file (format: see README, 'hexquant-path-constraints 1'); its "
                  "scale is used unless --scale/--hexes is given");
  cmd->add_option("-o,--output", o->output,
                  "Write the integer-grid map here (.hexex); without -o nothing is written");
  cmd->add_flag("--exact", o->exact, "Write exact rational parameters p/q (default: doubles)");
  cmd->add_flag("--keep-invalid", o->keep_invalid,
                "Write the map even if it is not a valid integer-grid map (exit code stays 1)");
  cmd->add_option("--stiffening", o->stiffening,
                  "Rounding baseline: stiffening iterations (default 30)")
      ->check(CLI::Range(0, 100000));
  cmd->add_flag("--no-untangle,--no-barrier", o->no_barrier,
                "Skip the foldover-free untangling (Garanzha et al. 2021)");
  cmd->add_flag("--improve", o->improve,
                "Run the untangler also when the map is already injective");
  cmd->add_flag("--cg", o->cg,
                "Rounding: update with conjugate gradients between batches (CoMISo/AlgoHex) "
                "instead of full re-solves");
  add_no_sanitize(cmd, o->no_sanitize);
  add_force(cmd, o->force);
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return o->check ? run_check(*o) : run_compute(*o); }});
}

}  // namespace hexquant::cli
