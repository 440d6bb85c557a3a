// SPDX-License-Identifier: MIT
// hexquant optimize IN.(mesh|vtk|ovm) --reference TETS.hexex -o OUT.(mesh|vtk|ovm): the hex
// geometry stage (src/optimize) on any hex mesh.
#include <cstdio>

#include "cli/common.h"
#include "cli/optimize_report.h"
#include "io/hex_mesh_io.h"
#include "optimize/optimize.h"

namespace hexquant::cli {
namespace {

struct OptimizeCliOptions {
  CommonOptions common;
  std::string input, output, reference;
  bool self_reference = false, keep_invalid = false;
  bool smooth = false, no_certify = false;
  double hausdorff_accuracy = 0.01, time_limit = 120;
};

int run_optimize(const OptimizeCliOptions& o) {
  Stopwatch total, sw;
  const Logger log = o.common.logger();
  auto format = hex_format_for(o.output);
  if (!format) return report_error(format.error(), o.common);
  auto file = read_hex_mesh(o.input);
  if (!file) return report_error(file.error(), o.common);
  const HexMesh* in = &file->mesh;
  log.info("read: " + std::to_string(in->n_hexes()) + " hexes from " + o.input);
  SurfaceReference ref;
  if (o.self_reference) {
    ref = surface_reference_of(*in);
  } else {
    auto pm = load_param_mesh(o.reference);
    if (!pm) return report_error(pm.error(), o.common);
    const ParamAnalysis pa = analyze(*pm);
    ref = surface_reference(*pm, pa);
  }
  log.info("reference: " + std::to_string(ref.triangles.size()) + " triangles, " +
           std::to_string(ref.n_patches) + " patches, " + std::to_string(ref.n_curves) +
           " curves, " + std::to_string(ref.corners.size()) + " corners");
  const double read_s = sw.seconds();
  sw.reset();

  OptimizeOptions oo;
  oo.smooth = o.smooth;
  oo.certify = !o.no_certify;
  oo.hausdorff_accuracy = o.hausdorff_accuracy;
  oo.time_limit_seconds = o.time_limit;
  oo.logger = log;
  auto r = optimize_hex_mesh(*in, ref, oo);
  if (!r) return report_error(r.error(), o.common);
  const OptimizeReport& rep = r->report;
  const double opt_s = sw.seconds();
  log.info("optimize: " + std::to_string(rep.before.quality.nonpositive) + " -> " +
           std::to_string(rep.after.quality.nonpositive) +
           " non-positive hexes, min scaled "
           "Jacobian " +
           std::to_string(rep.before.quality.min_sj) + " -> " +
           std::to_string(rep.after.quality.min_sj) + " in " + std::to_string(opt_s) + " s");

  const bool pass = rep.after.quality.nonpositive == 0 && rep.off_surface_vertices == 0;
  bool written = false;
  sw.reset();
  if (pass || o.keep_invalid) {
    if (auto w = write_hex_mesh(o.output, r->mesh); !w) return report_error(w.error(), o.common);
    written = true;
  }
  Json j = Json::object();
  j["file"] = o.input;
  j["reference"] = o.self_reference ? std::string("(own boundary)") : o.reference;
  j["output"] = o.output;
  j["hexes"] = r->mesh.n_hexes();
  j["vertices"] = r->mesh.n_vertices();
  j["ok"] = pass;
  j["verdict"] = pass ? std::string("every hex positive, boundary on the surface")
                      : std::to_string(rep.after.quality.nonpositive) +
                            " hexes with non-positive scaled Jacobian, " +
                            std::to_string(rep.off_surface_vertices) + " vertices off the surface";
  j["written"] = written;
  j["optimize"] = optimize_report_json(rep);
  j["stage_seconds"] = {{"read", read_s}, {"optimize", opt_s}, {"write", sw.seconds()}};
  j["seconds"] = total.seconds();
  if (o.common.json) {
    print_json(j);
  } else {
    const Json& b = j["optimize"]["before"];
    const Json& a = j["optimize"]["after"];
    std::printf("%s -> %s\n", o.input.c_str(), o.output.c_str());
    for (const char* k :
         {"min_scaled_jacobian", "mean_scaled_jacobian", "min_scaled_jacobian_centre",
          "nonpositive_jacobian_hexes", "certified_hexes", "volume_ratio", "hausdorff_relative"})
      std::printf("  %-30s %s -> %s\n", k, b[k].dump().c_str(), a[k].dump().c_str());
    std::printf("  %-30s %s\n", "unfixed", j["optimize"]["unfixed_reasons"].dump().c_str());
    std::printf("  %-30s %s\n", "written", written ? "yes" : "no");
  }
  if (!pass) {
    log.info("verdict: " + j["verdict"].get<std::string>() +
             (written ? " (written anyway: --keep-invalid)" : " (nothing written)"));
    return kCheckFailed;
  }
  return kOk;
}

}  // namespace

void register_optimize(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<OptimizeCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "optimize",
      "Hex mesh geometry: move vertices (connectivity fixed) until every trilinear hex is "
      "positive, boundary vertices staying on the reference surface, feature vertices on its "
      "feature curves, corners fixed; then raise the scaled Jacobian without inverting any hex. "
      "Exit 0 only if every hex is positive (else 1, nothing written unless --keep-invalid)");
  cmd->add_option("IN", o->input, "Input hex mesh (.mesh, .vtk or .ovm)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--reference", o->reference,
                  "Tet mesh whose boundary (and feature curves/corners) the mesh must stay on "
                  "(.hexex)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--self-reference", o->self_reference,
                "Use the input's own boundary (quads split in two) as the reference surface")
      ->excludes("--reference");
  cmd->add_option("-o,--output", o->output, "Output hex mesh (.mesh, .vtk or .ovm)")->required();
  cmd->add_flag("--smooth", o->smooth,
                "Also minimize the foldover-free energy over the whole mesh after untangling "
                "(kept only if neither the minimum nor the mean scaled Jacobian gets worse)");
  cmd->add_flag("--no-certify", o->no_certify,
                "Do not untangle hexes that pass the corner test but fail the exact certificate");
  cmd->add_option("--hausdorff-accuracy", o->hausdorff_accuracy,
                  "Relative accuracy of the reported Hausdorff distance (default 0.01)")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--time-limit", o->time_limit,
                  "CPU seconds for the stage (default 120; process CPU time, so load-independent)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--keep-invalid", o->keep_invalid,
                "Write the mesh even if hexes stay non-positive (exit code stays 1)");
  add_common(cmd, o->common);
  cmd->callback([o, cmd] {
    if (o->reference.empty() && !o->self_reference)
      throw CLI::RequiredError("--reference TETS.hexex (or --self-reference)");
    (void)cmd;
  });
  commands.push_back({cmd, [o] { return run_optimize(*o); }});
}

}  // namespace hexquant::cli
