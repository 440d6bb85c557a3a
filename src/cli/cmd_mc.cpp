// SPDX-License-Identifier: MIT
// hexquant mc FILE: obtain the motorcycle complex (traced, or from the walls in the file), validate
// it, report.
#include <algorithm>
#include <cstdio>

#include "cli/common.h"
#include "cli/complex_source.h"
#include "io/files.h"
#include "mc/mc.h"
#include "param/param.h"
#include "trace/trace.h"

namespace hexquant::cli {
namespace {

struct McCliOptions {
  CommonOptions common;
  std::string input;
  std::string vtk;
  bool check = false;
  ComplexCliOptions source;
  bool no_sanitize = false;
  bool force = false;
};

Json counts_json(const MotorcycleComplex& mc) {
  int n_sing = 0, n_t = 0, a_sing = 0, a_bnd = 0, p_bnd = 0;
  for (const Node& n : mc.nodes) {
    n_sing += n.singular;
    n_t += !n.singular && n.t_junction;
  }
  std::vector<double> lengths;
  for (const Arc& a : mc.arcs) {
    a_sing += a.singular;
    a_bnd += !a.singular && a.boundary;
    lengths.push_back(a.length_d);
  }
  for (const Patch& p : mc.patches) p_bnd += p.boundary;
  std::sort(lengths.begin(), lengths.end());
  int annular = 0, cyclic = 0;
  for (const auto& r : mc.boundary_regions) annular += r.annular;
  for (const auto& l : mc.singular_links) cyclic += l.cyclic;
  int self_adjacent = 0;
  for (const Block& b : mc.blocks) self_adjacent += b.self_adjacent;

  Json j = Json::object();
  j["nodes"] = mc.n_nodes();
  j["arcs"] = mc.n_arcs();
  j["patches"] = mc.n_patches();
  j["blocks"] = mc.n_blocks();
  j["singular_arcs"] = a_sing;
  j["singular_links"] = mc.singular_links.size();
  j["boundary_regions"] = mc.boundary_regions.size();
  j["node_kinds"] = {
      {"singular", n_sing}, {"t_junction", n_t}, {"regular", mc.n_nodes() - n_sing - n_t}};
  j["arc_kinds"] = {
      {"singular", a_sing}, {"boundary", a_bnd}, {"regular", mc.n_arcs() - a_sing - a_bnd}};
  j["patch_kinds"] = {{"boundary", p_bnd}, {"interior", mc.n_patches() - p_bnd}};
  j["cyclic_singular_links"] = cyclic;
  j["annular_boundary_regions"] = annular;
  j["self_adjacent_blocks"] = self_adjacent;
  j["critical_nodes"] = mc.critical.nodes.size();
  j["feature_arcs"] = mc.critical.feature_arcs.size();
  j["feature_patches"] = mc.critical.feature_patches.size();
  Json len = Json::object();
  if (!lengths.empty()) {
    len["min"] = lengths.front();
    len["median"] = lengths[lengths.size() / 2];
    len["max"] = lengths.back();
  }
  j["arc_length"] = len;
  j["euler_characteristic"] = euler_characteristic(mc);
  return j;
}

void print_table(const Json& j) {
  auto row = [](const char* k, const std::string& v) { out_printf("  %-26s %s\n", k, v.c_str()); };
  auto kinds = [&](const Json& o) {
    std::string s;
    for (auto& [k, v] : o.items()) s += (s.empty() ? "" : ", ") + v.dump() + " " + k;
    return s;
  };
  out_printf("%s\n", j["file"].get<std::string>().c_str());
  if (j["traced"].get<bool>()) {
    const Json& t = j["trace"];
    const Json& sp = j["splits"];
    row("traced", "yes (input " + j["tets_in"].dump() + " tets, " + t["edge_splits"].dump() +
                      " edge and " + t["face_splits"].dump() + " face splits)");
    row("walls", j["walls"].dump() + " faces (boundary included)");
    row("blocks before reduction", j["blocks_before_reduction"].dump() + " (" +
                                       t["removed_patches"].dump() + " patches removed)");
    row("toroidal found / split", sp["toroidal_found"].dump() + " / " + sp["torus_splits"].dump());
    row("self-adjacent found / split",
        sp["self_adjacent_found"].dump() + " / " + sp["self_adjacent_splits"].dump());
  } else {
    row("traced", "no (walls from the input)");
  }
  row("tets", j["tets"].dump());
  row("blocks", j["blocks"].dump() + " (" + j["self_adjacent_blocks"].dump() + " self-adjacent)");
  row("patches", j["patches"].dump() + " (" + kinds(j["patch_kinds"]) + ")");
  row("arcs", j["arcs"].dump() + " (" + kinds(j["arc_kinds"]) + ")");
  row("nodes", j["nodes"].dump() + " (" + kinds(j["node_kinds"]) + ")");
  row("singular links",
      j["singular_links"].dump() + " (" + j["cyclic_singular_links"].dump() + " cyclic)");
  row("boundary regions",
      j["boundary_regions"].dump() + " (" + j["annular_boundary_regions"].dump() + " annular)");
  if (!j["arc_length"].empty()) {
    const Json& l = j["arc_length"];
    row("arc length min/median/max",
        l["min"].dump() + " / " + l["median"].dump() + " / " + l["max"].dump());
  }
  row("euler characteristic", j["euler_characteristic"].dump());
  row("valid", j["valid"].get<bool>() ? "yes" : "no");
  for (const auto& f : j["validation_failures"]) row("  failure", f.get<std::string>());
  std::string stages;
  for (auto& [k, v] : j["stage_seconds"].items()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s %.3f", stages.empty() ? "" : ", ", k.c_str(),
                  v.get<double>());
    stages += buf;
  }
  row("seconds", std::to_string(j["seconds"].get<double>()) + " (" + stages + ")");
}

int run_mc(const McCliOptions& o) {
  Stopwatch total;
  const Logger log = o.common.logger();
  Json stages = Json::object();
  if (int rc = check_output_names({o.input}, {o.source.write_walls, o.vtk}, o.force, o.common))
    return rc;
  OutputTransaction outputs;  // --write-walls and --vtk, committed after the report is built
  Stopwatch sw;
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  stages["read"] = sw.seconds();
  Json sanitized;
  if (int rc = sanitize_input(*pm, o.no_sanitize, o.common, sanitized); rc != kOk) return rc;
  if (o.source.walls_from_input && !pm->has_walls)
    return report_error(no_walls_error(o.input), o.common);
  if (!o.source.walls_from_input)
    log.info("mc: tracing " + o.input + " (" + std::to_string(pm->mesh.n_tets()) + " tets)");
  auto tc = motorcycle_complex_for(*pm, complex_source(o.source, log));
  if (!tc) return report_error(tc.error(), o.common);
  *pm = ParamMesh{};  // the input is no longer needed
  for (const auto& [name, s] : tc->seconds) {
    stages[name] = s;
    if (name == "trace") add_trace_seconds(stages, tc->trace);
  }
  const MotorcycleComplex& mc = tc->mc;
  const ParamMesh& mesh = tc->mesh;
  sw.reset();
  const McValidation v = validate(mc, mesh, tc->analysis);
  stages["validate"] = sw.seconds();
  if (!v.ok())
    log.info("mc: the complex failed validation (" + std::to_string(v.n_failures) + " failures)");
  // Stored walls may be wrong (a finding about the input); traced walls must give a valid
  // complex, so an invalid traced one is a stage failure and is not written.
  const bool stage_failed = tc->traced && !v.ok();

  if (!o.source.write_walls.empty() && !stage_failed) {
    sw.reset();
    if (auto w = write_walls_file(o.source.write_walls, mesh); !w)
      return report_error(w.error(), o.common);
    stages["write_walls"] = sw.seconds();
  }
  if (!o.vtk.empty()) {
    sw.reset();
    auto w = write_mc_vtk(o.vtk, mc, mesh);
    if (!w) return report_error(w.error(), o.common);
    stages["vtk"] = sw.seconds();
  }
  Json j = counts_json(mc);
  j["file"] = o.input;
  add_trace_json(j, *tc);
  j["valid"] = v.ok();
  j["validation_failure_count"] = v.n_failures;
  j["validation_failures"] = v.failures;
  j["stage_seconds"] = stages;
  j["sanitize"] = sanitized;
  j["seconds"] = total.seconds();
  j["peak_memory_mb"] = peak_memory_mb();
  // Exit codes 1 and 5 write nothing (not even --vtk).
  if (stage_failed || (o.check && !v.ok())) outputs.abort();
  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common);
  if (o.common.json) {
    print_json(j);
  } else {
    print_table(j);
  }
  if (!v.ok()) {
    for (const auto& f : v.failures) std::fprintf(stderr, "invalid: %s\n", f.c_str());
  }
  if (stage_failed) return kStageFailed;
  return (o.check && !v.ok()) ? kCheckFailed : kOk;
}

}  // namespace

void register_mc(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<McCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mc",
      "Build the motorcycle complex (blocks, patches, arcs, nodes, singular links, boundary "
      "regions): trace its walls from the seamless map (as for quantization: torus and "
      "self-adjacency splits, reduction keeping singular walls) or take them from the file "
      "(--walls-from-input), validate it exactly and report counts and timings");
  cmd->add_option("FILE", o->input, "Input .hexex file (exactly seamless)")->required();
  cmd->add_option("--vtk", o->vtk,
                  "Write arcs (cell data 'kind': 0 regular, 1 boundary, 2 singular) and patches "
                  "(3 interior, 4 boundary) as VTK legacy polydata to this file");
  cmd->add_flag("--check", o->check,
                "Exit with code 1 unless the complex passes the validator (a traced complex that "
                "fails it always exits with 5)");
  add_complex_options(cmd, o->source, /*walls_from_input=*/true, /*write_walls=*/true);
  add_no_sanitize(cmd, o->no_sanitize);
  add_force(cmd, o->force);
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_mc(*o); }});
}

}  // namespace hexquant::cli
