// SPDX-License-Identifier: MIT
// Hex-mesh re-quantization (paper Sec. 7.2.1): a hex mesh induces a seamless map (hexmesh/), the
// pipeline quantizes it coarsely and extracts at sub-integer resolution, giving a mesh with the
// same singularities, about the input's resolution and (usually) a far simpler base complex.
//
// Requires: a HexMesh. Produces: the input's validation, base complex and induced map
//   (prepare_hex_mesh), then RequantizeResult: the pipeline's reports, the output mesh, both base
//   complexes, and the verdict (the output passes the extraction checks and keeps the input's
//   singular graph), or the stage that failed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "extract/extract.h"
#include "hexmesh/hexmesh.h"
#include "pipeline/pipeline.h"

namespace hexquant {

/// Counts of a hex mesh that the re-quantization compares before and after.
struct HexMeshSummary {
  int hexes = 0, vertices = 0;
  int blocks = 0, non_box_blocks = 0, interior_separatrix_quads = 0;
  SingularGraph singular;
  QualityStats quality;
};
HexMeshSummary summarize(const HexMesh& m, const HexTopology& t, const BaseComplex& bc);

/// A validated input hex mesh and what it induces.
struct HexMeshInput {
  HexTopology topology;
  BaseComplex complex;
  HexMeshSummary summary;
  InducedMap induced;
  double seconds = 0;
};
/// build_hex_topology + check_hex_geometry + base_complex + induce_seamless_map: InvalidInput for
/// meshes that are not valid hex meshes (named by `where`), StageFailed if the induced map fails
/// its comparison with the hex mesh.
Result<HexMeshInput> prepare_hex_mesh(const HexMesh& m, const HexLocator& where = {});

struct RequantizeOptions {
  /// The pipeline on the induced map. Its scale defaults to 0 here (the coarsest valid
  /// quantization, objective (9) with s = 0); target_hexes / scale ask for finer ones.
  PipelineOptions pipeline = [] {
    PipelineOptions o;
    o.scale = 0;
    return o;
  }();
  /// Output resolution: K hexes per parametric unit per axis if > 0; otherwise K is chosen so
  /// that the output hex count is closest to target_hexes (0: to the input's hex count).
  int density = 0;
  double target_hexes = 0;
};

struct RequantizeResult {
  HexMeshSummary input, output;
  std::vector<int> input_blocks, output_blocks;  // block id per hex, for inspection
  int induced_tets = 0;
  PipelineResult pipeline;
  bool singularities_kept = false;
  /// Empty if every check passed: the pipeline's, the output's topology and its singular graph.
  std::string failed_stage, verdict;
  std::vector<PipelineStage> stages;  // prepare, pipeline, output
  double seconds = 0;
  bool ok() const { return failed_stage.empty(); }
};

/// Runs the pipeline on input.induced (moved out) and analyses the output mesh.
Result<RequantizeResult> requantize(HexMeshInput input, const RequantizeOptions& options);

}  // namespace hexquant
