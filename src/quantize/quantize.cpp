// SPDX-License-Identifier: MIT
// Algorithm 1 of the paper: the IQP (9) with consistency (7), non-negative blocks (8) and link
// non-collapse (10) from the start, separation constraints (11) added lazily while any is
// violated, then topology constraints (12) for homotopy generators; re-solved warm-started.
#include <algorithm>
#include <cmath>

#include "quantize/entities.h"
#include "quantize/integer_program.h"
#include "quantize/quantize.h"
#include "quantize/separation.h"

namespace hexquant {

using namespace quantize_detail;

const char* to_string(ArcRange r) {
  switch (r) {
    case ArcRange::Positive:
      return "positive";
    case ArcRange::NonNegative:
      return "nonnegative";
    case ArcRange::Integer:
      return "integer";
  }
  return "?";
}

namespace {

double parametric_volume(const MotorcycleComplex& mc) {
  double v = 0;
  for (const Block& b : mc.blocks) {
    double e = 1;
    for (int i = 0; i < 3; ++i) e *= Rational(b.hi[i] - b.lo[i]).get_d();
    v += e;
  }
  return v;
}

void add_row(IntegerProgram& p, std::vector<int> vars, std::vector<int> coeffs, bool eq,
             std::int64_t rhs) {
  // Merge repeated variables (an arc can occur twice on a self-adjacent patch side).
  std::vector<int> v, c;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    bool merged = false;
    for (std::size_t j = 0; j < v.size(); ++j) {
      if (v[j] == vars[i]) {
        c[j] += coeffs[i];
        merged = true;
      }
    }
    if (!merged) {
      v.push_back(vars[i]);
      c.push_back(coeffs[i]);
    }
  }
  Row row;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (c[i] == 0) continue;
    row.vars.push_back(v[i]);
    row.coeffs.push_back(c[i]);
  }
  if (row.vars.empty()) return;  // trivially satisfied (e.g. identical opposite sides)
  row.equality = eq;
  row.rhs = rhs;
  p.rows.push_back(std::move(row));
}

}  // namespace

Result<Quantization> quantize(const MotorcycleComplex& mc, const QuantizeOptions& options) {
  Stopwatch total;
  const Logger& log = options.logger;
  Quantization out;
  out.range = options.range;
  const double volume = parametric_volume(mc);
  out.scale = options.target_hexes > 0 ? std::cbrt(options.target_hexes / volume) : options.scale;
  if (!(out.scale >= 0) || !std::isfinite(out.scale)) {
    return make_error(ErrorCode::Usage, "quantize: the scale must be a finite number >= 0");
  }
  const int n = mc.n_arcs();
  const McIndex ix(mc);
  const EntityIndex ent = collect_entities(mc);

  IntegerProgram p;
  p.target.resize(n);
  p.weight.assign(n, 1.0);
  const std::int64_t lower = options.range == ArcRange::Positive      ? 1
                             : options.range == ArcRange::NonNegative ? 0
                                                                      : -IntegerProgram::kUnbounded;
  p.lower.assign(n, lower);
  p.upper.assign(n, IntegerProgram::kUnbounded);
  for (int a = 0; a < n; ++a) p.target[a] = out.scale * mc.arcs[a].length_d;
  // (7) rectangular patches.
  for (int pi = 0; pi < mc.n_patches(); ++pi) {
    const auto sides = halfpatch_sides(mc, HalfPatchId(PatchId(pi), 0));
    if (sides.size() != 4) {
      return make_error(ErrorCode::InvalidInput, "quantize: patch " + std::to_string(pi) + " has " +
                                                     std::to_string(sides.size()) +
                                                     " sides, not 4 (invalid complex)");
    }
    for (int i = 0; i < 2; ++i) {
      std::vector<int> vars, coeffs;
      for (HalfArcId ha : sides[i].halfarcs) {
        vars.push_back(ha.arc().idx);
        coeffs.push_back(1);
      }
      for (HalfArcId ha : sides[i + 2].halfarcs) {
        vars.push_back(ha.arc().idx);
        coeffs.push_back(-1);
      }
      const std::size_t before = p.rows.size();
      add_row(p, vars, coeffs, true, 0);
      out.constraints.consistency += static_cast<int>(p.rows.size() - before);
    }
  }
  // (8) non-negative block extents (implied by the bounds for the ranges Z>0 and Z>=0).
  if (options.range == ArcRange::Integer) {
    for (const Block& b : mc.blocks) {
      for (int e = 0; e < 12; ++e) {
        std::vector<int> vars, coeffs;
        for (HalfArcId ha : b.edges[e]) {
          vars.push_back(ha.arc().idx);
          coeffs.push_back(1);
        }
        const std::size_t before = p.rows.size();
        add_row(p, vars, coeffs, false, 0);
        out.constraints.block_extent += static_cast<int>(p.rows.size() - before);
      }
    }
  }
  // (10) type (i): singular (and feature) links do not collapse.
  for (const Entity& e : ent.entities) {
    if (e.kind != Entity::Kind::Link || e.halfarcs.empty()) continue;
    std::vector<int> vars, coeffs;
    for (HalfArcId ha : e.halfarcs) {
      vars.push_back(ha.arc().idx);
      coeffs.push_back(1);
    }
    const std::size_t before = p.rows.size();
    add_row(p, vars, coeffs, false, 1);
    out.constraints.link += static_cast<int>(p.rows.size() - before);
  }
  const std::vector<GeneratorCycle> cycles = generator_cycles(ix, ent);
  out.seconds_setup = total.seconds();
  log.info("quantize: " + std::to_string(n) + " arcs, " + std::to_string(p.rows.size()) +
           " initial constraints, " + std::to_string(ent.entities.size()) + " critical entities, " +
           std::to_string(cycles.size()) + " generator cycles, s = " + std::to_string(out.scale));

  IqpOptions solve_options;
  IqpResult best;
  for (int iter = 0; iter < options.max_iterations; ++iter) {
    solve_options.time_limit = std::max(1.0, options.time_limit - total.seconds());
    Stopwatch sw;
    IqpResult r = solve_iqp(p, solve_options);
    out.seconds_solve += sw.seconds();
    ++out.iterations;
    if (!r.feasible) {
      return make_error(ErrorCode::StageFailed,
                        "quantize: the integer program could not be solved (" + r.status +
                            ") in iteration " + std::to_string(iter + 1));
    }
    solve_options.start = r.x;
    sw.reset();
    const QCharts q = build_qcharts(mc, ix.positions, r.x);
    if (!q.consistent) {
      return make_error(ErrorCode::StageFailed,
                        "quantize: q-charts of a consistent solution are "
                        "not path independent (invalid complex)");
    }
    std::vector<LazyRow> rows;
    if (options.lazy_constraints) rows = find_separation_violations(ix, ent, q, r.x);
    int* counter = &out.constraints.separation;
    if (rows.empty() && options.lazy_constraints) {
      rows = find_topology_violations(mc, cycles, r.x);
      counter = &out.constraints.topology;
    }
    out.seconds_discovery += sw.seconds();
    log.verbose("quantize: iteration " + std::to_string(iter + 1) + ": objective " +
                std::to_string(r.objective) + ", " + std::to_string(rows.size()) +
                " violated lazy constraints");
    best = std::move(r);
    if (rows.empty()) break;
    for (LazyRow& lr : rows) {
      log.verbose("  + " + lr.what);
      p.rows.push_back(std::move(lr.row));
      ++*counter;
    }
    if (iter + 1 == options.max_iterations || total.seconds() > options.time_limit) {
      return make_error(ErrorCode::StageFailed, "quantize: no valid quantization within " +
                                                    std::to_string(out.iterations) +
                                                    " iterations / the time limit");
    }
  }
  out.length = best.x;
  out.objective = best.objective;
  out.optimal = best.optimal;
  out.gap = best.gap;
  out.solver_status = best.status;
  out.hexes = quantized_hexes(mc, out.length);
  for (std::int64_t l : out.length) {
    out.zero_arcs += l == 0;
    out.negative_arcs += l < 0;
  }
  out.seconds = total.seconds();
  return out;
}

}  // namespace hexquant
