// SPDX-License-Identifier: MIT
// motorcycle_complex_for: the one way every command obtains the MC (traced or from stored walls).
#include <numeric>
#include <string>
#include <utility>

#include "trace/trace.h"

namespace hexquant {

TraceOptions trace_options(const ComplexSource& source) {
  TraceOptions o;
  o.reduce = source.reduce;
  o.keep_singular_walls = source.keep_singular_walls;
  o.split_tori = true;
  o.split_self_adjacent = source.split_self_adjacent;
  o.logger = source.logger;
  return o;
}

Result<TracedComplex> motorcycle_complex_for(const ParamMesh& input, const ComplexSource& source) {
  TracedComplex out;
  Stopwatch sw;
  if (source.walls_from_input) {
    if (!input.has_walls) {
      return make_error(ErrorCode::InvalidInput,
                        input.source + ": the file has no wall section to build the motorcycle "
                                       "complex from (trace the walls instead)");
    }
    out.mesh = input;
    out.input_tet.resize(input.mesh.n_tets());
    std::iota(out.input_tet.begin(), out.input_tet.end(), 0);
  } else {
    auto traced = trace_motorcycle_complex(input, trace_options(source));
    if (!traced) return traced.error();
    out.seconds.emplace_back("trace", sw.seconds());
    // Self-adjacent blocks are legal for the MC builder; the check refuses them only when the
    // splitting was asked to remove them all.
    sw.reset();
    if (source.check_trace) {
      if (auto ok = validate_trace(input, *traced, !source.split_self_adjacent); !ok) return ok.error();
      out.seconds.emplace_back("trace_check", sw.seconds());
    }
    out.traced = true;
    out.trace = traced->stats;
    out.input_tet = std::move(traced->input_tet);
    out.mesh = std::move(traced->mesh);
  }
  sw.reset();
  out.analysis = analyze(out.mesh);
  out.seconds.emplace_back("analyze", sw.seconds());
  McOptions mo = source.mc;
  mo.logger = source.logger;
  auto mc = build_motorcycle_complex(out.mesh, out.analysis, mo);
  if (!mc) return mc.error();
  out.mc = std::move(mc).value();
  for (const auto& [name, s] : out.mc.timings) out.seconds.emplace_back("build_" + name, s);
  return out;
}

}  // namespace hexquant
