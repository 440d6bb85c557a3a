// SPDX-License-Identifier: MIT
// hexquant trace FILE: the tracing stage alone (walls and their counts, checked by
// validate_trace); `hexquant mc` traces the same way and also builds and validates the MC.
#include <cstdio>

#include "cli/common.h"
#include "cli/complex_source.h"
#include "io/files.h"
#include "param/param.h"
#include "trace/trace.h"

namespace hexquant::cli {
namespace {

struct TraceCliOptions {
  CommonOptions common;
  std::string input;
  ComplexCliOptions source;
  bool no_sanitize = false;
  bool force = false;
};

int run_trace(const TraceCliOptions& o) {
  Stopwatch total;
  const Logger log = o.common.logger();
  if (int rc = check_output_names({o.input}, {o.source.write_walls}, o.force, o.common)) return rc;
  OutputTransaction outputs;  // --write-walls, committed after the report is built
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  const double read_s = total.seconds();
  Json sanitized;
  if (int rc = sanitize_input(*pm, o.no_sanitize, o.common, sanitized); rc != kOk) return rc;
  const TraceOptions to = trace_options(complex_source(o.source, log));
  log.info("tracing " + o.input + " (" + std::to_string(pm->mesh.n_tets()) + " tets)");
  auto res = trace_motorcycle_complex(*pm, to);
  if (!res) return report_error(res.error(), o.common);
  Stopwatch check_sw;
  if (auto ok = validate_trace(*pm, *res, !to.split_self_adjacent); !ok)
    return report_error(ok.error(), o.common);
  const double check_s = check_sw.seconds();
  double write_s = 0;
  if (!o.source.write_walls.empty()) {
    Stopwatch wsw;
    if (auto w = write_walls_file(o.source.write_walls, res->mesh); !w)
      return report_error(w.error(), o.common);
    write_s = wsw.seconds();
  }
  const TraceStats& st = res->stats;
  Json j = Json::object();
  j["file"] = o.input;
  j["tets_in"] = st.tets_in;
  j["tets"] = st.tets;
  j["walls"] = st.walls;
  j["interior_walls"] = st.interior_walls;
  j["blocks_before_reduction"] = st.before_reduction.blocks;
  j["blocks"] = st.after_reduction.blocks;
  Json splits = Json::object();
  splits["toroidal_found"] = st.toroidal_found;
  splits["self_adjacent_found"] = st.self_adjacent_found;
  splits["torus_splits"] = st.torus_splits;
  splits["self_adjacent_splits"] = st.self_adjacent_splits;
  j["splits"] = splits;
  j["before_reduction"] = counts_json(st.before_reduction);
  j["after_reduction"] = counts_json(st.after_reduction);
  j["removed_patches"] = st.removed_patches;
  j["removable_left"] = st.removable_left;
  j["fronts"] = st.motorcycles;
  j["edge_splits"] = st.edge_splits;
  j["face_splits"] = st.face_splits;
  j["min_volume_ratio"] = st.min_volume_ratio;
  Json stage = Json::object();
  stage["read"] = read_s;
  stage["spawn"] = st.seconds_spawn;
  stage["trace"] = st.seconds_trace;
  stage["blocks"] = st.seconds_blocks;
  stage["split"] = st.seconds_split;
  stage["reduce"] = st.seconds_reduce;
  stage["output"] = st.seconds_output;
  stage["check"] = check_s;
  stage["write"] = write_s;
  j["stage_seconds"] = stage;
  j["sanitize"] = sanitized;
  j["seconds"] = total.seconds();
  j["peak_memory_mb"] = peak_memory_mb();
  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common);
  if (o.common.json) {
    print_json(j);
    return kOk;
  }
  auto row = [](const char* k, const std::string& v) { out_printf("  %-28s %s\n", k, v.c_str()); };
  out_printf("%s\n", o.input.c_str());
  row("input tets", std::to_string(st.tets_in));
  row("refined tets", std::to_string(st.tets));
  row("walls (faces, incl. boundary)", std::to_string(st.walls));
  const auto& b = st.before_reduction;
  const auto& a = st.after_reduction;
  row("before reduction", std::to_string(b.blocks) + " blocks, " + std::to_string(b.patches) +
                              " patches, " + std::to_string(b.arcs) + " arcs, " +
                              std::to_string(b.nodes) + " nodes");
  row("after reduction", std::to_string(a.blocks) + " blocks, " + std::to_string(a.patches) +
                             " patches, " + std::to_string(a.arcs) + " arcs, " +
                             std::to_string(a.nodes) + " nodes");
  row("toroidal blocks found/split",
      std::to_string(st.toroidal_found) + " / " + std::to_string(st.torus_splits));
  row("self-adjacent found/split",
      std::to_string(st.self_adjacent_found) + " / " + std::to_string(st.self_adjacent_splits));
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "read %.3f, spawn %.3f, trace %.3f, blocks %.3f, split %.3f, reduce %.3f, check %.3f", read_s,
      st.seconds_spawn, st.seconds_trace, st.seconds_blocks, st.seconds_split, st.seconds_reduce,
      check_s);
  row("stage seconds", buf);
  row("seconds", std::to_string(j["seconds"].get<double>()));
  row("peak memory (MB)", std::to_string(j["peak_memory_mb"].get<double>()));
  return kOk;
}

}  // namespace

void register_trace(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<TraceCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "trace",
      "Compute the motorcycle complex's walls from a truly seamless map (ignores walls "
      "stored in the file): spawn fronts at singular and concave edges (and features), "
      "trace them exactly, split toroidal (and self-adjacent) blocks, reduce; the result "
      "is checked. The tracing stage of `hexquant mc`, with the same defaults");
  cmd->add_option("FILE", o->input, "Input .hexex file (sanitized first unless truly seamless)")
      ->required();
  add_complex_options(cmd, o->source, /*walls_from_input=*/false, /*write_walls=*/true);
  add_no_sanitize(cmd, o->no_sanitize);
  add_force(cmd, o->force);
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_trace(*o); }});
}

}  // namespace hexquant::cli
