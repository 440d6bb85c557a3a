// SPDX-License-Identifier: MIT
// Internal to the quantize stage: the critical entities C = L u R of paper Sec. 5.1 (singular
// links, boundary regions, and feature links/regions, which are treated the same way), and an
// incidence index of node occurrences, sectors and arcs per block used by every search.
#pragma once

#include <string>
#include <vector>

#include "mc/mc.h"
#include "quantize/qchart.h"

namespace hexquant::quantize_detail {

struct Entity {
  enum class Kind { Link, Region };
  Kind kind = Kind::Link;
  std::vector<HalfArcId> halfarcs;  // Link: in order
  std::vector<PatchId> patches;     // Region
  bool cyclic = false;
  std::string name;  // "singular link 3", "boundary region 1", "feature link 0", ...
};

struct EntityIndex {
  std::vector<Entity> entities;
  std::vector<int> arc_link;       // per arc: entity index of the link containing it, or -1
  std::vector<int> patch_region;   // per patch: entity index of the region containing it, or -1
  std::vector<char> node_on_link;  // per node: lies on some link
  std::vector<std::vector<int>> node_entities;  // per node: entities containing it
};

EntityIndex collect_entities(const MotorcycleComplex& mc);

/// Structure-only incidences (independent of the quantization).
struct McIndex {
  explicit McIndex(const MotorcycleComplex& mc);
  const MotorcycleComplex& mc;
  PositionIndex positions;
  /// Per block, per node occurrence: incident block-arc occurrences (k into Block::arcs, end 0 if
  /// the occurrence is the arc's `from`, 1 if its `to`).
  std::vector<std::vector<std::vector<std::pair<int, int>>>> occurrence_arcs;
  /// Per block, per block-arc occurrence: node occurrences at its from / to end.
  std::vector<std::vector<std::array<int, 2>>> arc_ends;
  /// Per block, per node occurrence: the sector (index into Node::sectors) it belongs to.
  std::vector<std::vector<int>> occurrence_sector;
  /// Per node, per sector: the node occurrence in the sector's block.
  std::vector<std::vector<int>> sector_occurrence;
};

}  // namespace hexquant::quantize_detail
