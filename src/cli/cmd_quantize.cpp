// SPDX-License-Identifier: MIT
// hexquant quantize FILE: integer arc lengths on the motorcycle complex (paper Sec. 5).
#include <cstdio>

#include "cli/common.h"
#include "mc/mc.h"
#include "param/param.h"
#include "quantize/quantize.h"

namespace hexquant::cli {
namespace {

struct QuantizeCliOptions {
  CommonOptions common;
  std::string input;
  bool walls_from_input = false;
  double scale = 1.0;
  double hexes = 0;
  std::string range = "integer";
  double time_limit = 300;
  std::string constraints;
  bool no_lazy = false;
  bool no_sanitize = false;
};

int run_quantize(const QuantizeCliOptions& o) {
  Stopwatch total;
  const Logger log = o.common.logger();
  auto pm = load_param_mesh(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  Json sanitized;
  if (int rc = sanitize_input(*pm, o.no_sanitize, o.common, sanitized); rc != kOk) return rc;
  const ParamAnalysis pa = analyze(*pm);
  if (!pm->has_walls) {
    return report_error(
        make_error(ErrorCode::InvalidInput, o.input + ": the file has no wall section; motorcycle "
                                                      "tracing is needed to build the complex"),
        o.common);
  }
  McOptions mo;
  mo.logger = log;
  auto mc = build_motorcycle_complex(*pm, pa, mo);
  if (!mc) return report_error(mc.error(), o.common);
  QuantizeOptions qo;
  qo.scale = o.scale;
  qo.target_hexes = o.hexes;
  qo.range = o.range == "positive"      ? ArcRange::Positive
             : o.range == "nonnegative" ? ArcRange::NonNegative
                                        : ArcRange::Integer;
  qo.time_limit = o.time_limit;
  qo.lazy_constraints = !o.no_lazy;
  qo.logger = log;
  auto q = quantize(*mc, qo);
  if (!q) return report_error(q.error(), o.common);
  const QuantizationCheck check = check_quantization(*mc, q->length);
  for (const auto& v : check.violations) log.info("check: " + v);
  Json j = Json::object();
  j["file"] = o.input;
  j["hexes"] = q->hexes;
  j["arcs"] = mc->n_arcs();
  j["zero_arcs"] = q->zero_arcs;
  j["negative_arcs"] = q->negative_arcs;
  j["iterations"] = q->iterations;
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
  j["constraints"] = c;
  j["seconds_setup"] = q->seconds_setup;
  j["seconds_discovery"] = q->seconds_discovery;
  j["seconds_solve"] = q->seconds_solve;
  j["seconds_quantize"] = q->seconds;
  j["ms_per_arc"] = 1000.0 * q->seconds / std::max(1, mc->n_arcs());
  j["sanitize"] = sanitized;
  j["seconds"] = total.seconds();
  if (o.common.json) {
    print_json(j);
  } else {
    std::printf("%s\n", j.dump(2).c_str());
  }
  return check.valid ? kOk : kCheckFailed;
}

}  // namespace

void register_quantize(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<QuantizeCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "quantize",
      "Quantize the motorcycle complex: integer arc lengths minimizing (9) subject to "
      "consistency and validity (paper Sec. 5, Algorithm 1)");
  cmd->add_option("FILE", o->input, "Input .hexex file")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--walls-from-input", o->walls_from_input,
                "Build the motorcycle complex from the wall section of the input file");
  cmd->add_option("--scale", o->scale, "Scale s of objective (9): target arc lengths s*|phi(a)|")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--hexes", o->hexes, "Target number of hexes N (s = cbrt(N / volume))")
      ->check(CLI::PositiveNumber)
      ->excludes("--scale");
  cmd->add_option("--range", o->range, "Value range of the arc lengths")
      ->check(CLI::IsMember({"positive", "nonnegative", "integer"}));
  cmd->add_option("--time-limit", o->time_limit, "Seconds for all IQP solves")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-lazy-constraints", o->no_lazy,
                "Ablation: only consistency (7), non-negative blocks (8) and link non-collapse "
                "(10), no separation or topology constraints (the result may be invalid; the "
                "independent check reports it)");
  add_no_sanitize(cmd, o->no_sanitize);
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_quantize(*o); }});
}

}  // namespace hexquant::cli
