// SPDX-License-Identifier: MIT
// JSON of the blockwise integer-grid map's report (internal to src/cli; used by igm and mesh).
#pragma once

#include <string>

#include "blockwise/blockwise.h"
#include "cli/common.h"
#include "pipeline/pipeline.h"

namespace hexquant::cli {

/// {zero_arcs, zero_patches, zero_blocks, plane_classes, pinned_classes, moved_classes,
///  epsilon_denominator, cone_cells, tets_in, tets, tets_added, clipped_tets, exact_vertices,
///  seconds, stage_seconds}
Json blockwise_json(const BlockwiseReport& r);

/// "auto" | "global" | "blockwise" -> IgmMethod (the CLI checks membership).
IgmMethod parse_igm_method(const std::string& s);

/// The keys every command that builds a map through the pipeline reports: method ("global" or
/// "blockwise"), global_verdict (why auto did not take the global map, or null), blockwise.
void add_igm_method_json(const PipelineResult& r, Json& j);

}  // namespace hexquant::cli
