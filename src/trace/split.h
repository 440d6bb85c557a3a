// SPDX-License-Identifier: MIT
// Splitting toroidal and self-adjacent blocks by extra walls (mc.md §5.4). Internal to the trace
// stage.
#pragma once

#include <vector>

#include "core/error.h"
#include "trace/blocks.h"
#include "trace/tracer.h"

namespace hexquant::trace {

/// Spawns one seed with an iso axis of `axes` (block frame, in order) inside block b of the
/// snapshot and traces it; tries seeds until one creates walls. Returns true if new walls were
/// created. The plane of an extra wall is free, so it is chosen away from the block's vertices:
/// a seed edge whose plane passes within `clearance` x (median longest edge of the block's tets)
/// of a vertex it does not contain is tried only after a plane midway between two vertex layers
/// (seeded by splitting a wall face there); such near misses would be cut into needles (float-born
/// maps have their vertices near every layer of a grid). Last resort, as for a toroidal block
/// without a usable edge: a wall-face edge split at the iso-value of the face's third vertex.
Result<bool> split_block(RefineMesh& rm, Tracer& tracer, const Snapshot& snap, const Blocks& bl,
                         int b, const std::vector<int>& axes, bool self_adjacent, double clearance);

}  // namespace hexquant::trace
