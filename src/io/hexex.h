// SPDX-License-Identifier: MIT
// The .hexex format (libHexEx, with the MC3D/QGP3D extensions: exact "p/q" parameters, optional
// wall facets, optional feature markers). See ../shared/docs/formats.md and README.md §Formats.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/rational.h"
#include "io/files.h"

namespace hexquant {

/// Largest count the reader accepts for any section (vertices, tets, walls, features).
inline constexpr int kMaxHexexCount = 500000000;

struct WallFacet {
  std::array<int, 3> vertices{};
  double distance = 0;  // informative only (distance from the wall's origin)
};

struct FeatureMarks {
  std::vector<int> vertices;
  std::vector<std::array<int, 2>> edges;
  std::vector<std::array<int, 3>> faces;
  bool empty() const { return vertices.empty() && edges.empty() && faces.empty(); }
};

/// The content of a .hexex file, as read (no topology yet).
struct HexexFile {
  std::vector<Vec3d> positions;
  std::vector<std::array<int, 4>> tets;
  std::vector<Vec3Q> params;     // 4 per tet, in the tet's vertex order
  bool rational_tokens = false;  // some parameter was written as p/q
  bool has_walls = false;
  std::vector<WallFacet> walls;
  bool has_features = false;
  FeatureMarks features;

  // Source lines (1-based) for diagnostics of later, semantic checks.
  std::string source;
  std::vector<int> tet_lines, wall_lines;
  std::vector<int> feature_vertex_lines, feature_edge_lines, feature_face_lines;
};

/// Reads a .hexex file. Every syntax error gives ErrorCode::MalformedInput with the message
/// "file:line: what is wrong"; a missing, unreadable or non-regular file gives ErrorCode::Io
/// with the OS reason. Declared counts are at most kMaxHexexCount; memory is reserved only for
/// as many entries as the rest of the file can hold.
Result<HexexFile> read_hexex(const std::string& path);
/// Parses .hexex text; `name` is used in messages.
Result<HexexFile> parse_hexex(std::string_view text, const std::string& name);

struct HexexWriteOptions {
  /// Parameters as canonical p/q (round-trip exact). Otherwise each parameter is rounded to a
  /// double (mpq_get_d) and written as that double's exact decimal expansion, so reading the file
  /// gives exactly the doubles' values (a double-exact map round-trips bit-identically).
  /// Positions and wall distances are always shortest round-trip doubles (read as doubles).
  bool exact = true;
  bool walls = true;     // write the wall section if present
  bool features = true;  // write the feature section if present
};

/// Writes atomically (temporary file + rename): either the whole file appears or nothing.
Result<bool> write_hexex(const std::string& path, const HexexFile& file,
                         const HexexWriteOptions& options = {});
std::string format_hexex(const HexexFile& file, const HexexWriteOptions& options = {});

}  // namespace hexquant
