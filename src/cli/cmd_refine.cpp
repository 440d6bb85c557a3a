// SPDX-License-Identifier: MIT
// hexquant refine IN.hexex --levels k -o OUT.hexex: exact 1 -> 8 subdivision for scaling studies.
#include <cstdio>
#include <map>

#include "cli/common.h"
#include "generate/generate.h"
#include "io/files.h"

namespace hexquant::cli {
namespace {

struct RefineCliOptions {
  CommonOptions common;
  std::string input, output;
  int levels = 1;
  bool doubles = false, no_check = false, force = false;
};

struct Summary {
  std::map<std::pair<bool, int>, long long> singular;  // (boundary, quarter turns) -> edges
  long long nodes = 0, links = 0, inverted = 0, degenerate = 0, non_seamless = 0, undecided = 0;
};

Summary summarize(const ParamAnalysis& pa) {
  Summary s;
  for (int e : pa.singular_edges) s.singular[{pa.edges[e].boundary, pa.edges[e].quarter_turns}]++;
  s.nodes = static_cast<long long>(pa.singular_nodes.size());
  s.links = static_cast<long long>(pa.singular_links.size());
  s.inverted = pa.inverted_tets;
  s.degenerate = pa.degenerate_tets;
  s.non_seamless = static_cast<long long>(pa.non_seamless_faces.size());
  s.undecided = static_cast<long long>(pa.undecided_edges.size());
  return s;
}

// Refinement scales tets by 8, faces on a parent face by 4 and edges on a parent edge by 2 per
// level, and leaves nodes and links unchanged. The singular structure is compared only where the
// input's is decided (no inverted, degenerate or non-seamless elements).
std::string mismatch(const Summary& in, const Summary& out, int levels) {
  const long long e = 1LL << levels, f = e * e, t = f * e;
  auto differs = [](const char* what, long long got, long long want) {
    return std::string(what) + " " + std::to_string(got) + " (expected " + std::to_string(want) +
           ")";
  };
  if (out.inverted != t * in.inverted)
    return differs("inverted tets", out.inverted, t * in.inverted);
  if (out.degenerate != t * in.degenerate)
    return differs("degenerate tets", out.degenerate, t * in.degenerate);
  if (out.non_seamless != f * in.non_seamless)
    return differs("non-seamless faces", out.non_seamless, f * in.non_seamless);
  if (in.inverted || in.degenerate || in.non_seamless || in.undecided) return {};
  for (const auto& [key, n] : in.singular) {
    const auto it = out.singular.find(key);
    const long long got = it == out.singular.end() ? 0 : it->second;
    if (got != e * n) return differs("singular edges of one valence", got, e * n);
  }
  if (out.singular.size() != in.singular.size()) return "singular edges of a new valence";
  if (out.nodes != in.nodes) return differs("singular nodes", out.nodes, in.nodes);
  if (out.links != in.links) return differs("singular links", out.links, in.links);
  return {};
}

int run_refine(const RefineCliOptions& o) {
  Stopwatch total;
  const Logger log = o.common.logger();
  if (o.levels < 0 || o.levels > 8) {
    return report_error(make_error(ErrorCode::Usage, "refine: --levels must be in [0, 8]"),
                        o.common);
  }
  if (int rc = check_output_names({o.input}, {o.output}, o.force, o.common)) return rc;
  OutputTransaction outputs;  // committed after the report is built
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  const long long predicted = static_cast<long long>(pm->mesh.n_tets()) << (3 * o.levels);
  if (predicted > 50'000'000) {
    return report_error(
        make_error(ErrorCode::Usage, "refine: " + std::to_string(predicted) +
                                         " tets would exceed the limit of 5e7: lower --levels"),
        o.common);
  }
  Stopwatch sw;
  RefineStats stats;
  auto refined = refine(*pm, o.levels, &stats);
  if (!refined) return report_error(refined.error(), o.common);
  const double refine_s = sw.seconds();
  log.verbose("refined " + std::to_string(stats.tets_in) + " -> " +
              std::to_string(refined->mesh.n_tets()) + " tets in " + std::to_string(refine_s) +
              " s");
  if (stats.children_non_positive_3d > 0) {
    log.info("warning: " + std::to_string(stats.children_non_positive_3d) +
             " children are not positive in 3D although their parent is (rounded midpoints)");
  }
  if (!o.no_check) {
    const std::string bad =
        mismatch(summarize(analyze(*pm)), summarize(analyze(*refined)), o.levels);
    const long long walls_in = pm->has_walls ? pm->n_walls() : 0;
    const long long walls_out = refined->has_walls ? refined->n_walls() : 0;
    std::string why = bad;
    if (why.empty() && walls_out != (walls_in << (2 * o.levels))) why = "wall faces";
    if (!why.empty()) {
      return report_error(make_error(ErrorCode::CheckFailed,
                                     "refine: the refined mesh does not match the input: " + why),
                          o.common);
    }
  }
  HexexWriteOptions w;
  w.exact = !o.doubles;
  auto written = write_hexex(o.output, to_hexex(std::move(*refined)), w);
  if (!written) return report_error(written.error(), o.common);

  Json j = Json::object();
  j["input"] = o.input;
  j["output"] = o.output;
  j["levels"] = o.levels;
  j["tets_in"] = stats.tets_in;
  j["tets"] = refined->mesh.n_tets();
  j["vertices"] = refined->mesh.n_vertices();
  j["walls"] = refined->has_walls ? refined->n_walls() : 0;
  j["children_non_positive_3d"] = stats.children_non_positive_3d;
  j["checked"] = !o.no_check;
  j["refine_seconds"] = refine_s;
  j["seconds"] = total.seconds();
  if (auto c = outputs.commit(); !c) return report_error(c.error(), o.common);
  if (o.common.json) {
    print_json(j);
  } else {
    const Json safe = utf8_safe_json(j);  // file names may hold bytes that are not UTF-8
    for (auto& [k, v] : safe.items()) out_printf("  %-28s %s\n", k.c_str(), v.dump().c_str());
  }
  return kOk;
}

}  // namespace

void register_refine(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<RefineCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "refine",
      "Exact 1->8 subdivision of every tet, LEVELS times (edge midpoints; exact parameters), for "
      "scaling studies. Singular nodes and links are unchanged, singular edges double per level; "
      "walls and features are carried over. The exact analysis of input and result is compared "
      "before the file is written.");
  cmd->add_option("FILE", o->input, "Input .hexex file")->required();
  cmd->add_option("--levels", o->levels, "Number of subdivision levels (0..8)")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output .hexex file (written atomically)")->required();
  cmd->add_flag("--doubles", o->doubles, "Write parameters as doubles instead of exact p/q");
  cmd->add_flag("--no-check", o->no_check, "Skip comparing the analyses of input and result");
  add_force(cmd, o->force);
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_refine(*o); }});
}

}  // namespace hexquant::cli
