// SPDX-License-Identifier: MIT
// The JSON object of the hex geometry stage (src/optimize), shared by hexquant optimize and
// hexquant mesh (internal to src/cli).
#pragma once

#include "cli/common.h"
#include "optimize/optimize.h"

namespace hexquant::cli {

/// {before, after, vertices, ..., unfixed: [{hex, reason, sj}], seconds: {...}}.
Json optimize_report_json(const OptimizeReport& r);
/// One stats object: min/mean scaled Jacobian (8-corner and with centre), negative and
/// non-positive counts, exact validity counts, volume, Hausdorff.
Json geometry_json(const GeometryStats& g);

}  // namespace hexquant::cli
