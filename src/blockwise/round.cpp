// SPDX-License-Identifier: MIT
// Rounding the chart values of the overlay's new vertices (overlay.h round_new_vertices). The
// exact map is positive on every tet; rounding is only kept where every tet around the vertex
// stays positive, decided exactly.
#include <vector>

#include "blockwise/overlay.h"
#include "core/predicates.h"

namespace hexquant::blockwise {
namespace {

Vec3Q rounded(const Vec3Q& x) {
  return {Rational(x[0].get_d()), Rational(x[1].get_d()), Rational(x[2].get_d())};
}

bool integral(const Vec3Q& v) {
  return v[0].get_den() == 1 && v[1].get_den() == 1 && v[2].get_den() == 1;
}

}  // namespace

int round_new_vertices(const MotorcycleComplex& mc, OverlayMesh& ov, int nv) {
  const int n = static_cast<int>(ov.positions.size());
  const int nt = static_cast<int>(ov.tets.size());
  (void)nv;
  // Reference occurrence of every vertex: its first tet corner. Vertices on several patches (arcs
  // and nodes: more than two charts) and on self-adjacent patches (two positions in one chart)
  // keep their exact values.
  std::vector<int> ref(n, -1);
  for (int t = 0; t < nt; ++t)
    for (int i = 0; i < 4; ++i)
      if (ref[ov.tets[t][i]] < 0) ref[ov.tets[t][i]] = 4 * t + i;
  std::vector<char> exact(n, 0);
  for (int v = 0; v < n; ++v) {
    const int p = ov.vertex_patch[v];
    if (p == -2 || ref[v] < 0 || (p >= 0 && mc.patches[p].self_adjacent())) exact[v] = 1;
  }
  const std::vector<Vec3Q> original = ov.chart;
  auto value = [&](int corner) -> Vec3Q {
    const int v = ov.tets[corner / 4][corner % 4];
    if (exact[v]) return original[corner];
    const int r = ref[v];
    const Vec3Q base = rounded(original[r]);
    const int bt = mc.tet_block[ov.origin[corner / 4]].idx, br = mc.tet_block[ov.origin[r / 4]].idx;
    if (bt == br) return base;
    // Across the patch: x_t = R x_ref + t with R the patch rotation and t integer.
    const Patch& patch = mc.patches[ov.vertex_patch[v]];
    const Rotation rot =
        patch.blocks[0].idx == br ? patch.transition.rotation : patch.transition.rotation.inverse();
    const Vec3Q shift = original[corner] - rot.apply(original[r]);
    return rot.apply(base) + shift;
  };
  // Vertices whose rounding is not consistent (a non-integer shift) stay exact.
  for (int c = 0; c < 4 * nt; ++c) {
    const int v = ov.tets[c / 4][c % 4];
    if (exact[v] || ref[v] == c) continue;
    const int bt = mc.tet_block[ov.origin[c / 4]].idx, br = mc.tet_block[ov.origin[ref[v] / 4]].idx;
    if (bt == br) {
      if (!(original[c] == original[ref[v]])) exact[v] = 1;
      continue;
    }
    const Patch& patch = mc.patches[ov.vertex_patch[v]];
    const Rotation rot =
        patch.blocks[0].idx == br ? patch.transition.rotation : patch.transition.rotation.inverse();
    if (!integral(original[c] - rot.apply(original[ref[v]]))) exact[v] = 1;
  }
  // Keep rounding only where every tet stays positive; repeat, since reverting a vertex changes
  // the tets around it (the exact values are positive everywhere, so this terminates).
  bool changed = true;
  while (changed) {
    changed = false;
    for (int c = 0; c < 4 * nt; ++c) ov.chart[c] = value(c);
    for (int t = 0; t < nt; ++t) {
      const Vec3Q* x = &ov.chart[4 * t];
      if (orient3d(x[0], x[1], x[2], x[3]) == Sign::Positive) continue;
      for (int i = 0; i < 4; ++i) {
        const int v = ov.tets[t][i];
        if (!exact[v]) {
          exact[v] = 1;
          changed = true;
        }
      }
    }
  }
  int kept = 0;
  for (int v = 0; v < n; ++v) kept += exact[v];
  return kept;
}

}  // namespace hexquant::blockwise
