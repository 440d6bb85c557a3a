// SPDX-License-Identifier: MIT
#include "pipeline/pipeline.h"

#include <cmath>
#include <utility>

#include "core/predicates.h"
#include "seamless/seamless.h"
#include "trace/trace.h"

namespace hexquant {

const char* to_string(Quantizer q) {
  return q == Quantizer::Qgp ? "qgp" : "rounding";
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

/// Extraction and hex-mesh check, shared by both quantizers.
void extract_and_check(PipelineResult& r, const PipelineOptions& o, StageClock& clock) {
  const ParamMesh& map = r.igm->map;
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
  char q[96];
  std::snprintf(q, sizeof q, "min/mean scaled Jacobian %.3f/%.3f, %d negative",
                report.quality.min_sj, report.quality.mean_sj, report.quality.negative);
  clock.done("check", std::string(report.valid_mesh ? "valid" : "INVALID") + " hex mesh, " + q);
  if (!report.valid_mesh) {
    r.failed_stage = "check";
    for (const auto& c : report.checks) {
      if (!c.pass) {
        r.verdict = "hex mesh check " + c.name + " failed: " + c.detail;
        break;
      }
    }
  } else if (report.quality.negative > 0 && o.require_positive_jacobian) {
    r.failed_stage = "check";
    r.verdict = std::to_string(report.quality.negative) + " hexes with negative scaled Jacobian";
  } else if (r.quantized_hexes() >= 0 && r.mesh->n_hexes() != r.quantized_hexes()) {
    r.failed_stage = "check";
    r.verdict = "the hex count " + std::to_string(r.mesh->n_hexes()) +
                " differs from the quantized volume " + std::to_string(r.quantized_hexes());
  }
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

    IgmOptions io;
    // Energy target s' J_in with s' = cbrt(quantized hexes / V): the scale the quantized lengths
    // actually realize. At coarse targets the quantization rounds lengths up (l >= 1 on links),
    // and aiming the map at the requested s instead would fight the constraints.
    io.scale = scale_for_hex_count(static_cast<double>(r.quantization->hexes), volume.get_d());
    io.injectivity = o.injectivity;
    io.logger = o.logger;
    auto igm = compute_integer_grid_map(c->mesh, c->analysis, *pcs, io);
    if (!igm) return igm.error();
    r.igm = std::move(igm).value();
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
