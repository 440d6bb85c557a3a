// SPDX-License-Identifier: MIT
// Internal to the quantize stage: q-chart positions as linear forms in the arc lengths. Every
// q-position is a sum of signed arc lengths along arcs (paper Sec. 5, "Local q-Charts"), so the
// boxes compared by the separation searches (a critical arc, a critical patch, the image of one
// after a transition) have corners that are linear forms. That turns "these two boxes are
// disjoint" into a disjunction of linear inequalities: the exact statement of what a lazy
// constraint (11) must enforce along one witness path, rather than one sufficient row of it.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "mc/mc.h"
#include "quantize/entities.h"
#include "quantize/integer_program.h"

namespace hexquant::quantize_detail {

/// sum_a c_a * l_a (integer coefficients, zero terms removed).
struct LinForm {
  std::map<int, std::int64_t> c;
  void add(int arc, std::int64_t k);
  LinForm& operator+=(const LinForm& o);
  LinForm& operator-=(const LinForm& o);
  LinForm operator-() const;
  bool is_zero() const { return c.empty(); }
  std::int64_t eval(const std::vector<std::int64_t>& length) const;
};
inline LinForm operator+(LinForm a, const LinForm& b) {
  return a += b;
}
inline LinForm operator-(LinForm a, const LinForm& b) {
  return a -= b;
}

/// A q-position (three forms).
struct LinVec {
  std::array<LinForm, 3> v;
  LinVec& operator+=(const LinVec& o);
  LinVec& operator-=(const LinVec& o);
  /// l_arc times the unit vector of d.
  static LinVec step(Dir d, int arc);
};
inline LinVec operator+(LinVec a, const LinVec& b) {
  return a += b;
}
inline LinVec operator-(LinVec a, const LinVec& b) {
  return a -= b;
}
LinVec rotate(Rotation r, const LinVec& x);

/// An integer box whose corners are linear forms. lo <= hi holds for the orientation of the input
/// map whenever the arc lengths involved are non-negative (always for Z>0 and Z>=0; for Z where
/// the block extents (8) keep it so).
struct LinBox {
  LinVec lo, hi;
  LinBox moved(const LinVec& d) const { return {lo + d, hi + d}; }
  LinBox rotated(Rotation r) const;  // swaps lo and hi on the axes r reverses
};

/// The disjunction "box a and box b are disjoint": per axis k, a lies below b (b.lo - a.hi >= 1)
/// or above it (a.lo - b.hi >= 1). Alternatives whose form is identically zero cannot hold and
/// are left out (an empty result means the boxes cannot be separated at all).
std::vector<Row> separation_alternatives(const LinBox& a, const LinBox& b);

/// Node-occurrence positions of one block's q-chart as forms, relative to the occurrence at the
/// block's lo corner (the same breadth-first integration as build_qcharts). Cached per block.
class BlockForms {
 public:
  explicit BlockForms(const McIndex& ix) : ix_(ix), cache_(ix.mc.n_blocks()) {}
  const std::vector<LinVec>& of(BlockId b);
  /// The q-box of halfpatch hp in the chart of halfpatch_block(hp) (patch_qbox as forms).
  LinBox patch_box(HalfPatchId hp);

 private:
  const McIndex& ix_;
  std::vector<std::vector<LinVec>> cache_;
  std::vector<char> done_ = std::vector<char>(ix_.mc.n_blocks(), 0);
};

}  // namespace hexquant::quantize_detail
