// SPDX-License-Identifier: MIT
// Tiny seamless inputs with walls whose motorcycle complex is known by construction.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "param/param.h"

namespace hexquant::test {

/// Tets with a canonical chart per tet (before scrambling) and the wall faces chosen on it.
struct Synthetic {
  std::vector<Vec3d> positions;
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;  // 4 per tet
};

using Cell = std::array<int, 3>;

/// Union of unit grid cells, each split into subdiv^3 cubes of 6 (Kuhn) tets; the chart is the
/// identity (parameters = positions).
Synthetic polycube(const std::vector<Cell>& cells, int subdiv = 1);

/// The valence-k prism: k sectors, each a unit cube in its own chart mapped onto a rhombic prism
/// around the z axis; neighbouring sectors differ by a quarter turn about W, so the axis is an
/// interior singular edge with k quarter turns (k = 3 or 5).
Synthetic prism(int k, int subdiv = 1);

/// A ring of n cells: chart [0, n] x [0, 1]^2 bent around the z axis, glued by the translation
/// u -> u - n (no singularity; one toroidal region unless cut).
Synthetic ring(int n, int subdiv = 1);

/// Re-expresses every tet in its own random chart: x -> R x + t with a random rotation of Oct and
/// a random rational translation (the map stays exactly seamless; only the charts change).
void scramble(Synthetic& s, std::uint32_t seed);

/// Predicate on a face given its three corners in the tet's canonical chart (evaluated before
/// scrambling; pass the unscrambled Synthetic).
using WallRule = std::function<bool(const std::array<Vec3Q, 3>&)>;
/// A face whose corners share one integer coordinate (a cell boundary of the unit grid).
bool on_integer_plane(const std::array<Vec3Q, 3>& p);

/// ParamMesh of `s` with walls marked by `rule` evaluated on `canonical` (same tets, its charts).
ParamMesh make_mesh(const Synthetic& s, const Synthetic& canonical, const WallRule& rule);
inline ParamMesh make_mesh(const Synthetic& s, const WallRule& rule) {
  return make_mesh(s, s, rule);
}

}  // namespace hexquant::test
