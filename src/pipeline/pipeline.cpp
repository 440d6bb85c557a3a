// SPDX-License-Identifier: MIT
#include "pipeline/pipeline.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/predicates.h"
#include "seamless/seamless.h"
#include "trace/trace.h"

namespace hexquant {

const char* to_string(Quantizer q) {
  return q == Quantizer::Qgp ? "qgp" : "rounding";
}

const char* to_string(IgmMethod m) {
  return m == IgmMethod::Auto ? "auto" : (m == IgmMethod::Global ? "global" : "blockwise");
}

std::int64_t PipelineResult::quantized_hexes() const {
  if (quantization) return quantization->hexes;
  if (igm) return igm->report.hexes;
  return -1;
}

namespace {

/// Times one stage and prints its progress line.
class StageClock {
 public:
  StageClock(PipelineResult& r, const Logger& log) : r_(r), log_(log) {}
  void done(const std::string& name, const std::string& what) {
    const double s = sw_.seconds();
    r_.stages.push_back({name, s});
    log_.info(name + ": " + what + " (" + fmt_seconds(s) + ")");
    sw_.reset();
  }

 private:
  static std::string fmt_seconds(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f s", s);
    return buf;
  }
  PipelineResult& r_;
  const Logger& log_;
  Stopwatch sw_;
};

Result<TracedComplex> obtain_complex(const ParamMesh& input, const PipelineOptions& o) {
  ComplexSource source;  // QGP3D's defaults (mc.md §8.1)
  source.walls_from_input = o.walls_from_input;
  source.logger = o.logger;
  auto c = motorcycle_complex_for(input, source);
  if (!c) return c.error();
  return c;
}

std::string count_line(const char* what, std::int64_t n) {
  return std::to_string(n) + " " + what;
}

/// The first failed structural check of a hex mesh report ("" if none).
std::string failed_check(const HexMeshReport& report) {
  for (const auto& c : report.checks)
    if (!c.pass) return "hex mesh check " + c.name + " failed: " + c.detail;
  return "";
}

std::string quality_line(const HexMeshReport& report) {
  char q[96];
  std::snprintf(q, sizeof q, "min/mean scaled Jacobian %.3f/%.3f, %d negative",
                report.quality.min_sj, report.quality.mean_sj, report.quality.negative);
  return q;
}

/// The hex geometry stage and the re-check of its result (connectivity is unchanged, so the
/// structural checks must still pass; the quality and measurements are the final ones).
void optimize_and_check(PipelineResult& r, const ParamMesh& map, const ParamAnalysis& pa,
                        const PipelineOptions& o, StageClock& clock) {
  OptimizeOptions oo = o.optimization;
  oo.logger = o.logger;
  oo.hausdorff = false;  // measured by check_hex_mesh before and after
  auto opt = optimize_hex_mesh(*r.mesh, surface_reference(map, pa), oo);
  if (!opt) {
    r.failed_stage = "optimize";
    r.verdict = opt.error().message;
    return;
  }
  const OptimizeReport& rep = opt->report;
  clock.done("optimize", std::to_string(rep.before.quality.nonpositive) + " -> " +
                             std::to_string(rep.after.quality.nonpositive) +
                             " non-positive hexes, " + std::to_string(rep.moved_vertices) +
                             " vertices moved");
  const HexMeshReport after = check_hex_mesh(opt->mesh, *r.reference, o.hex_check);
  clock.done("check_optimized", std::string(after.valid_mesh ? "valid" : "INVALID") +
                                    " hex mesh, " + quality_line(after));
  r.extracted_report = r.mesh_report;
  r.mesh_report = after;
  r.optimize_report = rep;
  auto copy_hausdorff = [](GeometryStats& g, const HexMeshReport& h) {
    g.hausdorff = h.hausdorff;
    g.hausdorff_upper = h.hausdorff_upper;
    g.hausdorff_relative = h.hausdorff_relative;
  };
  copy_hausdorff(r.optimize_report->before, *r.extracted_report);
  copy_hausdorff(r.optimize_report->after, after);
  r.mesh = std::move(opt->mesh);
  if (!after.valid_mesh) {
    r.failed_stage = "optimize";
    r.verdict = "after optimization: " + failed_check(after);
  }
}

/// Extraction and hex-mesh check, shared by both quantizers.
void extract_and_check(PipelineResult& r, const PipelineOptions& o, StageClock& clock) {
  std::optional<ParamMesh> scaled;  // the map at sub-integer resolution (density K > 1)
  if (r.density > 1) scaled = scale_map(r.igm->map, r.density);
  const ParamMesh& map = scaled ? *scaled : r.igm->map;
  const ParamAnalysis pa = analyze(map);
  ExtractOptions eo = o.extraction;
  eo.logger = o.logger;
  auto ex = extract_hex_mesh(map, pa, eo);
  if (!ex) {
    r.failed_stage = "extract";
    r.verdict = ex.error().message;
    return;
  }
  clock.done("extract", count_line("hexes", ex->mesh.n_hexes()) + ", " +
                            count_line("skipped cells", ex->stats.skipped_cells()));
  r.reference = map_reference(map, pa);
  const HexMeshReport report = check_hex_mesh(ex->mesh, *r.reference, o.hex_check);
  r.extract_stats = ex->stats;
  r.mesh = std::move(ex->mesh);
  r.mesh_report = report;
  clock.done("check", std::string(report.valid_mesh ? "valid" : "INVALID") + " hex mesh, " +
                          quality_line(report));
  if (!report.valid_mesh) {
    r.failed_stage = "check";
    r.verdict = failed_check(report);
    return;
  }
  if (const std::int64_t k3 = std::int64_t{r.density} * r.density * r.density;
      r.quantized_hexes() >= 0 && r.mesh->n_hexes() != r.quantized_hexes() * k3) {
    r.failed_stage = "check";
    r.verdict = "the hex count " + std::to_string(r.mesh->n_hexes()) +
                " differs from the quantized volume " + std::to_string(r.quantized_hexes()) +
                (k3 > 1 ? " times density^3 = " + std::to_string(k3) : std::string());
    return;
  }
  if (o.optimize) {
    optimize_and_check(r, map, pa, o, clock);
    if (!r.ok()) return;
  }
  if (r.mesh_report->quality.negative > 0 && o.require_positive_jacobian) {
    r.failed_stage = o.optimize ? "optimize" : "check";
    r.verdict =
        std::to_string(r.mesh_report->quality.negative) + " hexes with negative scaled Jacobian";
  }
}

int density_for(const PipelineOptions& o, std::int64_t quantized) {
  if (o.density > 0) return o.density;
  if (o.density_target_hexes > 0 && quantized > 0) {
    // The K whose hex count quantized * K^3 is closest to the target.
    const double q = static_cast<double>(quantized);
    const int k0 = static_cast<int>(
        std::clamp(std::floor(std::cbrt(o.density_target_hexes / q)), 1.0, 1000.0));
    const auto miss = [&](int k) { return std::abs(q * k * k * k - o.density_target_hexes); };
    return miss(k0 + 1) < miss(k0) ? k0 + 1 : k0;
  }
  return 1;
}

Result<Quantization> requantize(const MotorcycleComplex& mc, const PipelineOptions& o, double scale,
                                ArcRange range, PipelineResult& r) {
  QuantizeOptions qo;
  qo.scale = scale;
  qo.range = range;
  qo.time_limit = o.quantize_time_limit;
  qo.logger = o.logger;
  auto q = quantize(mc, qo);
  if (!q) return q.error();
  r.quantization_check = check_quantization(mc, q->length);
  if (!r.quantization_check.valid)
    return make_error(ErrorCode::StageFailed, "re-quantization with range " +
                                                  std::string(to_string(range)) + " is invalid");
  r.warnings.push_back("blockwise map: re-quantized with range " + std::string(to_string(range)) +
                       " (" + std::to_string(q->hexes) + " hexes)");
  return q;
}

/// The blockwise map (src/blockwise) for the pipeline's quantization; lengths >= 0 are needed, and
/// zero arcs that cannot collapse need a Z>0 quantization.
Result<IgmResult> blockwise_map(const TracedComplex& c, const PipelineOptions& o, double scale,
                                PipelineResult& r) {
  if (r.quantization->negative_arcs > 0) {
    auto q = requantize(c.mc, o, scale, ArcRange::NonNegative, r);
    if (!q) return q.error();
    r.quantization = std::move(q).value();
  }
  BlockwiseOptions bo;
  bo.logger = o.logger;
  auto b = compute_blockwise_igm(c.mesh, c.analysis, c.mc, r.quantization->length, bo);
  if (!b && b.error().code == ErrorCode::StageFailed && r.quantization->zero_arcs > 0) {
    o.logger.info("blockwise: " + b.error().message);
    auto q = requantize(c.mc, o, scale, ArcRange::Positive, r);
    if (!q) return q.error();
    r.quantization = std::move(q).value();
    b = compute_blockwise_igm(c.mesh, c.analysis, c.mc, r.quantization->length, bo);
  }
  if (!b) return b.error();
  r.blockwise = b->report;
  r.igm_method = "blockwise";
  return std::move(b->igm);
}

std::string first_ids(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < 10; ++i)
    s += (i ? ", " : "") + std::to_string(ids[i]);
  return ids.size() > 10 ? s + ", ..." : s;
}

/// Tets of the input that are inverted or flat in 3D (exact), as an InvalidInput error.
Result<bool> check_input_orientation(const ParamMesh& input) {
  const TetMesh& m = input.mesh;
  int inverted = 0, flat = 0;
  std::vector<int> bad;
  for (int t = 0; t < m.n_tets(); ++t) {
    const auto& v = m.tet(t);
    const Sign s = orient3d(m.position(v[0]), m.position(v[1]), m.position(v[2]), m.position(v[3]));
    if (s == Sign::Positive) continue;
    (s == Sign::Negative ? inverted : flat) += 1;
    bad.push_back(t);
  }
  if (bad.empty()) return true;
  return make_error(ErrorCode::InvalidInput,
                    input.source + ": " + std::to_string(inverted) + " tets inverted and " +
                        std::to_string(flat) + " degenerate in 3D (tets " + first_ids(bad) +
                        "): the hex mesh would fold there (allow_inverted_input / "
                        "--allow-inverted-input to mesh it anyway)",
                    bad);
}

}  // namespace

Result<bool> check_meshing_input(const ParamMesh& input, bool allow_inverted) {
  std::vector<int> far;
  for (int v = 0; v < input.mesh.n_vertices(); ++v) {
    const Vec3d& p = input.mesh.position(v);
    for (int k = 0; k < 3; ++k) {
      if (!(std::fabs(p[k]) <= kMaxMeshCoordinate)) {
        far.push_back(v);
        break;
      }
    }
  }
  if (!far.empty()) {
    return make_error(ErrorCode::InvalidInput,
                      input.source + ": " + std::to_string(far.size()) +
                          " vertices have a coordinate beyond +-1e100 (vertices " + first_ids(far) +
                          "): the hex mesh's volumes and Jacobians would overflow",
                      far);
  }
  if (!allow_inverted) return check_input_orientation(input);
  return true;
}

Result<PipelineResult> run_pipeline(ParamMesh input, const PipelineOptions& o) {
  Stopwatch total;
  PipelineResult r;
  r.quantizer = o.quantizer;
  r.input_tets = input.mesh.n_tets();
  StageClock clock(r, o.logger);
  if (o.extract) {
    if (auto ok = check_meshing_input(input, o.allow_inverted_input); !ok) return ok.error();
  }

  ParamAnalysis pa;
  if (o.sanitize) {
    SanitizeOptions so;
    so.align_walls = input.has_walls;  // as every command's automatic sanitization
    so.logger = o.logger;
    auto s = ensure_truly_seamless(input, so, &pa);
    if (!s) return s.error();
    r.sanitized = s->ran;
    r.sanitize_max_displacement = s->max_displacement;
    clock.done("sanitize", s->ran ? "snapped to a truly seamless map" : "already truly seamless");
  } else {
    pa = analyze(input);
    clock.done("analyze", count_line("singular edges", pa.singular_edges.size()));
  }
  const Rational volume = parametric_volume(input);
  if (o.target_hexes > 0) {
    r.scale = scale_for_hex_count(o.target_hexes, volume.get_d());
  } else {
    r.scale = o.scale;
  }
  if (!(r.scale >= 0) || !std::isfinite(r.scale)) {
    return make_error(ErrorCode::InvalidInput,
                      input.source + ": no finite scale >= 0 for this target (parametric volume " +
                          std::to_string(volume.get_d()) + ")");
  }
  if (r.scale == 0 && o.quantizer == Quantizer::Rounding) {
    return make_error(ErrorCode::Usage,
                      "scale 0 (the coarsest quantization) needs the qgp quantizer; rounding "
                      "the map scaled by 0 has no hexes");
  }

  if (o.quantizer == Quantizer::Rounding) {
    r.tets = input.mesh.n_tets();
    RoundingOptions ro;
    ro.scale = r.scale;
    ro.injectivity = o.injectivity;
    ro.logger = o.logger;
    auto igm = compute_rounding_igm(input, pa, ro);
    if (!igm) return igm.error();
    r.igm = std::move(igm).value();
  } else {
    auto c = obtain_complex(input, o);
    if (!c) return c.error();
    r.tets = c->mesh.mesh.n_tets();
    r.min_tet_volume_ratio = c->trace.min_volume_ratio;
    r.blocks = c->mc.n_blocks();
    r.patches = c->mc.n_patches();
    r.arcs = c->mc.n_arcs();
    r.nodes = c->mc.n_nodes();
    if (o.validate_complex) {
      const McValidation v = validate(c->mc, c->mesh, c->analysis);
      if (!v.ok()) {
        r.failed_stage = "complex";
        r.verdict = "motorcycle complex invalid: " + v.failures.front();
        r.seconds = total.seconds();
        return r;
      }
    }
    clock.done("complex", count_line("blocks", r.blocks) + ", " + count_line("arcs", r.arcs) +
                              " on " + count_line("tets", r.tets));

    QuantizeOptions qo;
    qo.scale = r.scale;
    qo.range = o.range;
    qo.time_limit = o.quantize_time_limit;
    qo.logger = o.logger;
    auto q = quantize(c->mc, qo);
    if (!q) return q.error();
    r.quantization = std::move(q).value();
    r.first_quantized_hexes = r.quantization->hexes;
    r.quantization_check = check_quantization(c->mc, r.quantization->length);
    clock.done("quantize", count_line("hexes", r.quantization->hexes) + ", " +
                               (r.quantization_check.valid ? "valid" : "INVALID"));
    if (!r.quantization_check.valid) {
      r.failed_stage = "quantize";
      r.verdict = "quantization invalid: " + (r.quantization_check.violations.empty()
                                                  ? std::string("inconsistent")
                                                  : r.quantization_check.violations.front());
      r.seconds = total.seconds();
      return r;
    }

    auto pcs = extract_path_constraints(c->mc, c->mesh, c->analysis, *r.quantization);
    if (!pcs) return pcs.error();
    r.path_constraints = static_cast<int>(pcs->constraints.size());
    clock.done("path_constraints", count_line("constraints", r.path_constraints));

    if (o.igm_method != IgmMethod::Blockwise) {
      IgmOptions io;
      // Energy target s' J_in with s' the scale the quantized lengths actually realize: at coarse
      // targets the quantization rounds lengths up (l >= 1 on links), and aiming the map at the
      // requested s instead would fight the constraints. s' is fitted to the path constraints
      // (realized_scale); cbrt(hexes / V) overestimates it when a few short arcs are rounded up
      // (hand.hexex at N = 1000: 1540 hexes, s' 1.17 vs the offsets' 1.0, constraints 3.8 units
      // off the target map).
      io.scale = realized_scale(c->mesh, c->analysis, *pcs);
      if (!(io.scale > 0))
        io.scale = scale_for_hex_count(static_cast<double>(r.quantization->hexes), volume.get_d());
      io.injectivity = o.injectivity;
      io.logger = o.logger;
      auto igm = compute_integer_grid_map(c->mesh, c->analysis, *pcs, io);
      if (!igm) return igm.error();
      r.igm = std::move(igm).value();
      r.igm_method = "global";
    }
    const bool global_ok = r.igm && r.igm->report.valid_igm;
    if (o.igm_method == IgmMethod::Blockwise || (o.igm_method == IgmMethod::Auto && !global_ok)) {
      if (r.igm) {
        r.global_verdict = r.igm->report.check.reason;
        clock.done("igm", "INVALID global integer-grid map (" + r.global_verdict +
                              "), trying the blockwise map");
      }
      auto b = blockwise_map(*c, o, r.scale, r);
      if (!b) return b.error();
      r.igm = std::move(b).value();
    }
  }
  const IgmReport& ir = r.igm->report;
  clock.done("igm", std::string(ir.valid_igm ? "valid" : "INVALID") + " integer-grid map, " +
                        count_line("inverted tets", ir.inverted_tets) + " (" +
                        std::to_string(ir.inverted_tets_before) + " before repair)");
  if (!ir.valid_igm) {
    r.failed_stage = "igm";
    r.verdict = "not a valid integer-grid map: " + ir.check.reason;
  } else if (r.quantization && ir.hexes != r.quantization->hexes) {
    r.failed_stage = "igm";
    r.verdict = "the map's volume " + std::to_string(ir.hexes) +
                " differs from the quantized volume " + std::to_string(r.quantization->hexes);
  } else if (o.extract) {
    r.density = density_for(o, r.quantized_hexes());
    extract_and_check(r, o, clock);
  }
  if (r.mesh_report && r.mesh_report->quality.negative > 0 && !o.require_positive_jacobian) {
    r.warnings.push_back(std::to_string(r.mesh_report->quality.negative) +
                         " hexes with negative scaled Jacobian");
  }
  r.seconds = total.seconds();
  return r;
}

}  // namespace hexquant
