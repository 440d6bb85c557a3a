// SPDX-License-Identifier: MIT
// Internal to the blockwise stage: the collapse plan and the layout of the quantized complex
// (step 1 of blockwise.h). Connectivity only: it reads the complex and the arc lengths, never the
// tet mesh.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "blockwise/blockwise.h"
#include "core/error.h"
#include "core/rational.h"
#include "mc/mc.h"

namespace hexquant::blockwise {

/// A node occurrence: one sector of a node (Node::sectors), i.e. the node seen from one block at
/// one position of that block's box. Occurrence ids run over all nodes: begin[n] + sector.
struct Occurrences {
  std::vector<int> begin;  // per node, size n_nodes + 1
  int count() const { return begin.empty() ? 0 : begin.back(); }
  int of(NodeId n, int sector) const { return begin[n.idx] + sector; }
};

/// Finds the sector of node n in block b at the exact block-chart position p; -1 if none.
int find_sector(const MotorcycleComplex& mc, NodeId n, BlockId b, const Vec3Q& p);

/// One node on the boundary loop of a half-patch, seen from the half-patch's block.
struct LoopNode {
  NodeId node;
  int occurrence = -1;
  int run = -1;    // side of the rectangle (0..3, PatchSide order) the node starts
  Vec3Q position;  // in the block chart (seamless)
};
/// The boundary loop of half-patch hp (counter-clockwise around its outward normal), starting at
/// the first corner; fails if the patch is not a rectangle of 4 runs or a node has no sector.
Result<std::vector<LoopNode>> halfpatch_loop(const MotorcycleComplex& mc, const Occurrences& occ,
                                             HalfPatchId hp);

/// The layout: per occurrence X = Q + epsilon * Dhat in the chart of its block.
struct Layout {
  Occurrences occ;
  std::vector<Vec3i> quantized;         // Q, integer
  std::vector<Vec3Q> dhat;              // D / epsilon
  Rational epsilon;                     // 0 < epsilon, |epsilon * Dhat| < 1/2
  std::vector<Vec3Q> position;          // X = Q + epsilon * Dhat
  std::vector<Vec3i> qbox_lo, qbox_hi;  // per block: its box under the quantization
  CollapsePlan plan;
  void set_epsilon(const Rational& e);
};

/// Q by a breadth-first search per block; the displacement Dhat from the collapse plan: ties
/// (union-find with parity over occurrence x axis) where zero elements need them, pins from the
/// critical entities, the implication graph of the zero arcs and a topological order. Fails
/// (StageFailed, offending = arc ids) if the zero arcs cannot be collapsed or the lengths are
/// inconsistent on a block.
/// `folded`: when neither the tied nor the per-face affine plan has a solution, try the per-patch
/// plan (zero slabs may fold along arcs; CollapsePlan::folded).
Result<Layout> plan_layout(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length,
                           bool folded = true);

/// Exact checks of a layout, independent of how it was found: every arc occurrence has its
/// quantized length and a positive layout length along its direction (zero arcs stay
/// axis-aligned), each node occurrence keeps its side of the block box, the translation across
/// every interior patch is integer and the same at all its nodes, boundary and feature patches lie
/// on integer planes, singular and feature arcs on integer lines, feature nodes on integer points.
/// Returns the first violation as CheckFailed.
Result<bool> check_layout(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length,
                          const Layout& layout);

}  // namespace hexquant::blockwise
