// SPDX-License-Identifier: MIT
// The blockwise integer-grid map: collapse plan, layout check, cone maps, overlay, exact check.
#include "blockwise/blockwise.h"

#include <cmath>
#include <ctime>
#include <string>

#include "blockwise/cone.h"
#include "blockwise/layout.h"
#include "blockwise/overlay.h"
#include "core/predicates.h"

namespace hexquant {
namespace {

Result<bool> check_lengths(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length) {
  if (static_cast<int>(length.size()) != mc.n_arcs()) {
    return make_error(ErrorCode::InvalidInput, "blockwise: expected one length per arc (" +
                                                   std::to_string(mc.n_arcs()) + "), got " +
                                                   std::to_string(length.size()));
  }
  for (int a = 0; a < mc.n_arcs(); ++a) {
    if (length[a] < 0) {
      return make_error(ErrorCode::InvalidInput,
                        "blockwise: arc " + std::to_string(a) + " has negative length " +
                            std::to_string(length[a]) +
                            "; the blockwise map needs lengths >= 0 (range Z>0 or Z>=0)",
                        {a});
    }
  }
  return true;
}

/// The cones of all blocks. A layout image that is not positive means epsilon is too large for
/// the non-zero elements around the zero ones (the first-order argument of the collapse plan
/// holds for every small enough epsilon): shrink it and rebuild.
Result<std::vector<blockwise::BlockCone>> build_cones(const MotorcycleComplex& mc,
                                                      blockwise::Layout& lay, int& shrinks,
                                                      bool kernel, BlockwiseReport& rep,
                                                      const Logger& log) {
  for (shrinks = 0; shrinks <= 40; ++shrinks) {
    std::vector<blockwise::BlockCone> cones;
    Error failure;
    bool ok = true;
    auto centres = blockwise::patch_centres(mc, lay, kernel);
    if (!centres) return centres.error();
    rep.kernel_centres = 0;
    for (const auto& c : *centres) rep.kernel_centres += c.kernel ? 1 : 0;
    for (int b = 0; b < mc.n_blocks() && ok; ++b) {
      auto c = blockwise::build_block_cone(mc, lay, *centres, BlockId(b), kernel);
      if (!c) {
        failure = c.error();
        ok = false;
      } else {
        cones.push_back(std::move(c).value());
      }
    }
    if (ok) return cones;
    if (failure.code != ErrorCode::CheckFailed) return failure;
    log.verbose(failure.message + "; epsilon / 4");
    lay.set_epsilon(Rational(lay.epsilon / 4));
  }
  return make_error(ErrorCode::StageFailed,
                    "blockwise: the layout stays non-positive for every epsilon tried");
}

void fill_report(const ParamMesh& map, const blockwise::Layout& lay,
                 const BlockwiseOptions& options, IgmReport& r) {
  const ParamAnalysis pa = analyze(map);
  r.check = check_integer_grid_map(map, pa, options.check);
  r.valid_igm = r.check.valid;
  r.volume = r.check.volume;
  r.hexes = static_cast<std::int64_t>(std::llround(r.volume.get_d()));
  // The quantized volume: sum over blocks of the products of their integer extents.
  std::int64_t expected = 0;
  for (std::size_t b = 0; b < lay.qbox_lo.size(); ++b) {
    std::int64_t v = 1;
    for (int k = 0; k < 3; ++k) v *= lay.qbox_hi[b][k] - lay.qbox_lo[b][k];
    expected += v;
  }
  r.expected_hexes = expected;
  r.inverted_tets = pa.inverted_tets + pa.degenerate_tets;
  r.inverted_tets_before = r.inverted_tets;
  r.double_exact = true;
  for (const Vec3Q& x : map.chart)
    for (int k = 0; k < 3; ++k) r.double_exact = r.double_exact && Rational(x[k].get_d()) == x[k];
}

}  // namespace

Result<BlockwiseResult> compute_blockwise_igm(const ParamMesh& pm, const ParamAnalysis& pa,
                                              const MotorcycleComplex& mc,
                                              const std::vector<std::int64_t>& length,
                                              const BlockwiseOptions& options) {
  (void)pa;
  Stopwatch total;
  const std::clock_t cpu0 = std::clock();
  auto ok = check_lengths(mc, length);
  if (!ok) return ok.error();
  BlockwiseResult out;
  BlockwiseReport& rep = out.report;
  rep.tets_in = pm.mesh.n_tets();
  rep.vertices_in = pm.mesh.n_vertices();
  Stopwatch sw;
  auto lay = blockwise::plan_layout(mc, length, options.folded_plan);
  if (!lay) return lay.error();
  rep.plan = lay->plan;
  rep.stages.push_back({"plan", sw.seconds()});
  if (options.check_layout) {
    sw.reset();
    auto checked = blockwise::check_layout(mc, length, *lay);
    if (!checked) return checked.error();
    rep.stages.push_back({"check_layout", sw.seconds()});
  }
  sw.reset();
  int shrinks = 0;
  auto cones = build_cones(mc, *lay, shrinks, options.kernel_centres, rep, options.logger);
  if (!cones) return cones.error();
  for (const auto& c : *cones) {
    rep.cone_cells += static_cast<int>(c.cells.size());
    rep.kernel_apexes += c.kernel_apex ? 1 : 0;
  }
  rep.plan.denominator = lay->epsilon.get_den().get_si();
  rep.stages.push_back({"cones", sw.seconds()});
  options.logger.info("blockwise: " + std::to_string(rep.plan.zero_arcs) + " zero arcs, " +
                      std::to_string(rep.plan.moved_sheets) + " moved plane classes, " +
                      std::to_string(rep.cone_cells) + " cone cells (" +
                      std::to_string(rep.kernel_centres) + " patch centres and " +
                      std::to_string(rep.kernel_apexes) + " block apexes in the kernel)");
  sw.reset();
  auto ov = blockwise::build_overlay(pm, mc, *cones, options.check_tiling);
  if (!ov) return ov.error();
  rep.clipped_tets = ov->clipped_tets;
  rep.multi_piece_tets = ov->multi_piece_tets;
  rep.subdivided_tets = ov->subdivided_tets;
  rep.overlay_rounds = ov->rounds;
  rep.stages.push_back({"overlay", sw.seconds()});
  sw.reset();
  rep.exact_vertices = blockwise::round_new_vertices(mc, *ov, pm.mesh.n_vertices());
  rep.stages.push_back({"round", sw.seconds()});
  sw.reset();
  auto map = blockwise::assemble_map(pm, mc, std::move(ov).value());
  if (!map) return map.error();
  rep.tets = map->mesh.n_tets();
  rep.vertices = map->mesh.n_vertices();
  rep.stages.push_back({"assemble", sw.seconds()});
  sw.reset();
  IgmReport& ir = out.igm.report;
  fill_report(*map, *lay, options, ir);
  rep.stages.push_back({"check", sw.seconds()});
  out.igm.map = std::move(map).value();
  rep.seconds = total.seconds();
  for (const StageTime& s : rep.stages) ir.stages.push_back(s);
  ir.seconds = rep.seconds;
  // The IgmReport fields every caller reads (igm/igm.h): which method made the map, the tets the
  // exact overlay added, and the process CPU seconds of the call.
  ir.method = "blockwise";
  ir.tets_added = rep.tets - rep.tets_in;
  ir.cpu_seconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  options.logger.info("blockwise: " + std::string(ir.valid_igm ? "valid" : "INVALID") +
                      " integer-grid map on " + std::to_string(rep.tets) + " tets (" +
                      std::to_string(rep.tets_in) + " in), " + std::to_string(ir.hexes) + " hexes");
  return out;
}

}  // namespace hexquant
