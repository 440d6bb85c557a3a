// SPDX-License-Identifier: MIT
// Stage: the blockwise integer-grid map (paper Sec. 8 "Blockwise Reparametrization"; the collapse
// concept of Sec. 5.1, Fig. 7; ../shared/docs/blockwise.md §2-3 and §8).
//
// Requires: a MotorcycleComplex valid for its ParamMesh (mc/mc.h validate()), and a consistent,
//   valid quantization of it (quantize/quantize.h) with every arc length >= 0 (range Z>0 or Z>=0;
//   negative arcs are refused with InvalidInput naming the arc).
// Produces: IgmResult (igm/igm.h): an integer-grid map on a refinement of the input tet mesh (the
//   input's vertices keep their ids; new vertices and tets come from exact splits with rational
//   parameters), with its exact verdict by check_integer_grid_map (Def. 3), plus a
//   BlockwiseReport. The map is injective by construction (see Method); the checker still decides.
//
// Method (every step exact, in rationals):
//  1. Collapse plan (connectivity only, Sec. 5.1 Fig. 7 centre: a zero element "borrows parametric
//     space from its neighbours"). Every node position becomes X = Q + D: Q the integer position of
//     the quantization, D a small rational displacement that is constant on each "sheet" (a
//     maximal set of node planes joined by arcs and patches, with the transition rotations), zero
//     on every sheet that holds a critical entity (boundary and feature patches, singular and
//     feature arcs, feature nodes), and strictly increasing across every zero arc. The sheets and
//     zero arcs form a system of strict two-variable inequalities; it is solvable iff its
//     implication graph has no cycle, and then one topological order gives D with |D| < 1/2.
//     Every arc then has a positive length, every block and patch a positive box, transitions stay
//     integer, critical entities stay on their integer planes and lines, and the total volume stays
//     the quantized hex count. A cycle names the zero arcs that cannot collapse (raise their lower
//     bound and re-quantize).
//  2. Cube maps with a bijection guarantee: per block a cone map H from the block's seamless box
//     onto its layout box, piecewise linear on the cells (block centre, patch centre, two
//     consecutive nodes of the patch boundary) of every half-patch. Patch maps are the fans from
//     the patch centre, identical from both sides; arcs map linearly between their nodes. Both the
//     seamless and the layout cells are positively oriented simplices tiling their (convex) boxes,
//     so H is a bijection (no numerical solve, no untangling). The layout image of a zero block
//     is only O(epsilon) thick and its tilted faces kink by O(epsilon^2) at zero strips, so the
//     corner averages may lie outside; the centre images are then points of the kernels (small
//     LPs, rounded to rationals), and every cell is checked exactly either way.
//  3. Overlay: every tet of the block is clipped exactly against the cells it meets (convex
//     polytopes in rationals), the pieces are triangulated canonically (fans from the smallest
//     vertex key, so neighbouring pieces and both sides of a patch agree) and the map on a piece is
//     H composed with the seamless chart, affine per piece. The output is conforming, every tet is
//     positive in the map, and no vertex is added on an arc.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "igm/igm.h"
#include "mc/mc.h"
#include "param/param.h"

namespace hexquant {

struct BlockwiseOptions {
  IgmCheckOptions check;
  /// Run the layout checks (positive arcs, boxes, tilings of the block sides, integer
  /// transitions and critical coordinates) before building the map. Default on.
  bool check_layout = true;
  /// Also check exactly that the pieces of every tet tile it (costly; the tests switch it on).
  bool check_tiling = false;
  /// Patch centres and block apexes may leave the corner average for a point of the kernel of
  /// their layout image (off: the corner average only, as before; for tests).
  bool kernel_centres = true;
  /// If neither the tied nor the per-face affine collapse plan exists, try the per-patch plan
  /// (zero slabs may fold along the arcs between their patches; CollapsePlan::folded). Off: as
  /// before, for tests.
  bool folded_plan = true;
  Logger logger;
};

/// The connectivity-only collapse plan (step 1).
struct CollapsePlan {
  int zero_arcs = 0;       // arcs with l_a = 0
  int zero_patches = 0;    // patches with a zero extent
  int zero_blocks = 0;     // blocks with a zero extent
  int sheets = 0;          // sheet classes (node planes joined by arcs and patch transitions)
  int pinned_sheets = 0;   // sheets held at D = 0 by a critical entity (or by their own holonomy)
  int moved_sheets = 0;    // sheets with D != 0
  int moved_elements = 0;  // node coordinates with D != 0
  /// The zero elements needed the affine plan (tilted strips and slabs), not only moved planes.
  bool affine = false;
  /// ... and only the per-patch variant of it had a solution (zero slabs fold along arcs).
  bool folded = false;
  /// epsilon = 1 / denominator before any shrinking (|D| < 1/2).
  std::int64_t denominator = 1;
};

struct BlockwiseReport {
  CollapsePlan plan;
  int cone_cells = 0;         // cells of the cone maps over all blocks
  int kernel_centres = 0;     // patch centres chosen in the kernel (not the corner average)
  int kernel_apexes = 0;      // block apexes chosen in the kernel (not the corner average)
  int tets_in = 0, tets = 0;  // input tets, output tets
  int vertices_in = 0, vertices = 0;
  int clipped_tets = 0;      // input tets clipped against the cone cells (interpolation failed)
  int multi_piece_tets = 0;  // clipped tets cut into more than one piece
  int subdivided_tets = 0;   // unclipped tets coned from their centroid to conform
  int overlay_rounds = 0;    // rounds of the selective overlay
  int exact_vertices = 0;    // vertices that keep exact (not rounded) map values
  std::vector<StageTime> stages;
  double seconds = 0;
};

struct BlockwiseResult {
  IgmResult igm;  // igm.report.check / valid_igm: the exact Def. 3 verdict
  BlockwiseReport report;
};

/// Builds the blockwise integer-grid map of pm for the arc lengths `length` (one per arc of mc).
/// Fails with InvalidInput for negative or missing lengths, and with StageFailed (naming the
/// elements in the message and Error::offending) if the zero elements cannot be collapsed or the
/// quantization is not consistent on the complex. Otherwise returns the map with its verdict.
Result<BlockwiseResult> compute_blockwise_igm(const ParamMesh& pm, const ParamAnalysis& pa,
                                              const MotorcycleComplex& mc,
                                              const std::vector<std::int64_t>& length,
                                              const BlockwiseOptions& options = {});

}  // namespace hexquant
