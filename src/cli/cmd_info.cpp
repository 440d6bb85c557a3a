// SPDX-License-Identifier: MIT
// hexquant info FILE: counts of the input's exact derived structure.
#include <cstdio>
#include <map>

#include "cli/common.h"
#include "param/param.h"
#include "seamless/seamless.h"

namespace hexquant::cli {
namespace {

struct InfoOptions {
  CommonOptions common;
  std::string input;
  bool check = false;
};

Json info_json(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& m = pm.mesh;
  std::map<int, int> interior, boundary;
  for (int e : pa.singular_edges) {
    (pa.edges[e].boundary ? boundary : interior)[pa.edges[e].quarter_turns]++;
  }
  Json by_valence = Json::object();
  by_valence["interior"] = Json::object();
  by_valence["boundary"] = Json::object();
  for (auto [q, n] : interior) by_valence["interior"][std::to_string(q)] = n;
  for (auto [q, n] : boundary) by_valence["boundary"][std::to_string(q)] = n;
  int interior_singular = 0;
  for (auto [q, n] : interior) interior_singular += n;

  Json j = Json::object();
  j["file"] = pm.source;
  j["vertices"] = m.n_vertices();
  j["unused_vertices"] = m.n_unused_vertices();
  j["tets"] = m.n_tets();
  j["faces"] = m.n_faces();
  j["edges"] = m.n_edges();
  j["boundary_faces"] = m.n_boundary_faces();
  j["rational_tokens"] = pm.rational_tokens;
  j["exact"] = pa.seamless() && pa.inverted_tets == 0 && pa.degenerate_tets == 0;
  j["inverted_tets"] = pa.inverted_tets;
  j["degenerate_tets"] = pa.degenerate_tets;
  j["inverted_3d_tets"] = pa.inverted_3d_tets;
  j["degenerate_3d_tets"] = pa.degenerate_3d_tets;
  j["non_seamless_faces"] = pa.non_seamless_faces.size();
  j["non_identity_transitions"] = pa.non_identity_transitions();
  j["unaligned_boundary_faces"] = pa.unaligned_boundary_faces.size();
  j["singular_edges"] = pa.singular_edges.size();
  j["interior_singular_edges"] = interior_singular;
  j["singular_edges_by_valence"] = by_valence;
  j["unaligned_singular_edges"] = pa.unaligned_singular_edges.size();
  j["undecided_edges"] = pa.undecided_edges.size();
  j["singular_nodes"] = pa.singular_nodes.size();
  j["singular_links"] = pa.singular_links.size();
  j["parametric_volume"] = pa.parametric_volume;
  j["walls"] = pm.has_walls ? pm.n_walls() : 0;
  j["has_walls"] = pm.has_walls;
  Json feat = Json::object();
  int fv = 0, fe = 0, ff = 0;
  for (char c : pm.feature_vertex) fv += c;
  for (char c : pm.feature_edge) fe += c;
  for (char c : pm.feature_face) ff += c;
  feat["vertices"] = fv;
  feat["edges"] = fe;
  feat["faces"] = ff;
  feat["vertices_in_file"] = pm.n_feature_vertices_in_file;
  feat["edges_in_file"] = pm.n_feature_edges_in_file;
  feat["faces_in_file"] = pm.n_feature_faces_in_file;
  j["features"] = feat;
  return j;
}

void print_table(const Json& j) {
  auto row = [](const char* k, const std::string& v) { out_printf("  %-28s %s\n", k, v.c_str()); };
  out_printf("%s\n", j["file"].get<std::string>().c_str());
  for (const char* k : {"vertices", "unused_vertices", "tets", "faces", "edges", "boundary_faces",
                        "inverted_tets", "degenerate_tets", "inverted_3d_tets",
                        "degenerate_3d_tets", "non_seamless_faces", "non_identity_transitions",
                        "unaligned_boundary_faces", "singular_edges", "unaligned_singular_edges",
                        "undecided_edges", "singular_nodes", "singular_links", "walls"}) {
    row(k, j[k].dump());
  }
  for (const char* side : {"interior", "boundary"}) {
    std::string s;
    for (auto& [q, n] : j["singular_edges_by_valence"][side].items()) {
      s += (s.empty() ? "" : ", ") + std::to_string(n.get<int>()) + " x " + q + "/4 turn";
    }
    row((std::string("  ") + side + " singular").c_str(), s.empty() ? "none" : s);
  }
  const Json& f = j["features"];
  row("features (v/e/f)",
      f["vertices"].dump() + " / " + f["edges"].dump() + " / " + f["faces"].dump());
  row("parametric_volume", std::to_string(j["parametric_volume"].get<double>()));
  row("exactly seamless", j["exact"].get<bool>() ? "yes" : "no");
  row("truly seamless", j["truly_seamless_check"].get<std::string>());
  row("seconds", std::to_string(j["seconds"].get<double>()));
}

int run_info(const InfoOptions& o) {
  Stopwatch total;
  const Logger log = o.common.logger();
  auto pm = load_input(o.input);
  if (!pm) return report_error(pm.error(), o.common);
  const double read_s = total.seconds();
  log.verbose("read " + o.input + " in " + std::to_string(read_s) + " s");
  Stopwatch sw;
  const ParamAnalysis pa = analyze(*pm);
  const double analysis_s = sw.seconds();
  Json j = info_json(*pm, pa);
  // Only reported: the commands that need exact input sanitize it themselves.
  const SeamlessCheck truly = check_truly_seamless(*pm, pa);
  j["truly_seamless"] = truly.ok();
  j["truly_seamless_check"] = truly.message();
  j["read_seconds"] = read_s;
  j["analysis_seconds"] = analysis_s;
  j["seconds"] = total.seconds();
  if (o.common.json) {
    print_json(j);
  } else {
    print_table(j);
  }
  if (!j["exact"].get<bool>()) {
    log.info("note: the map is not exactly seamless and valid (" +
             std::to_string(pa.non_seamless_faces.size()) + " non-seamless faces, " +
             std::to_string(pa.inverted_tets) + " inverted and " +
             std::to_string(pa.degenerate_tets) + " degenerate tets)");
  }
  const bool valid = j["exact"].get<bool>() && pa.unaligned_boundary_faces.empty() &&
                     pa.unaligned_singular_edges.empty() && pa.undecided_edges.empty();
  return (o.check && !valid) ? kInvalidInput : kOk;
}

}  // namespace

void register_info(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Read a .hexex file and report its exact structure: counts, transitions, tet "
      "orientation, singular edges by valence, singular nodes and links, boundary "
      "alignment, features, walls");
  cmd->add_option("FILE", o->input, "Input .hexex file")->required();
  cmd->add_flag("--check", o->check,
                "Exit with code 3 unless the input is a valid exact seamless map (no inverted, "
                "degenerate or non-seamless elements, boundary and singularities aligned)");
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_info(*o); }});
}

}  // namespace hexquant::cli
