// SPDX-License-Identifier: MIT
// hexquant quantize FILE: integer arc lengths on the motorcycle complex (paper Sec. 5).
#include <cstdio>

#include "cli/common.h"
#include "cli/complex_source.h"
#include "igm/igm.h"
#include "io/files.h"
#include "mc/mc.h"
#include "param/param.h"
#include "quantize/quantize.h"
#include "trace/trace.h"

namespace hexquant::cli {
namespace {

struct QuantizeCliOptions {
  CommonOptions common;
  std::string input;
  ComplexCliOptions source;
  bool no_sanitize = false;
  double scale = -1;  // < 0: not given (1)
  double hexes = 0;
  std::string range = "integer";
  double time_limit = 300;
  std::string constraints;
  bool no_lazy = false;
  bool force = false;
};

int run_quantize(const QuantizeCliOptions& o) {
  Stopwatch total;
  const Logger log = o.common.logger();
  if (int rc =
          check_output_names({o.input}, {o.source.write_walls, o.constraints}, o.force, o.common))
    return rc;
  // All outputs (--write-walls, --constraints) are committed together at the end.
  OutputTransaction outputs;
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  if (int rc = check_target(*pm, o.scale >= 0 ? o.scale : 1.0, o.scale >= 0, o.hexes, o.common))
    return rc;
  Json sanitized;
  if (int rc = sanitize_input(*pm, o.no_sanitize, o.common, sanitized); rc != kOk) return rc;
  if (o.source.walls_from_input && !pm->has_walls)
    return report_error(no_walls_error(o.input), o.common);
  auto tc = motorcycle_complex_for(*pm, complex_source(o.source, log));
  if (!tc) return report_error(tc.error(), o.common);
  *pm = ParamMesh{};
  const MotorcycleComplex& mc = tc->mc;
  // The quantizer requires a valid complex; stored walls can be wrong, traced ones must not be.
  if (const McValidation v = validate(mc, tc->mesh, tc->analysis); !v.ok()) {
    return report_error(make_error(tc->traced ? ErrorCode::StageFailed : ErrorCode::InvalidInput,
                                   o.input + ": the motorcycle complex is not valid (" +
                                       std::to_string(v.n_failures) +
                                       " failures, first: " + v.failures.front() + ")"),
                        o.common);
  }
  if (!o.source.write_walls.empty()) {
    if (auto w = write_walls_file(o.source.write_walls, tc->mesh); !w)
      return report_error(w.error(), o.common);
  }
  const double seconds_complex = total.seconds();
  QuantizeOptions qo;
  qo.scale = o.scale >= 0 ? o.scale : 1.0;
  qo.target_hexes = o.hexes;
  qo.range = o.range == "positive"      ? ArcRange::Positive
             : o.range == "nonnegative" ? ArcRange::NonNegative
                                        : ArcRange::Integer;
  qo.time_limit = o.time_limit;
  qo.lazy_constraints = !o.no_lazy;
  qo.logger = log;
  auto q = quantize(mc, qo);
  if (!q) return report_error(q.error(), o.common);
  const QuantizationCheck check = check_quantization(mc, q->length);
  for (const auto& v : check.violations) log.info("check: " + v);
  int path_constraints = -1;
  if (!o.constraints.empty()) {
    if (!check.valid) {
      return report_error(make_error(ErrorCode::CheckFailed,
                                     o.input + ": the quantization is not valid (" +
                                         (check.violations.empty() ? std::string("inconsistent")
                                                                   : check.violations.front()) +
                                         "); no path constraints written"),
                          o.common);
    }
    auto pcs = extract_path_constraints(mc, tc->mesh, tc->analysis, *q);
    if (!pcs) return report_error(pcs.error(), o.common);
    if (auto w = write_path_constraints(o.constraints, *pcs); !w)
      return report_error(w.error(), o.common);
    path_constraints = static_cast<int>(pcs->constraints.size());
    if (tc->traced && o.source.write_walls.empty())
      log.info("note: the path constraints refer to the traced mesh; write it with --write-walls");
  }
  Json j = Json::object();
  j["file"] = o.input;
  j["path_constraints"] = path_constraints;
  j["traced"] = tc->traced;
  j["tets"] = tc->mesh.mesh.n_tets();
  j["blocks"] = mc.n_blocks();
  j["hexes"] = q->hexes;
  j["arcs"] = mc.n_arcs();
  j["zero_arcs"] = q->zero_arcs;
  j["negative_arcs"] = q->negative_arcs;
  j["iterations"] = q->iterations;
  j["checker_rounds"] = q->checker_rounds;
  j["objective"] = q->objective;
  j["optimal"] = q->optimal;
  j["gap"] = q->gap;
  j["valid"] = check.valid;
  j["consistent"] = check.consistent;
  j["range"] = to_string(q->range);
  j["scale"] = q->scale;
  j["solver_status"] = q->solver_status;
  Json c = Json::object();
  c["consistency"] = q->constraints.consistency;
  c["block_extent"] = q->constraints.block_extent;
  c["link"] = q->constraints.link;
  c["separation"] = q->constraints.separation;
  c["topology"] = q->constraints.topology;
  c["checker"] = q->constraints.checker;
  j["constraints"] = c;
  j["seconds_complex"] = seconds_complex;
  j["seconds_setup"] = q->seconds_setup;
  j["seconds_discovery"] = q->seconds_discovery;
  j["seconds_solve"] = q->seconds_solve;
  j["seconds_quantize"] = q->seconds;
  j["ms_per_arc"] = 1000.0 * q->seconds / std::max(1, mc.n_arcs());
  j["sanitize"] = sanitized;
  j["seconds"] = total.seconds();
  if (!check.valid) outputs.abort();  // exit 1: nothing written
  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common);
  if (o.common.json) {
    print_json(j);
  } else {
    out_printf("%s\n", json_text(j, 2).c_str());
  }
  return check.valid ? kOk : kCheckFailed;
}

}  // namespace

void register_quantize(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<QuantizeCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "quantize",
      "Quantize the motorcycle complex: integer arc lengths minimizing (9) subject to "
      "consistency and validity (paper Sec. 5, Algorithm 1). The complex is traced (as in "
      "`hexquant mc`) unless --walls-from-input is given");
  cmd->add_option("FILE", o->input, "Input .hexex file")->required();
  add_complex_options(cmd, o->source, /*walls_from_input=*/true, /*write_walls=*/true);
  cmd->add_option("--scale", o->scale,
                  "Scale s >= 0 of objective (9): target arc lengths s*|phi(a)| (default 1; 0 = "
                  "the coarsest valid quantization)")
      ->check(finite_range(0, kMaxScale));
  cmd->add_option("--hexes", o->hexes,
                  "Target number of hexes N (s = cbrt(N / volume)), at most 1e9")
      ->check(finite_range(0, kMaxHexes, /*lo_open=*/true))
      ->excludes("--scale");
  cmd->add_option("--range", o->range, "Value range of the arc lengths")
      ->check(CLI::IsMember({"positive", "nonnegative", "integer"}));
  cmd->add_option("--time-limit", o->time_limit, "Seconds for all IQP solves")
      ->check(finite_range(0, kMaxSeconds, /*lo_open=*/true));
  cmd->add_option("--constraints", o->constraints,
                  "Write the path constraints (Sec. 6.1) of a valid quantization to this file, "
                  "for `hexquant igm --constraints`; they refer to the mesh the complex was built "
                  "on: the input with --walls-from-input, else the traced mesh (--write-walls)");
  cmd->add_flag("--no-lazy-constraints", o->no_lazy,
                "Ablation: only consistency (7), non-negative blocks (8) and link non-collapse "
                "(10), no separation or topology constraints (the result may be invalid; the "
                "independent check reports it)");
  add_no_sanitize(cmd, o->no_sanitize);
  add_force(cmd, o->force);
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_quantize(*o); }});
}

}  // namespace hexquant::cli
