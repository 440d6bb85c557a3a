// SPDX-License-Identifier: MIT
// Independent checks used by the generator tests: exact parametric volume, and the motorcycle
// complex counts recomputed from the wall faces of the tet mesh (not from the construction).
#pragma once

#include <map>

#include "generate/generate.h"
#include "param/param.h"

namespace hexquant::test {

/// Exact sum of the parametric tet volumes (det / 6 in rationals).
Rational exact_parametric_volume(const ParamMesh& pm);

/// Singular edge counts of an analysis, keyed by quarter turns.
struct SingularCounts {
  std::map<int, int> interior, boundary;
};
SingularCounts singular_counts(const ParamAnalysis& pa);

/// Complex defined by the wall faces: blocks = components of tets across non-wall faces;
/// patches = components of wall faces across edges with exactly two wall faces that are not
/// singular; arc edges = the other edges with wall faces; nodes = vertices with a number of arc
/// edges other than 2, or with two arc edges of one tet (a corner); arcs = chains of arc edges
/// between nodes (or cycles).
struct WallComplex {
  int blocks = 0, patches = 0, arcs = 0, nodes = 0;
};
WallComplex wall_complex(const ParamMesh& pm, const ParamAnalysis& pa);

}  // namespace hexquant::test
