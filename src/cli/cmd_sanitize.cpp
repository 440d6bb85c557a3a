// SPDX-License-Identifier: MIT
// hexquant sanitize IN -o OUT: make a floating-point seamless map truly seamless (exactly).
#include <cstdio>

#include "cli/common.h"
#include "io/files.h"
#include "io/hexex.h"
#include "seamless/seamless.h"

namespace hexquant::cli {
namespace {

struct SanitizeCmdOptions {
  CommonOptions common;
  std::string input, output;
  bool exact = false;
  SanitizeOptions sanitize;
};

// First chart value that is not exactly a double, for the explanation.
std::string first_non_double(const ParamMesh& pm) {
  for (std::size_t i = 0; i < pm.chart.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const Rational& q = pm.chart[i][k];
      if (Rational(q.get_d()) != q)
        return "tet " + std::to_string(i / 4) + " corner " + std::to_string(i % 4) + ": " +
               to_string(q);
    }
  }
  return {};
}

Json report_json(const SanitizeCmdOptions& o, const SanitizeReport& r) {
  Json j = Json::object();
  j["input"] = o.input;
  j["output"] = o.output;
  j["ran"] = r.ran;
  j["already_seamless"] = r.already_seamless;
  j["valid"] = r.verification.ok();
  j["max_displacement"] = r.max_displacement;
  j["max_displacement_relative"] = r.max_displacement_relative;
  j["bbox_diagonal"] = r.bbox_diagonal;
  j["sheets"] = r.sheets();
  j["cut_sheets"] = r.cut_sheets;
  j["boundary_sheets"] = r.boundary_sheets;
  j["feature_sheets"] = r.feature_sheets;
  j["cut_faces"] = r.cut_faces;
  j["branches"] = r.branches;
  j["branch_edges"] = r.branch_edges;
  j["nodes"] = r.nodes;
  j["node_sectors"] = r.node_sectors;
  j["sectors"] = r.sectors;
  j["equations"] = r.equations;
  j["unknowns"] = r.unknowns;
  j["rank"] = r.rank;
  j["free_variables"] = r.unknowns - r.rank;
  j["extra_edge_constraints"] = r.extra_edge_constraints;
  j["recharted"] = r.recharted;
  j["double_exact"] = r.double_exact;
  j["exact_output"] = o.exact;
  j["verification"] = r.verification.message();
  j["seconds"] = r.seconds;
  return j;
}

void print_table(const Json& j) {
  auto row = [](const char* k, const std::string& v) { out_printf("  %-26s %s\n", k, v.c_str()); };
  out_printf("%s -> %s\n", j["input"].get<std::string>().c_str(),
             j["output"].get<std::string>().c_str());
  row("ran", j["ran"].get<bool>() ? "yes" : "no (already truly seamless)");
  for (const char* k :
       {"max_displacement", "max_displacement_relative", "sheets", "cut_sheets", "boundary_sheets",
        "feature_sheets", "cut_faces", "branches", "branch_edges", "nodes", "node_sectors",
        "equations", "unknowns", "rank", "double_exact", "valid", "seconds", "total_seconds"}) {
    row(k, j[k].dump());
  }
  row("verification", j["verification"].get<std::string>());
}

int run_sanitize(SanitizeCmdOptions& o) {
  Stopwatch total;
  o.sanitize.logger = o.common.logger();
  if (int rc = check_output_names({o.input}, {o.output}, o.sanitize.force, o.common)) return rc;
  OutputTransaction outputs;  // committed after the report is built
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  o.sanitize.align_walls = pm->has_walls;  // as the automatic sanitization of the other commands
  auto res = sanitize(*pm, o.sanitize);
  if (!res) return report_error(res.error(), o.common);
  const SanitizeReport& rep = res->report;
  Json j = report_json(o, rep);
  if (!rep.verification.ok()) {  // sanitize() never returns this; an exact input is checked
    return report_error(
        make_error(ErrorCode::SanitizeFailed,
                   "sanitize: result fails the exact check: " + rep.verification.message()),
        o.common, j);
  }
  const HexexFile file = to_hexex(res->mesh);
  Result<bool> written = true;
  if (o.exact) {
    written = write_hexex(o.output, file, {});
  } else if (rep.double_exact) {
    written = write_hexex(o.output, file, {.exact = false});  // exact decimals of the doubles
  } else {
    return report_error(
        make_error(ErrorCode::StageFailed,
                   "sanitize: the result is exactly seamless but not all values are doubles (" +
                       first_non_double(res->mesh) +
                       "); writing doubles would break exactness, rerun with --exact to write p/q "
                       "rationals (nothing written)"),
        o.common, j);
  }
  if (!written) return report_error(written.error(), o.common, j);
  j["total_seconds"] = total.seconds();
  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common, j);
  if (o.common.json) {
    print_json(j);
  } else {
    print_table(j);
  }
  return kOk;
}

}  // namespace

void register_sanitize(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<SanitizeCmdOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sanitize",
      "Make a floating-point seamless map truly seamless: snap transitions to the octahedral "
      "group, align boundary, feature, wall and singular entities, and solve for exact rational "
      "charts (TrulySeamless3D approach). An input that already passes the exact check is "
      "written unchanged. Exit code 3 if the input has flipped or degenerate tets (never "
      "repaired), 4 if the map cannot be sanitized (not nearly seamless, a sanitized tet flips), "
      "5 if the result cannot be written as doubles without --exact");
  cmd->add_option("IN", o->input, "Input .hexex file")->required();
  cmd->add_option("-o,--output", o->output, "Output .hexex file (written atomically)")->required();
  cmd->add_flag("--exact", o->exact,
                "Write parameters as exact p/q rationals. Default: doubles, written as their exact "
                "decimal expansion, allowed only if every sanitized value is exactly a double");
  cmd->add_flag("--recharts", o->sanitize.recharts,
                "Re-chart along a spanning tree of the tets first (fewer cut sheets when the input "
                "uses many small charts); the output uses the new charts");
  cmd->add_flag("--force", o->sanitize.force,
                "Sanitize even if the input already passes the exact check; also allows the "
                "output to replace the input file (refused otherwise)");
  cmd->add_option("--snap-tolerance", o->sanitize.snap_tolerance,
                  "Largest accepted snapping residual, relative to the face's longest parametric "
                  "edge (rotations, boundary/feature alignment, feature edges)")
      ->capture_default_str()
      ->check(finite_range(0, 1, /*lo_open=*/true));
  cmd->add_option("--snap-margin", o->sanitize.snap_margin,
                  "Required ratio of the second-best to the best snapping residual")
      ->capture_default_str()
      ->check(finite_range(1, 1e300));
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_sanitize(*o); }});
}

}  // namespace hexquant::cli
