// SPDX-License-Identifier: MIT
// Hex mesh files (../shared/docs/formats.md §2): MEDIT .mesh, VTK legacy .vtk, OpenVolumeMesh
// ASCII .ovm. Readers rebuild HexMesh corner order (VTK order) from each format's convention;
// writers write it back (round trip: .mesh and .vtk give identical hexes, .ovm the same oriented
// hexes up to a rotation of the corner order, since OVM stores no corner order).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "mesh/hex_mesh.h"

namespace hexquant {

enum class HexFormat { Medit, Vtk, Ovm };
/// Format from the file extension (.mesh, .vtk, .ovm; case-insensitive); Usage error otherwise.
Result<HexFormat> hex_format_for(const std::string& path);
const char* to_string(HexFormat format);

// ---------------------------------------------------------------------------------------------
// Reading

/// A hex mesh as read, with what was skipped and where each hex came from.
struct HexMeshFile {
  HexMesh mesh;
  std::string source;
  HexFormat format = HexFormat::Medit;
  std::vector<int> hex_lines;  // 1-based source line of each hex, for later semantic messages
  std::vector<int> hex_refs;   // MEDIT reference number of each hex (0 for the other formats)
  /// Lower-dimensional elements that were skipped (MEDIT Edges/Triangles/Quadrilaterals/...
  /// sections, VTK vertex/line/polygon/quad cells).
  long long ignored_elements = 0;
};

/// Reads a hex mesh, format by extension. Syntax errors give ErrorCode::MalformedInput with
/// "file:line: what is wrong"; volume cells other than hexahedra (tets, prisms, pyramids, ...)
/// give ErrorCode::InvalidInput (the file is well formed but not a pure hex mesh); a missing
/// file gives ErrorCode::Io. Allocations are bounded by what the remaining text can hold, so a
/// huge announced count fails fast instead of allocating.
///  - MEDIT: `MeshVersionFormatted`, `Dimension 3`, `Vertices` (x y z ref), `Hexahedra`
///    (8 1-based indices + ref, MEDIT order = VTK order), `End`; `#` comments; the usual
///    lower-dimensional sections are skipped.
///  - VTK: `# vtk DataFile Version x.y`, ASCII, `DATASET UNSTRUCTURED_GRID`, `POINTS`, `CELLS`
///    (classic layout or the 5.1 OFFSETS/CONNECTIVITY layout), `CELL_TYPES`; hexahedra (12) and
///    voxels (11, reordered); `CELL_DATA`/`POINT_DATA` and what follows are ignored.
///  - OVM: `OVM ASCII`, `Vertices`, `Edges`, `Faces` (half-edges), `Polyhedra` (half-faces);
///    each cell must be a combinatorial hexahedron (6 quads, 12 edges each used once in each
///    direction); its first half-face becomes corners 0-1-2-3 (OVM's half-face normals point into
///    the cell, which is the direction of 4-5-6-7 in VTK order); properties are ignored.
Result<HexMeshFile> read_hex_mesh(const std::string& path);
/// Parses text in the given format; `name` is used in messages.
Result<HexMeshFile> parse_hex_mesh(std::string_view text, const std::string& name,
                                   HexFormat format);

// ---------------------------------------------------------------------------------------------
// Writing

/// An integer value per hex, written for inspection (e.g. base-complex block ids): as
/// CELL_DATA SCALARS in .vtk, as the hex reference number in .mesh (the first field only),
/// not at all in .ovm.
struct HexCellField {
  std::string name;
  std::vector<int> values;  // one per hex
};

/// File content: MEDIT .mesh (hex-only, 1-based), VTK legacy ASCII (VTK_HEXAHEDRON, one hex per
/// line), OpenVolumeMesh ASCII (half-face normals pointing into the cell, the -w face first).
/// Positions are shortest round-trip decimals (read back bit-identically).
std::string format_hex_mesh(const HexMesh& m, HexFormat format,
                            const std::vector<HexCellField>& fields = {});
/// Writes atomically, format chosen by extension.
Result<bool> write_hex_mesh(const std::string& path, const HexMesh& m,
                            const std::vector<HexCellField>& fields = {});

}  // namespace hexquant
