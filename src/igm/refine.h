// SPDX-License-Identifier: MIT
// Local exact refinement of the input of the integer-grid map (issue 13 item 2): the tracer's
// splits (trace::refine_locally) on the chosen faces and edges, and the path constraints carried
// over to the refined mesh (same endpoints, a tet path through the children of the old one, so
// the composed transitions are unchanged). Internal to the igm stage.
#pragma once

#include <vector>

#include "core/error.h"
#include "param/param.h"
#include "quantize/path_constraint.h"

namespace hexquant::igm {

struct RefinedInput {
  ParamMesh pm;
  ParamAnalysis pa;
  PathConstraintSet constraints;
  int faces_split = 0, edges_split = 0;
};

/// Splits faces (ids of pm) at their centroids and edges (ids of pm) at their midpoints.
Result<RefinedInput> refine_input(const ParamMesh& pm, const ParamAnalysis& pa,
                                  const PathConstraintSet& constraints,
                                  const std::vector<int>& faces, const std::vector<int>& edges);

}  // namespace hexquant::igm
