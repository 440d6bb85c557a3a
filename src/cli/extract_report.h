// SPDX-License-Identifier: MIT
// The extraction report of hexquant extract, shared with commands that end in an extraction
// (internal to src/cli).
#pragma once

#include <string>

#include "cli/common.h"
#include "extract/extract.h"

namespace hexquant::cli {

/// The report's JSON object: hexes, vertices, min/mean scaled Jacobian (8-corner and with the
/// centre sample), negative_jacobian_hexes, histogram, valid_mesh, parametric_volume, checks,
/// hex singular edges, volumes, Hausdorff distance, input facts and the extraction's skip counts.
/// The caller adds "written", "ok", "seconds" and "stage_seconds".
Json hex_report_json(const std::string& input, const std::string& output, const ExtractStats& st,
                     const HexMesh& hm, const HexMeshReport& rep, const MapReference& ref);
/// The same report as a table on stdout (expects the caller's keys to be present).
void print_hex_report(const Json& j);

}  // namespace hexquant::cli
