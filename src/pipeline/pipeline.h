// SPDX-License-Identifier: MIT
// The whole method in one call: seamless map -> motorcycle complex -> quantization -> path
// constraints -> integer-grid map -> hex mesh, with every stage's result checked before the next
// one starts (paper Fig. 2), or the classical rounding baseline for comparison.
//
// Requires: a ParamMesh as read from a .hexex file (sanitized here unless switched off).
// Produces: PipelineResult: each stage's report, the stage that failed a check (if any), the
//   integer-grid map and the hex mesh with its quality/structure report.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "extract/extract.h"
#include "igm/igm.h"
#include "mc/mc.h"
#include "param/param.h"
#include "quantize/quantize.h"

namespace hexquant {

enum class Quantizer {
  Qgp,       // guaranteed-valid quantization of the motorcycle complex (the paper's method)
  Rounding,  // incremental rounding of the relaxed seamless map (the baseline)
};
const char* to_string(Quantizer q);

struct PipelineOptions {
  Quantizer quantizer = Quantizer::Qgp;
  /// Target number of hexes N (> 0: s = cbrt(N / parametric volume), scale_for_hex_count);
  /// otherwise `scale` is used.
  double target_hexes = 0;
  /// s >= 0; s = 0 is the coarsest quantization (the paper's headline setting; qgp only).
  double scale = 1.0;
  ArcRange range = ArcRange::Integer;
  /// Sanitize the input first (ensure_truly_seamless; only an exact check if it already is).
  bool sanitize = true;
  /// Build the MC from the walls stored in the input instead of tracing it.
  bool walls_from_input = false;
  /// Stop after the integer-grid map (no extraction), as `hexquant igm` does.
  bool extract = true;
  /// The hex mesh is the image of the input's 3D tets, so an input tet that is inverted or flat
  /// in 3D (exact orient3d <= 0) makes it fold: such input is InvalidInput (naming the tets)
  /// when a mesh is extracted, unless this is set.
  bool allow_inverted_input = false;
  /// Run the independent MC validator (src/mc validate) before quantizing. Default on.
  bool validate_complex = true;
  /// Count hexes with a negative scaled Jacobian as a failed check (default: reported only; a
  /// valid integer-grid map can still give hexes that are non-convex in 3D).
  bool require_positive_jacobian = false;
  double quantize_time_limit = 300;
  InjectivityOptions injectivity;  // for both quantizers
  ExtractOptions extraction;
  CheckOptions hex_check;
  Logger logger;  // one progress line per stage
};

struct PipelineStage {
  std::string name;  // read/sanitize, complex, quantize, path_constraints, igm, extract, check
  double seconds = 0;
};

struct PipelineResult {
  Quantizer quantizer = Quantizer::Qgp;
  double scale = 0;
  // Input and complex.
  int input_tets = 0, tets = 0;  // tets of the input and of the mesh the map was computed on
  bool sanitized = false;        // the sanitizer changed the map
  double sanitize_max_displacement = 0;
  int blocks = 0, patches = 0, arcs = 0, nodes = 0;
  // Quantization (qgp only).
  std::optional<Quantization> quantization;
  QuantizationCheck quantization_check;
  int path_constraints = 0;
  // Integer-grid map (igm.map lives on the traced mesh for qgp, on the input mesh for rounding).
  std::optional<IgmResult> igm;
  // Hex mesh.
  std::optional<HexMesh> mesh;
  std::optional<ExtractStats> extract_stats;
  std::optional<HexMeshReport> mesh_report;
  std::optional<MapReference> reference;  // what the hex mesh was checked against
  /// Empty if every check passed; otherwise the stage whose result failed its check and why.
  std::string failed_stage, verdict;
  std::vector<std::string> warnings;  // e.g. hexes with negative scaled Jacobian
  std::vector<PipelineStage> stages;
  double seconds = 0;
  bool ok() const { return failed_stage.empty(); }
  /// quantized volume (qgp) or the rounded map's volume; -1 if not reached.
  std::int64_t quantized_hexes() const;
};

/// Largest coordinate magnitude of a vertex of an input that is meshed: the cube of a coordinate
/// difference (volumes, Jacobians of the hex mesh) must stay finite in double precision.
inline constexpr double kMaxMeshCoordinate = 1e100;

/// The input checks of meshing (run by run_pipeline when it extracts a mesh): every vertex
/// within +-kMaxMeshCoordinate and, unless `allow_inverted`, no tet inverted or flat in 3D
/// (exact orient3d). InvalidInput naming the first offending vertices or tets.
Result<bool> check_meshing_input(const ParamMesh& input, bool allow_inverted);

/// Runs the pipeline on `input`. Errors (Result) are for unusable input or a stage that could
/// not run at all; a stage whose output fails its independent check ends the run with
/// failed_stage/verdict set and the reports so far (never a silently wrong mesh).
Result<PipelineResult> run_pipeline(ParamMesh input, const PipelineOptions& options);

}  // namespace hexquant
