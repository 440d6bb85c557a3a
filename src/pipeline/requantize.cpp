// SPDX-License-Identifier: MIT
#include "pipeline/requantize.h"

#include <utility>

namespace hexquant {

HexMeshSummary summarize(const HexMesh& m, const HexTopology& t, const BaseComplex& bc) {
  HexMeshSummary s;
  s.hexes = m.n_hexes();
  s.vertices = m.n_vertices() - t.unused_vertices;
  s.blocks = bc.blocks;
  s.non_box_blocks = bc.non_box_blocks;
  s.interior_separatrix_quads = bc.interior_separatrix_quads;
  s.singular = singular_graph(t);
  s.quality = hex_quality(m);
  return s;
}

Result<HexMeshInput> prepare_hex_mesh(const HexMesh& m, const HexLocator& where) {
  Stopwatch sw;
  auto t = build_hex_topology(m, where);
  if (!t) return t.error();
  if (auto g = check_hex_geometry(m, *t, where); !g) return g.error();
  HexMeshInput in;
  in.complex = base_complex(m, *t);
  in.summary = summarize(m, *t, in.complex);
  auto im = induce_seamless_map(m, *t, where);
  if (!im) return im.error();
  in.induced = std::move(im).value();
  in.topology = std::move(t).value();
  in.seconds = sw.seconds();
  return in;
}

Result<RequantizeResult> requantize(HexMeshInput input, const RequantizeOptions& options) {
  Stopwatch total, sw;
  RequantizeResult r;
  r.input = input.summary;
  r.input_blocks = std::move(input.complex.hex_block);
  r.induced_tets = input.induced.map.mesh.n_tets();
  r.stages.push_back({"prepare", input.seconds});

  PipelineOptions po = options.pipeline;
  po.extract = true;
  po.density = options.density;
  po.density_target_hexes = options.target_hexes > 0 ? options.target_hexes : r.input.hexes;
  auto p = run_pipeline(std::move(input.induced.map), po);
  if (!p) return p.error();
  r.pipeline = std::move(p).value();
  r.stages.push_back({"pipeline", sw.seconds()});
  sw.reset();
  if (!r.pipeline.ok()) {
    r.failed_stage = r.pipeline.failed_stage;
    r.verdict = r.pipeline.verdict;
    r.seconds = total.seconds();
    return r;
  }

  // The output is a hex mesh like any other: its topology, base complex and singular graph.
  const HexMesh& out = *r.pipeline.mesh;
  auto t = build_hex_topology(out);
  if (!t) {
    r.failed_stage = "output";
    r.verdict = "the output is not a valid hex mesh: " + t.error().message;
  } else {
    BaseComplex bc = base_complex(out, *t);
    r.output = summarize(out, *t, bc);
    r.output_blocks = std::move(bc.hex_block);
    r.singularities_kept = r.output.singular.same_structure(r.input.singular);
    if (!r.singularities_kept) {
      r.failed_stage = "singularities";
      r.verdict = "the singular graph changed: input " + to_string(r.input.singular) + "; output " +
                  to_string(r.output.singular);
    }
  }
  r.stages.push_back({"output", sw.seconds()});
  r.seconds = total.seconds() + input.seconds;
  return r;
}

}  // namespace hexquant
