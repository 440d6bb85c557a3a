// SPDX-License-Identifier: MIT
// Stage: hex mesh extraction from an integer-grid map (the pre-image of the integer grid, in the
// spirit of HexEx, Lyon et al. 2016; see ../shared/docs/hexex.md), the quality and validity report
// of a hex mesh. HexMesh is mesh/hex_mesh.h; its readers and writers are io/hex_mesh_io.h.
//
// Requires: a ParamMesh whose map is an integer-grid map (every transition has an integer
//   translation, singular edges lie on integer grid lines, boundary faces on integer planes), and
//   its ParamAnalysis. check_integer_grid_map() verifies these; extract_hex_mesh() refuses maps
//   that fail it unless ExtractOptions::force.
// Produces: a HexMesh (positions + hexes in VTK/MEDIT corner order), ExtractStats (what had to be
//   skipped), and with check_hex_mesh() a HexMeshReport (scaled Jacobians, structural checks).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "core/rational.h"
#include "igm/igm.h"
#include "io/hex_mesh_io.h"
#include "mesh/hex_mesh.h"
#include "param/param.h"

namespace hexquant {

// ---------------------------------------------------------------------------------------------
// Integer-grid-map validation

// ---------------------------------------------------------------------------------------------
// Extraction

/// How the hex mesh is extracted. Raster: the rasterizing extractor for locally injective maps
/// (every tet positively oriented; HexHex-style, linear, parallel). Pieces: the defect-tolerant
/// extractor (per (tet, unit cube) pieces; bridges degenerate tets, skips cells at inverted ones).
/// Auto: Raster when every tet is positive, Pieces otherwise or if Raster reports a failure.
enum class ExtractMethod { Auto, Raster, Pieces };
const char* to_string(ExtractMethod m);

struct ExtractOptions {
  ExtractMethod method = ExtractMethod::Auto;
  /// Extract even if check_integer_grid_map() fails (the result is then whatever part of the
  /// grid is consistent; cells crossing non-integer transitions are skipped and counted).
  bool force = false;
  /// Tets whose parametric bounding box spans more unit cubes than this are skipped and reported
  /// (protects against absurd inputs; a tet of an integer-grid map at hex resolution spans ~1-30).
  std::int64_t max_cubes_per_tet = std::int64_t{1} << 24;
  /// Cap on tets visited while bridging across a cluster of degenerate tets.
  int max_bridge_tets = 1000;
  Logger logger;
};

/// What the extraction saw and what it had to skip. A locally injective integer-grid map gives
/// zero in every skipped_* / defective_* / merged_* field.
struct ExtractStats {
  int tets = 0, proper_tets = 0, inverted_tets = 0, degenerate_tets = 0;
  int oversized_tets = 0;             // skipped because of max_cubes_per_tet
  int exact_fallback_tets = 0;        // tets evaluated with GMP integers (coordinates too large
                                      // for the exact 128-bit path)
  std::int64_t pieces = 0;            // (tet, unit cube) pairs with overlapping interiors
  int cells = 0;                      // connected pre-images of open unit cubes
  int hexes = 0;                      // emitted cells
  int skipped_cells_near_inverted = 0;  // cells whose closure touches an inverted tet
  int skipped_cells_open = 0;         // cells running into the boundary, a non-seamless or
                                      // non-integer face, or out of a degenerate cluster
  int skipped_cells_inconsistent = 0; // multi-sheeted cells, corner conflicts, missing corners
  int skipped_cells_repeated_vertex = 0;  // cells whose 8 corners are not distinct
  int merged_vertices = 0;            // grid points merged across degenerate tets
  int bridged_degenerate_faces = 0;   // face crossings routed through degenerate tets
  int skipped_cells() const {
    return skipped_cells_near_inverted + skipped_cells_open + skipped_cells_inconsistent +
           skipped_cells_repeated_vertex;
  }
  IgmCheck igm;  // igm/igm.h's Def. 3 check (features not required); also when forced
  std::string method;            // "raster" or "pieces": the extractor that produced the mesh
  std::string raster_fallback;   // why Auto fell back from raster to pieces (empty if it did not)
  std::int64_t grid_points = 0;  // raster: (tet, grid point) records
  std::int64_t trace_steps = 0;  // raster: face crossings of the corner traces
  double seconds = 0;
};

struct ExtractResult {
  HexMesh mesh;
  ExtractStats stats;
};

/// Extracts the hex mesh: every connected pre-image of an open integer unit cube becomes one hex
/// whose corners are the pre-images of the cube's corners (exact barycentric coordinates in the
/// containing tet-mesh simplex, converted to double once). All decisions are exact. Fails with
/// InvalidInput if the map is not an integer-grid map (unless options.force); otherwise succeeds
/// and reports skipped cells in the stats.
Result<ExtractResult> extract_hex_mesh(const ParamMesh& igm, const ParamAnalysis& pa,
                                       const ExtractOptions& options = {});

/// Exact parametric volume of the map (sum of signed parametric tet volumes).
Rational parametric_volume(const ParamMesh& pm);

// ---------------------------------------------------------------------------------------------
// Quality

/// Knupp's scaled Jacobian of one hex (corners in HexMesh order): the minimum over the 8 corners
/// of det(J_c) / (|c1| |c2| |c3|), J_c = the three edge vectors in positive local directions
/// through corner c. In [-1, 1]; -1 if an edge has zero length. This is the headline number.
double scaled_jacobian(const std::array<Vec3d, 8>& x);
/// The Verdict/HexaLab variant: the minimum over the 8 corners and the centre sample built from
/// the principal axes (sums of the four edge vectors per local direction), in double.
double scaled_jacobian_with_centre(const std::array<Vec3d, 8>& x);
/// Volume of the trilinear hex (exact integral of det J, 2x2x2 Gauss points).
double hex_volume(const std::array<Vec3d, 8>& x);
std::array<Vec3d, 8> hex_corners(const HexMesh& m, int h);

struct QualityStats {
  static constexpr int kBins = 10;  // histogram of the 8-corner SJ over [-1, 1], bin width 0.2
  double min_sj = 1, mean_sj = 1;        // Knupp 8-corner (headline)
  double min_sj_centre = 1, mean_sj_centre = 1;  // with the centre sample (Verdict/HexaLab)
  int negative = 0;     // hexes with 8-corner SJ < 0
  int nonpositive = 0;  // hexes with 8-corner SJ <= 0 (inverted or flat)
  std::array<int, kBins> histogram{};
};
QualityStats hex_quality(const HexMesh& m);

// ---------------------------------------------------------------------------------------------
// Structural checks

/// What a hex mesh is compared against, taken from the integer-grid map.
struct MapReference {
  Rational parametric_volume;  // exact: the expected hex count
  double tet_volume = 0;       // signed 3D volume of the tet mesh
  /// Input singular structure: (boundary?, valence in hexes around the edge) -> total length of
  /// those singular tet edges in grid units (exact). Valence = the edge's quarter turns.
  std::map<std::pair<bool, int>, Rational> singular_length;
  int undecided_edges = 0;     // edges whose valence the analysis could not decide
  std::vector<std::array<Vec3d, 3>> boundary_triangles;  // tet mesh boundary, for Hausdorff
};
MapReference map_reference(const ParamMesh& pm, const ParamAnalysis& pa);

struct CheckOptions {
  /// Samples per boundary quad edge for the Hausdorff distance (n x n bilinear samples).
  int hausdorff_samples = 3;
  bool hausdorff = true;
};

struct StructureCheck {
  std::string name;    // stable key: hex_cells, quad_faces, closed_boundary, hex_count,
                       // singular_structure
  bool pass = false;
  std::string detail;  // one line: counts, or the first offending element and why
};

struct HexMeshReport {
  QualityStats quality;
  std::vector<StructureCheck> checks;
  bool valid_mesh = false;  // every structural check passed
  int interior_quads = 0, boundary_quads = 0, edges = 0;
  /// Hex-mesh singular edges: (boundary?, hexes around the edge) -> count (interior edges with
  /// != 4 hexes, boundary edges with != 2).
  std::map<std::pair<bool, int>, std::int64_t> singular_edges;
  // Measurements (not part of valid_mesh).
  double hex_volume = 0, tet_volume = 0;
  double hausdorff = 0, hausdorff_relative = 0;  // one-sided, hex boundary -> tet boundary;
                                                 // relative to the tet bbox diagonal
  double seconds = 0;
  const StructureCheck* find(const std::string& name) const;
};

/// Quality, structural checks and measurements of a hex mesh against the map it came from.
HexMeshReport check_hex_mesh(const HexMesh& m, const MapReference& ref,
                             const CheckOptions& options = {});

// The hex mesh writers (HexFormat, hex_format_for, format_hex_mesh, write_hex_mesh) are in
// io/hex_mesh_io.h, included above.

}  // namespace hexquant
