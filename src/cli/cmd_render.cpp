// SPDX-License-Identifier: MIT
// hexquant render IN -o OUT.png: pictures of a hex mesh, a motorcycle complex, a quantization, an
// integer-grid map or a tet mesh's singular graph, without a display (src/render).
#include <cmath>
#include <cstdio>
#include <optional>

#include "cli/common.h"
#include "cli/complex_source.h"
#include "cli/render_png.h"
#include "extract/extract.h"
#include "io/hex_mesh_io.h"
#include "io/hexex.h"
#include "mc/mc.h"
#include "param/param.h"
#include "quantize/quantize.h"
#include "render/render.h"
#include "trace/trace.h"

namespace hexquant::cli {
namespace {

struct RenderCliOptions {
  CommonOptions common;
  std::string input, output, what, view = "iso", cut = "none", colour = "sj";
  std::string labels = "auto", patches = "translucent", title;
  std::vector<int> size{1600, 1200};
  int supersample = 2;
  bool no_legend = false, no_caption = false, force = false, no_sanitize = false;
  double hexes = 0, scale = 0;
  std::string range = "integer";
  ComplexCliOptions source;
};

/// A scene with what it shows (JSON) and whether the shown object passed its check.
struct Built {
  Scene scene;
  Json stats = Json::object();
  std::string failed;  // empty: every check passed
};

bool is_hexex(const std::string& path) {
  return path.size() >= 6 && path.compare(path.size() - 6, 6, ".hexex") == 0;
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

Json hex_stats_json(const HexSceneStats& st) {
  return {{"hexes", st.hexes},
          {"kept_hexes", st.kept_hexes},
          {"faces", st.faces},
          {"cut_faces", st.cut_faces},
          {"min_scaled_jacobian", st.min_sj},
          {"mean_scaled_jacobian", st.mean_sj},
          {"negative_jacobian_hexes", st.negative_hexes}};
}

Result<Built> hex_file_scene(const RenderCliOptions& o, const CutPlane& cut) {
  auto file = read_hex_mesh(o.input);
  if (!file) return file.error();
  HexSceneOptions ho;
  ho.colouring = o.colour == "block"  ? HexColouring::Block
                 : o.colour == "none" ? HexColouring::None
                                      : HexColouring::ScaledJacobian;
  ho.block = file->hex_refs;
  ho.cut = cut;
  ho.title = o.title.empty() ? base_name(o.input) : o.title;
  HexSceneStats st;
  Built b{hex_mesh_scene(file->mesh, ho, &st), hex_stats_json(st), ""};
  return b;
}

/// --what mesh on a .hexex: the hex mesh of the integer-grid map (extract_hex_mesh, checked).
Result<Built> igm_mesh_scene(const RenderCliOptions& o, const ParamMesh& pm,
                             const ParamAnalysis& pa, const CutPlane& cut) {
  auto ex = extract_hex_mesh(pm, pa);
  if (!ex) return ex.error();
  HexSceneOptions ho;
  ho.colouring = o.colour == "none" ? HexColouring::None : HexColouring::ScaledJacobian;
  ho.cut = cut;
  ho.title = (o.title.empty() ? base_name(o.input) : o.title) + " (extracted)";
  HexSceneStats st;
  Built b{hex_mesh_scene(ex->mesh, ho, &st), hex_stats_json(st), ""};
  if (ex->stats.skipped_cells() > 0)
    b.failed = "extraction skipped " + std::to_string(ex->stats.skipped_cells()) + " cells";
  return b;
}

Result<Built> complex_or_quantization_scene(const RenderCliOptions& o, ParamMesh& pm,
                                            Json& stages) {
  const Logger log = o.common.logger();
  if (o.source.walls_from_input && !pm.has_walls) return no_walls_error(o.input);
  Stopwatch sw;
  auto tc = motorcycle_complex_for(pm, complex_source(o.source, log));
  if (!tc) return tc.error();
  pm = ParamMesh{};
  const McValidation v = validate(tc->mc, tc->mesh, tc->analysis);
  stages["complex"] = sw.seconds();
  Built b;
  if (!v.ok()) {
    // Traced walls must give a valid complex; stored walls are a finding about the input.
    if (tc->traced || o.what == "quantization")
      return make_error(tc->traced ? ErrorCode::StageFailed : ErrorCode::InvalidInput,
                        o.input + ": the motorcycle complex is not valid (" +
                            std::to_string(v.n_failures) +
                            " failures, first: " + v.failures.front() + ")");
    b.failed = "the motorcycle complex is not valid: " + v.failures.front();
  }
  ComplexSceneOptions co;
  co.patches = o.patches == "none" ? PatchStyle::None : PatchStyle::Translucent;
  co.title = o.title.empty() ? base_name(o.input) : o.title;
  std::optional<Quantization> q;
  if (o.what == "quantization") {
    sw.reset();
    QuantizeOptions qo;
    qo.scale = o.scale > 0 ? o.scale : 1.0;
    qo.target_hexes = o.hexes;
    qo.range = o.range == "positive"      ? ArcRange::Positive
               : o.range == "nonnegative" ? ArcRange::NonNegative
                                          : ArcRange::Integer;
    qo.logger = log;
    auto qr = quantize(tc->mc, qo);
    if (!qr) return qr.error();
    q = std::move(*qr);
    const QuantizationCheck check = check_quantization(tc->mc, q->length);
    if (!check.valid)
      b.failed =
          "the quantization is not valid: " +
          (check.violations.empty() ? std::string("inconsistent") : check.violations.front());
    stages["quantize"] = sw.seconds();
    co.lengths = &q->length;
    co.title +=
        ": quantization, " + std::to_string(q->hexes) + " hexes (" + to_string(q->range) + ")";
  }
  ComplexSceneStats st;
  b.scene = complex_scene(tc->mc, tc->mesh, co, &st);
  b.stats = {{"traced", tc->traced},
             {"valid_complex", v.ok()},
             {"blocks", tc->mc.n_blocks()},
             {"patches", st.patches},
             {"arcs", st.arcs},
             {"singular_arcs", st.singular_arcs},
             {"boundary_arcs", st.boundary_arcs},
             {"regular_arcs", st.regular_arcs},
             {"singular_nodes", st.singular_nodes}};
  if (q) {
    b.stats["hexes"] = q->hexes;
    b.stats["zero_arcs"] = st.zero_arcs;
    b.stats["zero_patches"] = st.zero_patches;
    b.stats["valid_quantization"] = b.failed.empty();
  }
  return b;
}

Result<Built> tets_scene(const RenderCliOptions& o, const ParamMesh& pm, const ParamAnalysis& pa,
                         const CutPlane& cut) {
  TetSceneOptions to;
  to.grid = o.what == "igm";
  to.cut = cut;
  if (o.scale > 0) to.grid_scale = o.scale;
  if (o.hexes > 0) to.grid_scale = std::cbrt(o.hexes / std::max(1e-300, pa.parametric_volume));
  to.title = o.title.empty() ? base_name(o.input) : o.title;
  TetSceneStats st;
  Built b{tet_scene(pm, pa, to, &st), Json::object(), ""};
  Json kinds = Json::array();
  for (const auto& k : st.singular_by_kind)
    kinds.push_back({{"boundary", k[0] != 0}, {"quarter_turns", k[1]}, {"edges", k[2]}});
  b.stats = {{"tets", st.tets},
             {"kept_tets", st.kept_tets},
             {"faces", st.faces},
             {"singular_edges", st.singular_edges},
             {"singular_by_kind", kinds},
             {"inverted_tets", st.inverted_tets},
             {"grid_scale", to.grid_scale}};
  return b;
}

/// `pm` / `pa`: the read and sanitized .hexex (null for hex mesh files).
Result<Built> build_scene(const RenderCliOptions& o, const CutPlane& cut, ParamMesh* pm,
                          const ParamAnalysis& pa, Json& stages) {
  if (!pm) {
    if (o.what != "mesh")
      return make_error(ErrorCode::Usage, "--what " + o.what + " needs a .hexex input (" + o.input +
                                              " is a hex mesh: use --what mesh)");
    return hex_file_scene(o, cut);
  }
  if (o.what == "mesh") return igm_mesh_scene(o, *pm, pa, cut);
  if (o.what == "complex" || o.what == "quantization")
    return complex_or_quantization_scene(o, *pm, stages);
  return tets_scene(o, *pm, pa, cut);
}

Result<RenderOptions> render_options(const std::string& view, const std::vector<int>& size) {
  auto v = parse_view(view);
  if (!v) return v.error();
  if (size.size() != 2 || size[0] < 16 || size[1] < 16 || size[0] > 8192 || size[1] > 8192)
    return make_error(ErrorCode::Usage, "--size W H: each between 16 and 8192");
  RenderOptions ro;
  ro.view = *v;
  ro.width = size[0];
  ro.height = size[1];
  return ro;
}

int run_render(const RenderCliOptions& o0) {
  Stopwatch total;
  RenderCliOptions o = o0;
  if (o.what.empty()) o.what = is_hexex(o.input) ? "complex" : "mesh";
  auto ro = render_options(o.view, o.size);
  if (!ro) return report_error(ro.error(), o.common);
  auto cut = parse_cut(o.cut);
  if (!cut) return report_error(cut.error(), o.common);
  ro->supersample = o.supersample;
  ro->legend = !o.no_legend;
  ro->caption = !o.no_caption;
  ro->labels = o.labels == "on"    ? LabelPolicy::On
               : o.labels == "off" ? LabelPolicy::Off
                                   : LabelPolicy::Auto;
  Json stages = Json::object(), sanitized = nullptr;
  Stopwatch sw;
  std::optional<ParamMesh> pm;
  ParamAnalysis pa;
  if (is_hexex(o.input)) {
    auto read = load_param_mesh(o.input);
    if (!read) return report_error(read.error(), o.common);
    pm = std::move(*read);
    stages["read"] = sw.seconds();
    sw.reset();
    if (int rc = sanitize_input(*pm, o.no_sanitize, o.common, sanitized, &pa); rc != kOk) return rc;
    if (o.no_sanitize) pa = analyze(*pm);
    stages["sanitize"] = sw.seconds();
    sw.reset();
  }
  auto built = build_scene(o, *cut, pm ? &*pm : nullptr, pa, stages);
  if (!built) return report_error(built.error(), o.common);
  stages["scene"] = sw.seconds();  // includes the complex and quantize stages when present
  sw.reset();
  const Rendering r = render(built->scene, *ro);
  stages["render"] = sw.seconds();
  sw.reset();
  const std::string png = encode_png(r.image);
  stages["png"] = sw.seconds();
  const bool write = built->failed.empty() || o.force;
  if (write) {
    sw.reset();
    if (auto w = write_file_atomic(o.output, png); !w) return report_error(w.error(), o.common);
    stages["write"] = sw.seconds();
  }
  Json j = Json::object();
  j["ok"] = built->failed.empty();
  j["input"] = o.input;
  j["output"] = o.output;
  j["written"] = write;
  j["what"] = o.what;
  j["view"] = ro->view.name;
  j["cut"] = o.cut;
  j["width"] = r.image.width;
  j["height"] = r.image.height;
  j["png_bytes"] = png.size();
  j["verdict"] = built->failed.empty() ? "every check passed" : built->failed;
  j["scene"] = {{"faces", built->scene.faces.size()},
                {"lines", built->scene.lines.size()},
                {"dots", built->scene.dots.size()},
                {"labels", built->scene.labels.size()},
                {"labels_drawn", r.labels_drawn}};
  for (auto& [k, v] : built->stats.items()) j[k] = v;
  if (!sanitized.is_null()) j["sanitize"] = sanitized;
  j["stage_seconds"] = stages;
  j["seconds"] = total.seconds();
  if (o.common.json)
    print_json(j);
  else
    std::printf("render: %s %s -> %s (%dx%d, %zu faces, %zu lines, %d labels, %zu bytes)%s\n",
                o.what.c_str(), o.input.c_str(), write ? o.output.c_str() : "(not written)",
                r.image.width, r.image.height, built->scene.faces.size(), built->scene.lines.size(),
                r.labels_drawn, png.size(),
                built->failed.empty() ? "" : (": " + built->failed).c_str());
  if (!built->failed.empty()) o.common.logger().info("check failed: " + built->failed);
  return built->failed.empty() ? kOk : kCheckFailed;
}

}  // namespace

void add_png_options(CLI::App* cmd, PngCliOptions& o) {
  cmd->add_option("--png", o.path,
                  "Also write a picture of the hex mesh (PNG; see `hexquant render`)");
  cmd->add_option("--png-view", o.view, "View of the picture (iso, x, -x, y, -y, z, -z, AZ,EL)");
  cmd->add_option("--png-cut", o.cut, "Cut-away of the picture (AXIS:FRACTION, -AXIS:FRACTION)");
  cmd->add_option("--png-size", o.size, "Picture size in pixels (W H)")->expected(2);
}

Result<bool> check_png_options(const PngCliOptions& o) {
  if (o.path.empty()) return true;
  auto ro = render_options(o.view, o.size);
  if (!ro) return ro.error();
  auto cut = parse_cut(o.cut);
  if (!cut) return cut.error();
  return true;
}

Result<std::string> hex_mesh_png(const HexMesh& mesh, const PngCliOptions& o,
                                 const std::string& title) {
  auto ro = render_options(o.view, o.size);
  if (!ro) return ro.error();
  auto cut = parse_cut(o.cut);
  if (!cut) return cut.error();
  HexSceneOptions ho;
  ho.cut = *cut;
  ho.title = title;
  return encode_png(render(hex_mesh_scene(mesh, ho), *ro).image);
}

void register_render(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw a picture (PNG) without a display: a hex mesh coloured by scaled Jacobian, the "
      "motorcycle complex, a quantization (zero arcs, arc lengths), an integer-grid map's grid "
      "on the boundary, or the singular graph of a tet mesh");
  cmd->add_option("IN", o->input, "Hex mesh (.mesh, .vtk, .ovm) or .hexex")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output, "Output picture (.png)")->required();
  cmd->add_option("--what", o->what,
                  "mesh (hex mesh; of a .hexex: the extracted integer-grid map), complex (default "
                  "for .hexex), quantization, igm (the integer grid on the boundary), tets (the "
                  "singular graph)")
      ->check(CLI::IsMember({"mesh", "complex", "quantization", "igm", "tets"}));
  cmd->add_option("--view", o->view,
                  "iso (default), -iso, x, -x, y, -y, z, -z, or AZ,EL in degrees");
  cmd->add_option(
      "--cut", o->cut,
      "AXIS:FRACTION removes the cells beyond the plane at FRACTION of the bounding box "
      "along AXIS (x, y, z); -AXIS:FRACTION removes those below it (mesh, igm, tets)");
  cmd->add_option("--colour,--color", o->colour,
                  "Hex colours: sj (scaled Jacobian), block (MEDIT reference), none")
      ->check(CLI::IsMember({"sj", "block", "none"}));
  cmd->add_option("--size", o->size, "Picture size in pixels (W H, default 1600 1200)")
      ->expected(2);
  cmd->add_option("--supersample", o->supersample,
                  "Samples per pixel along each axis (1-4, default 2)")
      ->check(CLI::Range(1, 4));
  cmd->add_option("--labels", o->labels, "Arc length labels: auto (up to 400 arcs), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  cmd->add_option("--patches", o->patches, "Complex patches: translucent (default) or none")
      ->check(CLI::IsMember({"translucent", "none"}));
  cmd->add_option("--title", o->title, "First caption line (default: the file name)");
  cmd->add_flag("--no-legend", o->no_legend, "No legend column");
  cmd->add_flag("--no-caption", o->no_caption, "No caption lines at the top left");
  cmd->add_option("--hexes", o->hexes,
                  "quantization: target hexes N; igm: grid of cbrt(N / volume) * map")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scale", o->scale, "quantization: scale s of (9); igm: grid of s * map")
      ->check(CLI::PositiveNumber)
      ->excludes("--hexes");
  cmd->add_option("--range", o->range, "quantization: arc length range")
      ->check(CLI::IsMember({"positive", "nonnegative", "integer"}));
  add_complex_options(cmd, o->source, /*walls_from_input=*/true, /*write_walls=*/false);
  add_no_sanitize(cmd, o->no_sanitize);
  cmd->add_flag("--force", o->force,
                "Write the picture even if what it shows failed its check (exit code stays 1)");
  add_common(cmd, o->common);
  commands.push_back({cmd, [o] { return run_render(*o); }});
}

}  // namespace hexquant::cli
