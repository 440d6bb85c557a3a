// SPDX-License-Identifier: MIT
// Internal to the quantize stage: local q-charts (paper Sec. 5, "Local q-Charts"). Under a
// consistent quantization every block is a box of integer extents; the integer position of every
// node occurrence on the block boundary follows from summing arc lengths along block arcs (eq. 7
// makes the sum path independent on the block's boundary sphere). Neighbouring q-charts differ by
// the patch rotation and an integer translation.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "mc/mc.h"

namespace hexquant::quantize_detail {

using IVec = std::array<std::int64_t, 3>;
inline IVec operator+(const IVec& a, const IVec& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline IVec operator-(const IVec& a, const IVec& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline IVec scaled_dir(Dir d, std::int64_t len) {
  IVec v{0, 0, 0};
  v[dir_axis(d)] = dir_sign(d) * len;
  return v;
}
inline IVec rotate(Rotation r, const IVec& v) {
  IVec out{};
  for (int i = 0; i < 3; ++i) out[i] = r.sign(i) * v[r.axis(i)];
  return out;
}

/// Closed integer box (lo <= hi componentwise, degenerate allowed).
struct IBox {
  IVec lo{0, 0, 0}, hi{0, 0, 0};
  static IBox point(const IVec& p) { return {p, p}; }
  static IBox span(const IVec& a, const IVec& b);
  bool intersects(const IBox& o) const;
  IBox intersection(const IBox& o) const;  // valid only if intersects
  bool contains(const IBox& o) const;
  IBox moved(const IVec& d) const { return {lo + d, hi + d}; }
  IBox rotated(Rotation r) const;  // image under r (a box again)
  bool operator==(const IBox&) const = default;
  bool operator<(const IBox& o) const { return lo != o.lo ? lo < o.lo : hi < o.hi; }
};

/// Integer map of the q-chart of one block.
struct BlockQChart {
  IVec extent{0, 0, 0};             // sum of the lengths along each axis (block edges 0, 4, 8)
  std::vector<IVec> node_position;  // per Block::nodes occurrence
  std::vector<IVec> arc_from;       // per Block::arcs occurrence: q-position of its `from` node
  bool consistent = true;           // every path gave the same position
};

/// Exact lookup of a node occurrence of a block by its input position in the block chart.
class PositionIndex {
 public:
  explicit PositionIndex(const MotorcycleComplex& mc);
  /// Index into Block::nodes of the occurrence at position p, or -1.
  int find(BlockId b, const Vec3Q& p) const;

 private:
  struct Less {
    bool operator()(const Vec3Q& a, const Vec3Q& b) const;
  };
  std::vector<std::map<Vec3Q, int, Less>> per_block_;
};

/// All q-charts for one quantization (one integer length per arc).
struct QCharts {
  std::vector<BlockQChart> blocks;
  bool consistent = true;
  /// Number of hexes: sum over blocks of the product of their three extents.
  std::int64_t hexes() const;
};

QCharts build_qcharts(const MotorcycleComplex& mc, const PositionIndex& index,
                      const std::vector<std::int64_t>& length);

/// Input-chart box [lo, hi] of halfpatch hp in block b = halfpatch_block(hp) (for the outside of a
/// boundary patch: its inner block).
void patch_box_in_block(const MotorcycleComplex& mc, HalfPatchId hp, BlockId& b, Vec3Q& lo,
                        Vec3Q& hi);
/// q-rectangle of halfpatch hp in the q-chart of halfpatch_block(hp) (for the outside of a
/// boundary patch: in the chart of its inner block).
IBox patch_qbox(const MotorcycleComplex& mc, const PositionIndex& index, const QCharts& q,
                HalfPatchId hp);
/// Integer transition between the q-charts of the blocks on both sides of halfpatch hp:
/// x -> R x + t maps the q-chart of halfpatch_block(hp) into the q-chart of the other block.
struct QTransition {
  Rotation rotation;
  IVec translation{0, 0, 0};
  IVec apply(const IVec& x) const { return rotate(rotation, x) + translation; }
};
QTransition patch_qtransition(const MotorcycleComplex& mc, const PositionIndex& index,
                              const QCharts& q, HalfPatchId hp);

}  // namespace hexquant::quantize_detail
