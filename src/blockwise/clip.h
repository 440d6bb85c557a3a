// SPDX-License-Identifier: MIT
// Internal to the blockwise stage: a convex polytope in exact rationals, clipped by half-spaces.
// Every vertex is an extreme point and every face a strictly convex polygon (no two vertices
// coincide, no three consecutive ones are collinear), so two pieces that share a face see the
// same vertex set on it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "blockwise/cone.h"
#include "core/rational.h"

namespace hexquant::blockwise {

struct Polytope {
  std::vector<Vec3Q> v;
  std::vector<Vec3d> vd;  // v rounded
  /// Per vertex: bit i set iff the vertex lies on face i (0..3) of the tet the polytope started
  /// from (3 bits: a corner of that tet).
  std::vector<std::uint8_t> on_tet_face;
  std::vector<std::vector<int>> faces;  // vertex cycles, counter-clockwise seen from outside
};

/// The tet (p0, p1, p2, p3), positively oriented.
Polytope make_tet(const std::array<Vec3Q, 4>& p);

/// Keeps the part with h <= 0. Returns false (and leaves p unspecified) if no part of positive
/// volume remains.
bool clip(Polytope& p, const Plane& h);

/// Exact volume times 6 (for checks).
Rational volume6(const Polytope& p);

}  // namespace hexquant::blockwise
