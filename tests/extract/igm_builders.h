// SPDX-License-Identifier: MIT
// Small integer-grid maps built in the tests (no generator exists in this branch).
#pragma once

#include <cstdint>

#include "param/param.h"

namespace hexquant::test {

/// The box [0,a]x[0,b]x[0,c], every unit cube split into sub^3 cubes of 6 Kuhn tets each, with
/// the identity map scaled by `scale` (so the map has a*b*c*scale^3 unit cubes).
ParamMesh kuhn_box(int a, int b, int c, int sub = 1, int scale = 1);
/// The unit cube split into 5 tets (minimal.hexex), map = identity scaled by n.
ParamMesh cube5(int n);
/// The unit cube split into 6 Kuhn tets, map = identity scaled by n.
ParamMesh cube6(int n);
/// Every tet re-expressed in a random chart: a random rotation of Oct and a random integer
/// translation in [-range, range]^3 per tet.
ParamMesh rechart(const ParamMesh& pm, std::uint32_t seed, std::int64_t range = 5);
/// k sectors around the w axis, sector j mapped to [0,n]^2 x [0,h] with 90-degree transitions
/// between sectors: an interior singular edge of valence k and length h. Every unit of the
/// parameter domain is split into sub^3 Kuhn cubes.
ParamMesh prism(int k, int n, int h, int sub = 1);
/// Same as prism(), with every chart shifted by (du, dv, 0) (e.g. 1/2: singular axis off-grid).
ParamMesh shifted_prism(int k, int n, int h, const Rational& du, const Rational& dv);
/// cube5(3) with a parametrically flat sliver inserted on the central tet's face (7, 2, 1) whose
/// apex sits at the grid point (1, 2, 2) in the face: needs bridging and merging.
ParamMesh cube5_with_sliver();

}  // namespace hexquant::test
