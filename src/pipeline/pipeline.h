// SPDX-License-Identifier: MIT
// The whole method in one call: seamless map -> motorcycle complex -> quantization -> path
// constraints -> integer-grid map -> hex mesh -> hex geometry (src/optimize), with every stage's
// result checked before the next one starts (paper Fig. 2), or the classical rounding baseline for
// comparison.
//
// Requires: a ParamMesh as read from a .hexex file (sanitized here unless switched off).
// Produces: PipelineResult: each stage's report, the stage that failed a check (if any), the
//   integer-grid map and the hex mesh with its quality/structure report.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "blockwise/blockwise.h"
#include "core/error.h"
#include "core/log.h"
#include "extract/extract.h"
#include "igm/igm.h"
#include "mc/mc.h"
#include "optimize/optimize.h"
#include "param/param.h"
#include "quantize/quantize.h"

namespace hexquant {

enum class Quantizer {
  Qgp,       // guaranteed-valid quantization of the motorcycle complex (the paper's method)
  Rounding,  // incremental rounding of the relaxed seamless map (the baseline)
};
const char* to_string(Quantizer q);

/// How the integer-grid map is built from the quantization (qgp only).
enum class IgmMethod {
  Auto,       // global; if that map is not valid, blockwise
  Global,     // path constraints + injectivity repair on the traced mesh (src/igm)
  Blockwise,  // collapse + cube maps + exact overlay (src/blockwise): injective by construction
};
const char* to_string(IgmMethod m);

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
  /// Sub-integer extraction (paper Sec. 7.2.1): K hexes per parametric unit along each axis (the
  /// integer-grid map scaled by K, extract/scale_map). K = density if > 0; otherwise, if
  /// density_target_hexes > 0, the K >= 1 whose quantized hexes * K^3 is closest to it;
  /// otherwise 1.
  int density = 1;
  double density_target_hexes = 0;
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
  /// qgp: which integer-grid map to build. The blockwise map needs arc lengths >= 0: with negative
  /// arcs the pipeline re-quantizes with range Z>=0 for it, and if the zero arcs of that
  /// quantization cannot be collapsed, with range Z>0 (reported in `warnings`).
  IgmMethod igm_method = IgmMethod::Auto;
  ExtractOptions extraction;
  CheckOptions hex_check;
  /// Optimize the hex mesh's geometry after extraction (every hex positive, boundary kept on the
  /// input surface; src/optimize). Off: the vertex positions the map gives (pre-images of grid
  /// points).
  bool optimize = true;
  OptimizeOptions optimization;
  Logger logger;  // one progress line per stage
};

struct PipelineStage {
  std::string name;  // read/sanitize, complex, quantize, path_constraints, igm, extract, check,
                     // optimize, check_optimized
  double seconds = 0;
};

struct PipelineResult {
  Quantizer quantizer = Quantizer::Qgp;
  double scale = 0;
  int density = 1;  // K of the extraction (hexes = quantized hexes * K^3)
  // Input and complex.
  int input_tets = 0, tets = 0;  // tets of the input and of the mesh the map was computed on
  double min_tet_volume_ratio = 1;  // of the traced mesh (TraceStats::min_volume_ratio)
  bool sanitized = false;        // the sanitizer changed the map
  double sanitize_max_displacement = 0;
  int blocks = 0, patches = 0, arcs = 0, nodes = 0;
  // Quantization (qgp only).
  std::optional<Quantization> quantization;
  /// Hexes of the pipeline's own quantization (before a re-quantization for the blockwise map).
  std::int64_t first_quantized_hexes = -1;
  QuantizationCheck quantization_check;
  int path_constraints = 0;
  // Integer-grid map (igm.map lives on the traced mesh for qgp, on the input mesh for rounding,
  // on a refinement of the traced mesh for blockwise).
  std::optional<IgmResult> igm;
  std::string igm_method;      // "global" or "blockwise": which method produced `igm`
  std::string global_verdict;  // auto: why the global map was not taken ("" if it was)
  std::optional<BlockwiseReport> blockwise;
  // Hex mesh.
  std::optional<HexMesh> mesh;
  std::optional<ExtractStats> extract_stats;
  std::optional<HexMeshReport> mesh_report;         // of the final mesh (after optimize)
  std::optional<HexMeshReport> extracted_report;    // of the extracted mesh (before optimize)
  std::optional<OptimizeReport> optimize_report;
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
